# tools/python/: the Python package's extension, conetrace._conetrace (nanobind). Built by
# scikit-build-core from the top-level pyproject.toml (CONETRACE_PYTHON=ON), which installs
# the extension and the OCIO config beside the package's Python sources (conetrace/).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_conetrace NB_STATIC conetrace_module.cpp)
target_link_libraries(_conetrace PRIVATE ct_render_api ct_shading)
target_include_directories(_conetrace PRIVATE ${PROJECT_SOURCE_DIR})

install(TARGETS _conetrace LIBRARY DESTINATION conetrace COMPONENT python)
install(FILES ${PROJECT_SOURCE_DIR}/shading/ocio/config.ocio DESTINATION conetrace/ocio COMPONENT python)
