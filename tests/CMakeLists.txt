find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(scene)

rt_embed_shaders(rt_test_shaders
  SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/kernels"
  INCLUDE_DIRS "${PROJECT_SOURCE_DIR}/shaders"
  HEADER_NAME test_shaders.h
  VARIANTS
    intersect_test_f32 intersect_test.comp "RT_REAL_DOUBLE=0,RT_HAS_FLOAT64=1"
    intersect_test_f64 intersect_test.comp "RT_REAL_DOUBLE=1,RT_HAS_FLOAT64=1"
    layout_test        layout_test.comp    "RT_REAL_DOUBLE=0")

add_library(rt_gpu_test_env STATIC gpu/gpu_test_env.cpp)
target_include_directories(rt_gpu_test_env PUBLIC gpu kernels)
target_link_libraries(rt_gpu_test_env PUBLIC rt_vk rt_test_shaders GTest::gtest PRIVATE rt_warnings)

# Shader unit tests via readback, on whatever device the tests pick (lavapipe in CI).
add_executable(test_gpu
  gpu/sphere_test.cpp
  gpu/triangle_test.cpp
  gpu/cylinder_test.cpp
  gpu/offset_test.cpp
  gpu/layout_test.cpp)
target_link_libraries(test_gpu PRIVATE rt_gpu_test_env GTest::gtest_main rt_warnings)
gtest_discover_tests(test_gpu DISCOVERY_TIMEOUT 60)

# Tests that drive the real `raytrace` binary are python3 scripts (standard library only).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_subdirectory(cli_errors)
add_subdirectory(robustness)
add_subdirectory(faults)
add_subdirectory(fuzz)

# Every test in this tree, including ones added later, runs with the Khronos
# validation layer: the hook sets RAYTRACE_VALIDATION=1 in ctest's own
# environment, which each test process inherits.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/faults/validation_everywhere.cmake")
