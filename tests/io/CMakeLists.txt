# host/io: the all-or-none writer (replacing, staging names, a full disk, a
# failed later rename), the whole-buffer write and read loops (signals, a full
# disk, a closed reader, an early end) and the table of temporaries a signal
# handler unlinks.
add_executable(test_io atomic_write_test.cpp fd_io_test.cpp temp_files_test.cpp)
target_link_libraries(test_io PRIVATE rt_io GTest::gtest_main rt_warnings)
gtest_discover_tests(test_io)
