# Writing the film as EXR and PNG: the one file that includes OpenImageIO; deep EXR: the
# one file that includes OpenEXR's deep API.
add_library(ct_image_io STATIC image_io_oiio.cpp deep_exr_openexr.cpp)
target_link_libraries(ct_image_io PUBLIC ct_base ct_util PRIVATE PkgConfig::OpenImageIO OpenEXR::OpenEXR)
