# host/error: the kinds' exit codes, and broken preconditions of other layers
# thrown as programmer errors.
add_executable(test_error error_kinds_test.cpp)
target_link_libraries(test_error PRIVATE rt_pack rt_scene GTest::gtest_main rt_warnings)
gtest_discover_tests(test_error)
