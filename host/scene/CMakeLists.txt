# JSON scene file -> validated rt::Scene. No Vulkan here; tests/scene covers it.
add_library(rt_scene STATIC
  bounds.cpp
  duplicate_spheres.cpp
  input_file.cpp
  json_document.cpp
  json_reader.cpp
  key_suggestion.cpp
  mesh_loader.cpp
  methods.cpp
  parse_lights_materials.cpp
  parse_objects.cpp
  parse_settings.cpp
  scene_loader.cpp
  scene_location.cpp
  text_position.cpp
  zero_area.cpp
)
target_include_directories(rt_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(rt_scene PUBLIC cxx_std_20)
target_link_libraries(rt_scene
  PUBLIC glm::glm rt_error
  PRIVATE nlohmann_json::nlohmann_json simdjson::simdjson tinyobjloader::tinyobjloader rt_warnings
)
# zero_area.cpp reproduces the kernel's float arithmetic operation by operation.
set_source_files_properties(zero_area.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
