find_package(GTest REQUIRED)
include(GoogleTest)
# Tests that drive the real `raytrace` binary are python3 scripts (standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# One folder per room of host/ (scene, pack, image, io, vk, error, cli) and of
# shaders/ (shaders, with its kernels); the suites after them drive the binary.
add_subdirectory(scene)
add_subdirectory(base)
add_subdirectory(pack)
add_subdirectory(image)
add_subdirectory(io)
add_subdirectory(vk)
add_subdirectory(error)
add_subdirectory(cli)

rt_embed_shaders(rt_test_shaders
  SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/kernels"
  INCLUDE_DIRS "${PROJECT_SOURCE_DIR}/shaders"
  HEADER_NAME test_shaders.h
  VARIANTS
    intersect_test_f32 intersect_test.comp "RT_REAL_DOUBLE=0"
    intersect_test_f64 intersect_test.comp "RT_REAL_DOUBLE=1"
    layout_test        layout_test.comp    "RT_REAL_DOUBLE=0")

add_library(rt_gpu_test_env STATIC shaders/gpu_test_env.cpp)
target_include_directories(rt_gpu_test_env PUBLIC shaders kernels)
target_link_libraries(rt_gpu_test_env PUBLIC rt_vk rt_test_shaders GTest::gtest PRIVATE rt_warnings)

# Shader unit tests via readback, on whatever device the tests pick (lavapipe in CI).
add_executable(test_shaders
  shaders/sphere_test.cpp
  shaders/triangle_test.cpp
  shaders/cylinder_test.cpp
  shaders/offset_test.cpp
  shaders/layout_test.cpp
  shaders/query_kernel_test.cpp)
target_link_libraries(test_shaders PRIVATE rt_gpu_test_env GTest::gtest_main rt_warnings)
# Label "device": the tests CI runs on the second driver too (.ci/run).
gtest_discover_tests(test_shaders DISCOVERY_TIMEOUT 60 PROPERTIES LABELS device)

# Whole renders checked against colours computed from the geometry.
add_executable(test_render render/render_test.cpp render/bvh_test.cpp render/whitted_test.cpp render/antialias_test.cpp
                           render/translation_test.cpp render/specialized_kernel_test.cpp)
target_link_libraries(test_render PRIVATE rt_gpu_test_env rt_scene GTest::gtest_main rt_warnings)
target_compile_definitions(test_render PRIVATE RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# It loads every seed scene, PLY meshes included: beside the mesh reader module, as the binary is.
set_target_properties(test_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
add_dependencies(test_render raytrace_mesh_module)
gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60 PROPERTIES LABELS device)

# The POV-Ray exporter, checked against an independent Python model of the
# shading equations (standard library only).
add_test(NAME scene2pov_matches_reference_model
         COMMAND ${Python3_EXECUTABLE} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tools -v)
set_tests_properties(scene2pov_matches_reference_model PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The renderer itself against POV-Ray on every seed scene (8-bit images).
add_test(NAME renderer_matches_povray
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/povray_oracle_check.py -v)
set_tests_properties(renderer_matches_povray PROPERTIES ENVIRONMENT "RT_RAYTRACE_BINARY=$<TARGET_FILE:raytrace>")

# The host's rooms include only from the rooms below them (main -> cli -> vk ->
# pack/image -> scene/io -> error): no host/cli header outside host/cli and main.cpp.
add_test(NAME layering_includes
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py ${PROJECT_SOURCE_DIR})

# The README and docs/: relative links resolve, the README's commands run.
add_test(NAME docs_links_and_readme_commands
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:raytrace>)

# Where each numerical method fails: the stability suite (docs/testing.md).
add_subdirectory(stability)

add_subdirectory(cli_errors)
add_subdirectory(robustness)
add_subdirectory(mesh_formats)
add_subdirectory(faults)
add_subdirectory(fuzz)
add_subdirectory(reproducible)
add_subdirectory(farm)
add_subdirectory(embree)

# Every test in this tree, including ones added later, runs with the Khronos
# validation layer: the hook sets RAYTRACE_VALIDATION=1 in ctest's own
# environment, which each test process inherits.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/faults/validation_everywhere.cmake")
