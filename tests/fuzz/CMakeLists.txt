# The fuzz targets: the scene loader (JSON), the OBJ mesh loader and the mesh
# reader module (PLY, STL, glTF). With
# RT_FUZZ (clang) each links libFuzzer's main for .ci/fuzz.sh; in every build
# each is also linked with a replay main and run over its seed corpus as an
# ordinary test.
add_library(rt_scene_fuzz_target STATIC scene_fuzz_target.cpp)
target_link_libraries(rt_scene_fuzz_target PUBLIC rt_pack rt_scene PRIVATE rt_warnings)
add_library(rt_obj_fuzz_target STATIC obj_fuzz_target.cpp)
target_link_libraries(rt_obj_fuzz_target PUBLIC rt_pack rt_scene PRIVATE rt_warnings)

add_library(rt_mesh_fuzz_target STATIC mesh_fuzz_target.cpp)
target_link_libraries(rt_mesh_fuzz_target PUBLIC rt_pack rt_scene PRIVATE rt_warnings)

add_executable(scene_fuzz_replay replay_main.cpp)
target_link_libraries(scene_fuzz_replay PRIVATE rt_scene_fuzz_target rt_warnings)
add_test(NAME fuzz.seed_corpus_replay
  COMMAND scene_fuzz_replay "${PROJECT_SOURCE_DIR}/scenes" "${PROJECT_SOURCE_DIR}/tests/scene/corpus/good"
          "${PROJECT_SOURCE_DIR}/tests/scene/corpus/bad" "${PROJECT_SOURCE_DIR}/tests/robustness/scenes"
          "${CMAKE_CURRENT_SOURCE_DIR}/scene_corpus")

add_executable(obj_fuzz_replay replay_main.cpp)
target_link_libraries(obj_fuzz_replay PRIVATE rt_obj_fuzz_target rt_warnings)
add_test(NAME fuzz.obj_seed_corpus_replay
  COMMAND obj_fuzz_replay "${PROJECT_SOURCE_DIR}/scenes/models/torus_knot.obj"
          "${PROJECT_SOURCE_DIR}/scenes/stress/uv_sphere.obj" "${CMAKE_CURRENT_SOURCE_DIR}/obj_corpus")

# Beside raytrace-mesh.so, which it loads as the binary does (module_file.h).
add_executable(mesh_fuzz_replay replay_main.cpp)
target_link_libraries(mesh_fuzz_replay PRIVATE rt_mesh_fuzz_target rt_warnings)
set_target_properties(mesh_fuzz_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
add_dependencies(mesh_fuzz_replay raytrace_mesh_module)
add_test(NAME fuzz.mesh_seed_corpus_replay COMMAND mesh_fuzz_replay "${CMAKE_CURRENT_SOURCE_DIR}/mesh_corpus")

if(RT_FUZZ)
  add_executable(scene_fuzzer scene_fuzz_target.cpp)
  target_link_libraries(scene_fuzzer PRIVATE rt_pack rt_scene rt_warnings)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(obj_fuzzer obj_fuzz_target.cpp)
  target_link_libraries(obj_fuzzer PRIVATE rt_pack rt_scene rt_warnings)
  target_link_options(obj_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(mesh_fuzzer mesh_fuzz_target.cpp)
  target_link_libraries(mesh_fuzzer PRIVATE rt_pack rt_scene rt_warnings)
  target_link_options(mesh_fuzzer PRIVATE -fsanitize=fuzzer)
  set_target_properties(mesh_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
  add_dependencies(mesh_fuzzer raytrace_mesh_module)
endif()
