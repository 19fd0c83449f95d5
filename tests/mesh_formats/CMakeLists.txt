# PLY, STL, glTF and OBJ files written from the formats' specifications, good
# and bad, through the real binary and its mesh reader module.
add_test(NAME mesh_formats.files_by_the_specifications
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_mesh_formats.py" $<TARGET_FILE:raytrace>)
