add_executable(test_scene
  corpus_test.cpp
  documented_defaults_test.cpp
  duplicate_spheres_test.cpp
  endless_input_test.cpp
  gltf_material_test.cpp
  hostile_input_test.cpp
  json_number_test.cpp
  key_suggestion_test.cpp
  mesh_test.cpp
  methods_test.cpp
  obj_ranges_test.cpp
  plain_object_test.cpp
  scene_files_test.cpp
  scene_parse_test.cpp
  scene_validation_test.cpp
  text_position_test.cpp
  zero_area_test.cpp
)
target_link_libraries(test_scene PRIVATE rt_scene GTest::gtest_main rt_warnings)
target_compile_definitions(test_scene PRIVATE RT_SCENE_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus"
                                              RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                              RT_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

include(GoogleTest)
# A reader that ignores the end-of-input checks hangs on the endless inputs: time out instead.
gtest_discover_tests(test_scene PROPERTIES TIMEOUT 120)
