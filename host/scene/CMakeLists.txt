# JSON scene file -> validated rt::Scene. No Vulkan here; tests/scene covers it.
add_library(rt_scene STATIC
  bounds.cpp
  duplicate_spheres.cpp
  input_file.cpp
  json_document.cpp
  json_number.cpp
  json_reader.cpp
  key_suggestion.cpp
  gltf_material.cpp
  mesh_format.cpp
  mesh_library.cpp
  mesh_loader.cpp
  methods.cpp
  mtl_material.cpp
  object_array_text.cpp
  obj_text.cpp
  parse_lights_materials.cpp
  parse_objects.cpp
  parse_settings.cpp
  plain_object_text.cpp
  ply_reader.cpp
  scene_loader.cpp
  scene_location.cpp
  text_position.cpp
  zero_area.cpp
)
target_include_directories(rt_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(rt_scene PUBLIC cxx_std_20)
target_link_libraries(rt_scene
  PUBLIC glm::glm rt_error
  PRIVATE nlohmann_json::nlohmann_json simdjson::simdjson tinyobjloader::tinyobjloader rt_module rt_base rt_warnings
)
# zero_area.cpp reproduces the kernel's float arithmetic operation by operation.
set_source_files_properties(zero_area.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# PLY, STL and glTF through assimp, the only code linked to it: a module loaded
# with dlopen when a scene names such a mesh (see mesh_module.h), so that
# nothing else pays for assimp's dependencies. Beside the binary in the build
# tree, in lib/raytrace/ of an installed prefix, like the image writer module.
add_library(raytrace_mesh_module MODULE mesh_assimp.cpp)
target_include_directories(raytrace_mesh_module PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raytrace_mesh_module PRIVATE assimp::assimp glm::glm rt_warnings)
set_target_properties(raytrace_mesh_module PROPERTIES OUTPUT_NAME raytrace-mesh PREFIX ""
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}" CXX_VISIBILITY_PRESET hidden)
install(TARGETS raytrace_mesh_module LIBRARY DESTINATION lib/raytrace)
