# host/vk without rendering: flush ranges of mapped memory, Vulkan result
# codes mapped to the error kinds, and the cache of specialized kernels.
add_executable(test_vk mapped_range_test.cpp vulkan_error_test.cpp kernel_cache_test.cpp)
target_link_libraries(test_vk PRIVATE rt_vk GTest::gtest_main rt_warnings)
gtest_discover_tests(test_vk)
