# Pure CLI logic (no device): progress text, --region/--tile parsing, scene bounds.
add_executable(test_cli_logic progress_test.cpp render_window_test.cpp scene_info_test.cpp)
target_link_libraries(test_cli_logic PRIVATE rt_cli GTest::gtest_main rt_warnings)
gtest_discover_tests(test_cli_logic)

# Every feature through the real binary, as a user's shell runs it.
find_program(OIIOTOOL oiiotool REQUIRED)
find_program(GNU_PARALLEL parallel REQUIRED)
find_program(SCRIPT_COMMAND script REQUIRED)
add_executable(test_cli
  cli_runner.cpp
  cli_stats_test.cpp
  cli_formats_test.cpp
  cli_aov_test.cpp
  cli_region_test.cpp
  cli_commands_test.cpp)
target_link_libraries(test_cli PRIVATE PkgConfig::OIIO nlohmann_json::nlohmann_json glm::glm GTest::gtest_main
  rt_warnings)
target_compile_definitions(test_cli PRIVATE
  RT_CLI_BINARY="$<TARGET_FILE:raytrace>"
  RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  RT_OIIOTOOL="${OIIOTOOL}"
  RT_GNU_PARALLEL="${GNU_PARALLEL}")
add_dependencies(test_cli raytrace)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The installed binary, run from another directory.
add_test(NAME cli_install
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_COMMAND}" "${PROJECT_BINARY_DIR}"
          "${PROJECT_SOURCE_DIR}/scenes/shadow.json")
