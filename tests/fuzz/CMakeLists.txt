# Fuzz targets, one file each (README.md here). Under CONETRACE_FUZZ (clang, build-fuzz/)
# each links libFuzzer and gets a short run as a CTest test (fuzz_NAME_short); in the
# ordinary builds (g++ in build/, ASan in build-asan/) each links replay_main.cpp instead.
# Both replay the hand-written seeds and the regressions once (fuzz_NAME_regressions).
set(CT_FUZZ_TARGETS json nff obj ply off scene_accel coverage)
# The short runs stop after a fixed number of inputs from a fixed seed and a fresh corpus,
# so that a run is the same on every machine (about 5 s each here); the time is a cap.
set(CONETRACE_FUZZ_MAX_SECONDS 60 CACHE STRING "Cap in seconds of each fuzz target's short run in the test suite")
set(CT_FUZZ_RUNS_json 600)
set(CT_FUZZ_RUNS_nff 300)
set(CT_FUZZ_RUNS_obj 1000)
set(CT_FUZZ_RUNS_ply 1000)
set(CT_FUZZ_RUNS_off 1000)
set(CT_FUZZ_RUNS_scene_accel 400)
set(CT_FUZZ_RUNS_coverage 40000)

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
              --runs ${CT_FUZZ_RUNS_${name}} --seconds ${CONETRACE_FUZZ_MAX_SECONDS} --seed 1 --fresh
              --work ${CMAKE_CURRENT_BINARY_DIR}/runs)
    set_tests_properties(fuzz_${name}_short PROPERTIES TIMEOUT 600)
  endif()
endforeach()

add_custom_target(fuzz_targets)
foreach(name IN LISTS CT_FUZZ_TARGETS)
  add_dependencies(fuzz_targets fuzz_${name})
endforeach()
