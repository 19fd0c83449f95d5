# Reproducible output: $SOURCE_DATE_EPOCH makes a render's files byte-identical.
add_test(NAME reproducible.source_date_epoch
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_source_date_epoch.py -v)
set_tests_properties(reproducible.source_date_epoch PROPERTIES ENVIRONMENT "RT_RAYTRACE_BINARY=$<TARGET_FILE:raytrace>")
