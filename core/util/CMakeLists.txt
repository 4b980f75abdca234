# Resource limits (--memory, read caps), timing and memory readings, progress, atomic files.
add_library(ct_util STATIC resource_limits.cpp stats.cpp progress.cpp atomic_file.cpp)
target_include_directories(ct_util PUBLIC ${PROJECT_SOURCE_DIR})
