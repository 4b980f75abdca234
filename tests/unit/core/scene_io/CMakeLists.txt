# The scene loaders (core/scene_io/): NFF, JSON (reader and scenes), meshes, tessellation,
# source lines and range checks. Data: tests/data, scenes/examples, ../shared/spd.
ct_test(test_scene_io
  test_source_lines.cpp
  test_scene_ranges.cpp
  test_scene_tessellate.cpp
  nff/test_scene_nff.cpp
  json/test_scene_json.cpp
  json/test_json_reader.cpp
  mesh/test_scene_mesh.cpp)

# The JSON Schema against the same scenes (skipped when python3 lacks jsonschema).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_scene_schema
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py)
  set_tests_properties(check_scene_schema PROPERTIES SKIP_RETURN_CODE 77)
endif()
