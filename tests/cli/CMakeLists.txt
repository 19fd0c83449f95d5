# Pure CLI logic (no device): progress text and steps, --region/--tile parsing,
# device choice, scene bounds, the kept tiles of --continue and the host
# memory preflight.
add_executable(test_cli_logic progress_test.cpp render_window_test.cpp scene_info_test.cpp device_choice_test.cpp
                              kept_tiles_test.cpp preflight_test.cpp)
target_link_libraries(test_cli_logic PRIVATE rt_cli GTest::gtest_main rt_warnings)
gtest_discover_tests(test_cli_logic)

# Every feature through the real binary, as a user's shell runs it.
# Tools the farm and terminal tests drive. A missing one fails those tests
# (never skips them) rather than the whole configure.
foreach(tool IN ITEMS oiiotool:openimageio-tools parallel:parallel script:bsdutils)
  string(REPLACE ":" ";" pair "${tool}")
  list(GET pair 0 program)
  list(GET pair 1 package)
  string(TOUPPER "RT_TOOL_${program}" var)
  find_program(${var} ${program})
  if(NOT ${var})
    message(WARNING "${program} not found (Debian package ${package}); the CLI tests that use it will fail")
    set(${var} "${program}")
  endif()
endforeach()
add_executable(test_cli
  cli_runner.cpp
  cli_stats_test.cpp
  cli_formats_test.cpp
  cli_aov_test.cpp
  cli_region_test.cpp
  cli_stitch_test.cpp
  cli_commands_test.cpp)
target_link_libraries(test_cli PRIVATE PkgConfig::OIIO rt_image nlohmann_json::nlohmann_json glm::glm
  GTest::gtest_main rt_warnings)
target_compile_definitions(test_cli PRIVATE
  RT_CLI_BINARY="$<TARGET_FILE:raytrace>"
  RT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  RT_OIIOTOOL="${RT_TOOL_OIIOTOOL}"
  RT_GNU_PARALLEL="${RT_TOOL_PARALLEL}")
add_dependencies(test_cli raytrace)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS device)

# The installed binary, run from another directory.
add_test(NAME cli_install
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_COMMAND}" "${PROJECT_BINARY_DIR}"
          "${PROJECT_SOURCE_DIR}/scenes/shadow.json")

# --threads: the count reaches lavapipe (its threads counted in /proc), the
# statistics and the default of every core; images independent of it.
add_test(NAME cli_threads
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_threads.py" $<TARGET_FILE:raytrace>
          "${PROJECT_SOURCE_DIR}/scenes")
set_tests_properties(cli_threads PROPERTIES TIMEOUT 600)
