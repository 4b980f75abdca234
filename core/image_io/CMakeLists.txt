# Writing the film as EXR and PNG: the one file that includes OpenImageIO.
add_library(ct_image_io STATIC image_io_oiio.cpp)
target_link_libraries(ct_image_io PUBLIC ct_base ct_util PRIVATE PkgConfig::OpenImageIO)
