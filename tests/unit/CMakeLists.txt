# Unit test executables, one per folder of the code, in the folder that mirrors it. Each
# lists its files: a renamed or missing file fails the configure instead of dropping a test.
add_subdirectory(core)
add_subdirectory(accel)
add_subdirectory(shading)
