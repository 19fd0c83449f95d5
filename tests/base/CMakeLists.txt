# host/base: the content hash, against the reference implementation's answers.
add_executable(test_base content_hash_test.cpp)
target_link_libraries(test_base PRIVATE rt_base GTest::gtest_main rt_warnings)
gtest_discover_tests(test_base)
