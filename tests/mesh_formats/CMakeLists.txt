# PLY, STL, glTF and OBJ files written from the formats' specifications, good
# and bad, through the real binary and its mesh reader module.
add_test(NAME mesh_formats.files_by_the_specifications
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_formats.py" $<TARGET_FILE:raytrace>)

# The in-process PLY reader against assimp's, on the same files: an
# independent reader as the oracle of triangle counts and corners.
add_executable(test_ply_oracle ply_oracle_test.cpp)
target_link_libraries(test_ply_oracle PRIVATE rt_scene assimp::assimp glm::glm GTest::gtest_main rt_warnings)
target_compile_definitions(test_ply_oracle PRIVATE RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
include(GoogleTest)
gtest_discover_tests(test_ply_oracle PROPERTIES TIMEOUT 120)

# The in-process OBJ parser against tinyobjloader's, on the same text.
add_executable(test_obj_oracle obj_oracle_test.cpp)
target_link_libraries(test_obj_oracle PRIVATE rt_scene tinyobjloader::tinyobjloader glm::glm GTest::gtest_main rt_warnings)
target_compile_definitions(test_obj_oracle PRIVATE RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                   RT_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
gtest_discover_tests(test_obj_oracle PROPERTIES TIMEOUT 120)
