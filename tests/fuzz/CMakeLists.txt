# Fuzz targets, one file each (README.md here). Under CONETRACE_FUZZ (clang, build-fuzz/)
# each links libFuzzer and gets a short run as a CTest test (fuzz_NAME_short); in the
# ordinary builds (g++ in build/, ASan in build-asan/) each links replay_main.cpp instead.
# Both replay the hand-written seeds and the regressions once (fuzz_NAME_regressions).
set(CT_FUZZ_TARGETS json nff obj ply off scene_accel coverage)
set(CONETRACE_FUZZ_SECONDS 5 CACHE STRING "Seconds of each fuzz target's short run in the test suite")

foreach(name IN LISTS CT_FUZZ_TARGETS)
  if(CONETRACE_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ct_shading)

  file(GLOB replays CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/* ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(replays)
    add_test(NAME fuzz_${name}_regressions COMMAND fuzz_${name} ${replays})
    set_tests_properties(fuzz_${name}_regressions PROPERTIES TIMEOUT 300)
  endif()
  if(CONETRACE_FUZZ)
    add_test(NAME fuzz_${name}_short
      COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.py $<TARGET_FILE:fuzz_${name}> ${name}
              --seconds ${CONETRACE_FUZZ_SECONDS} --work ${CMAKE_CURRENT_BINARY_DIR}/runs)
    set_tests_properties(fuzz_${name}_short PROPERTIES TIMEOUT 600)
  endif()
endforeach()

add_custom_target(fuzz_targets)
foreach(name IN LISTS CT_FUZZ_TARGETS)
  add_dependencies(fuzz_targets fuzz_${name})
endforeach()
