# host/pack on the CPU: the buffer plan against device limits and host memory.
add_executable(test_pack buffer_plan_test.cpp)
target_link_libraries(test_pack PRIVATE rt_pack GTest::gtest_main rt_warnings)
gtest_discover_tests(test_pack)
