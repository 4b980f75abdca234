# tools/render_api/: one render from its settings, shared by the CLI and the Python package:
# the option table (every `conetrace render` option, declared once), the checks before the
# work, and the stats JSON.
add_library(ct_render_api STATIC render_settings.cpp render_job.cpp frame_renderer.cpp stats_report.cpp)
target_link_libraries(ct_render_api PUBLIC ct_shading PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(ct_render_api PRIVATE CONETRACE_VERSION="${PROJECT_VERSION}")
target_include_directories(ct_render_api PUBLIC ${PROJECT_SOURCE_DIR})
