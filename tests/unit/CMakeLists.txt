# Unit test executables, one per module; each module's owner keeps its own list.
include(${CMAKE_CURRENT_SOURCE_DIR}/coverage_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/scene_io_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/core_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/render_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/accel_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/warnock_tests.cmake OPTIONAL)
