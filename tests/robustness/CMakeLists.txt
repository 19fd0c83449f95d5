# Scenes built to provoke NaN/Inf, rendered by the real CLI to EXR and read
# back with oiiotool.
add_test(NAME robustness.degenerate_renders
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_degenerate_renders.py" $<TARGET_FILE:raytrace>
          "${CMAKE_CURRENT_SOURCE_DIR}/scenes" "${CMAKE_CURRENT_SOURCE_DIR}/expected_warnings.json")
set_tests_properties(robustness.degenerate_renders PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tests/faults" TIMEOUT 600)
