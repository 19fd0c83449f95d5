# The stability suite: sweeps difficulty for every method on the device and
# scores each against a float64 (filtered-exact where it matters) host oracle.
rt_embed_shaders(rt_stability_shaders
  SOURCE_DIR "${PROJECT_SOURCE_DIR}/tests/kernels"
  INCLUDE_DIRS "${PROJECT_SOURCE_DIR}/shaders"
  HEADER_NAME stability_shaders.h
  VARIANTS
    spawn_test_f32 spawn_test.comp "RT_REAL_DOUBLE=0")

add_executable(test_stability
  stability_csv.cpp
  sweep_size.cpp
  sweep_score.cpp
  spawn_runner.cpp
  exact_predicates.cpp
  closed_meshes.cpp
  mesh_crack_test.cpp
  sphere_sweep_test.cpp
  cylinder_sweep_test.cpp
  spawn_sweep_test.cpp
  hostile_input_test.cpp
  refraction_test.cpp)
target_link_libraries(test_stability PRIVATE rt_gpu_test_env rt_stability_shaders GTest::gtest_main rt_warnings)
# ctest runs the bounded CI sweep and writes its CSV into the build tree;
# tools/stability/run_full_sweep.sh runs the full sweep into docs/stability/.
target_compile_definitions(test_stability PRIVATE
  RT_STABILITY_DEFAULT_CSV="${CMAKE_CURRENT_BINARY_DIR}/stability.csv")
add_test(NAME stability_ci_sweep COMMAND test_stability)
# The timeout ends a hang; what the sweep needs when starved of CPU, and why
# it once ran out: docs/testing.md.
set_tests_properties(stability_ci_sweep PROPERTIES TIMEOUT 120)
