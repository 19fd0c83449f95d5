# Included by ctest while it reads the test list (TEST_INCLUDE_FILES), before
# any test starts. Environment set here is inherited by every test process, so
# every test runs under VK_LAYER_KHRONOS_validation; the CLI and the GPU test
# binaries fail on any validation warning or error.
#
# RAYTRACE_VALIDATION=0 in the caller's environment turns this off on purpose
# (for timing runs); anything else gets validation, and a missing layer stops
# the run here, loudly, instead of each test failing on its own.
if(DEFINED ENV{RAYTRACE_VALIDATION} AND "$ENV{RAYTRACE_VALIDATION}" STREQUAL "0")
  message(WARNING "RAYTRACE_VALIDATION=0: tests run WITHOUT the Vulkan validation layer")
  return()
endif()

set(_rt_layer_dirs $ENV{VK_LAYER_PATH} $ENV{VK_ADD_LAYER_PATH}
    /usr/share/vulkan/explicit_layer.d /usr/local/share/vulkan/explicit_layer.d /etc/vulkan/explicit_layer.d)
string(REPLACE ":" ";" _rt_layer_dirs "${_rt_layer_dirs}")
set(_rt_layer_found FALSE)
foreach(_rt_dir IN LISTS _rt_layer_dirs)
  if(EXISTS "${_rt_dir}/VkLayer_khronos_validation.json")
    set(_rt_layer_found TRUE)
  endif()
endforeach()
if(NOT _rt_layer_found)
  message(FATAL_ERROR
    "VK_LAYER_KHRONOS_validation is not installed (looked in: ${_rt_layer_dirs}); every test runs under it. "
    "Install it with `apt-get install vulkan-validationlayers`, or set RAYTRACE_VALIDATION=0 to run without.")
endif()
set(ENV{RAYTRACE_VALIDATION} 1)
