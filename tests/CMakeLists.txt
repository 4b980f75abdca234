# Unit tests per module (GoogleTest through CTest), extremes, render and CLI tests.
function(ct_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ct_shading GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(unit)
