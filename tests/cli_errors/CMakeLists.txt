# The real CLI on bad input: the library corpus, command-line and file-system
# mistakes, inputs that never end, and --help/--version.
set(script "${CMAKE_CURRENT_SOURCE_DIR}/test_cli_errors.py")
add_test(NAME cli_errors.bad_scene_corpus
  COMMAND Python3::Interpreter "${script}" $<TARGET_FILE:raytrace> corpus "${PROJECT_SOURCE_DIR}/tests/scene/corpus/bad")
add_test(NAME cli_errors.command_line_mistakes
  COMMAND Python3::Interpreter "${script}" $<TARGET_FILE:raytrace> cases "${CMAKE_CURRENT_SOURCE_DIR}/cases.json"
          "${PROJECT_SOURCE_DIR}/tests/scene/corpus/good/minimal.json")
add_test(NAME cli_errors.endless_inputs
  COMMAND Python3::Interpreter "${script}" $<TARGET_FILE:raytrace> endless
          "${PROJECT_SOURCE_DIR}/tests/scene/corpus/good/minimal.json")
set_tests_properties(cli_errors.endless_inputs PROPERTIES TIMEOUT 300)
if(RT_SANITIZE)
  set_tests_properties(cli_errors.endless_inputs PROPERTIES ENVIRONMENT RT_SANITIZER_BUILD=1)
endif()
add_test(NAME cli_errors.help_and_version COMMAND Python3::Interpreter "${script}" $<TARGET_FILE:raytrace> help)
set_tests_properties(cli_errors.bad_scene_corpus cli_errors.command_line_mistakes PROPERTIES TIMEOUT 600)

# What a hostile probe of the binary tried (issue 21): limits, signals, output clashes, the read restriction.
set(hostile "${CMAKE_CURRENT_SOURCE_DIR}/test_hostile_inputs.py")
foreach(suite clashes limits stdout signals read ulimit)
  add_test(NAME cli_errors.hostile_${suite}
    COMMAND Python3::Interpreter "${hostile}" $<TARGET_FILE:raytrace>
            "${PROJECT_SOURCE_DIR}/tests/scene/corpus/good/minimal.json" "${PROJECT_SOURCE_DIR}/scenes/mesh_knot.json"
            ${suite})
  set_tests_properties(cli_errors.hostile_${suite} PROPERTIES TIMEOUT 300)
  if(RT_SANITIZE)
    set_tests_properties(cli_errors.hostile_${suite} PROPERTIES ENVIRONMENT RT_SANITIZER_BUILD=1)
  endif()
endforeach()
