# Two builds of one kernel source: float32 (no double instruction, so it runs
# on devices without shaderFloat64) and the float64 reference; and the probe
# of the device's loop limit (host/vk/driver_facts.h).
rt_embed_shaders(rt_shaders
  SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}"
  HEADER_NAME embedded_shaders.h
  VARIANTS
    raytrace_f32 raytrace.comp "RT_REAL_DOUBLE=0"
    raytrace_f64 raytrace.comp "RT_REAL_DOUBLE=1"
    loop_limit_probe loop_limit_probe.comp "RT_LOOP_LIMIT_PROBE=1")

# The shared layout header, for C++ targets.
add_library(rt_host_device INTERFACE)
target_include_directories(rt_host_device INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
