# host/image without a device: sRGB encoding, and the PNG encoder against
# OpenImageIO's reading of the same pixels.
add_executable(test_image srgb_test.cpp png_encode_test.cpp)
target_link_libraries(test_image PRIVATE rt_image PkgConfig::OIIO GTest::gtest_main rt_warnings)
gtest_discover_tests(test_image)
