# Unit tests per module (GoogleTest through CTest), extremes, render and CLI tests.
function(ct_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ct_shading GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endfunction()

add_subdirectory(unit)

# The extremes suite (ctest -R extremes or -L extremes: tests/extremes/CMakeLists.txt).
add_subdirectory(extremes)

# CLI tests: the binary end to end under pytest.
add_test(NAME cli
  COMMAND python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/cli --conetrace $<TARGET_FILE:conetrace>)
set_tests_properties(cli PROPERTIES TIMEOUT 1800)

# The Python package against the binary (tests/python/run: in .venv/, skipped under --sanitize).
add_test(NAME python COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run --conetrace $<TARGET_FILE:conetrace>)
set_tests_properties(python PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# The fuzz targets' seeds and regressions, replayed without libFuzzer (tests/fuzz).
add_subdirectory(fuzz)

# The code as .clang-format lays it out (tools/format formats it; tools/test installs
# clang-format). Skipped where clang-format is absent.
add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/tools/format --check)
set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 2)
