cmake_minimum_required(VERSION 3.25)
project(raytrace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RT_WERROR "Treat compiler warnings as errors" OFF)
option(RT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (see .ci/sanitize.sh)" OFF)
option(RT_FUZZ "Build the libFuzzer scene-loader target; needs clang (see .ci/fuzz.sh)" OFF)

if(RT_SANITIZE)
  # Every report is fatal, so a test that triggers one fails instead of logging.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(RT_SANITIZE=1)
endif()
if(RT_FUZZ)
  # Instrument all code for coverage feedback; only the fuzz target links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings live in one INTERFACE target that every project target links.
add_library(rt_warnings INTERFACE)
target_compile_options(rt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` zero-initializes the rest on purpose.
  -Wno-missing-field-initializers)
if(RT_WERROR)
  target_compile_options(rt_warnings INTERFACE -Werror)
endif()

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(PNG REQUIRED)
find_package(simdjson REQUIRED)
# Debian 12's OpenImageIO CMake config references a missing /usr/include/opencv4;
# its pkg-config file is correct, so use that.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

include(cmake/EmbedShaders.cmake)

add_subdirectory(shaders)
add_subdirectory(host)
# The Embree reference of tools/bench; it skips itself where libembree-dev is missing.
add_subdirectory(tools/bench/embree_ref)

if(RT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
