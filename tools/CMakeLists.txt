add_subdirectory(render_api)

add_executable(conetrace
  conetrace/main.cpp
  conetrace/render_command.cpp
  conetrace/compare_command.cpp
  conetrace/memory_option.cpp
  conetrace/image_metrics.cpp
  conetrace/output_paths.cpp
  conetrace/interrupt.cpp)
target_link_libraries(conetrace PRIVATE ct_render_api ct_shading CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(conetrace PRIVATE CONETRACE_VERSION="${PROJECT_VERSION}")
target_include_directories(conetrace PRIVATE ${PROJECT_SOURCE_DIR})

if(CONETRACE_BENCHMARKS)
  add_subdirectory(bench)
endif()
