# Faults and limits through the binary (the units they rest on are tested in
# tests/pack, io, vk, error and cli): tiling, buffer limits, reproducibility,
# memory refusal, a missing driver, Ctrl-C and the other stop signals.

foreach(name big_image reproducible memory_preflight no_vulkan_driver interrupt stop_signals aov_tiles_within_range
             scene_array_beyond_range continue)
  add_test(NAME faults.${name}
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_faults.py" $<TARGET_FILE:raytrace>
            "${CMAKE_CURRENT_SOURCE_DIR}/scenes" "${PROJECT_SOURCE_DIR}/scenes" ${name})
  set_tests_properties(faults.${name} PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}" TIMEOUT 600)
endforeach()
# Timing-sensitive: it must not share the two cores with another render.
set_tests_properties(faults.interrupt PROPERTIES RUN_SERIAL TRUE)
if(RT_SANITIZE)
  # The stop latency it bounds is the release build's; see test_faults.py.
  set_tests_properties(faults.interrupt PROPERTIES ENVIRONMENT RT_SANITIZER_BUILD=1)
endif()

# Writing the output: full disk / file-size limit for every format, sidecars
# and stats, the image writer module (missing, broken, not loaded at start) and
# runs that fail after rendering (validation) writing nothing.
foreach(name write_failures image_module failed_runs)
  add_test(NAME faults.${name}
    COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_write_faults.py" $<TARGET_FILE:raytrace>
            "${PROJECT_SOURCE_DIR}/scenes" ${name})
  set_tests_properties(faults.${name} PROPERTIES TIMEOUT 600)
endforeach()
set_tests_properties(faults.write_failures PROPERTIES LABELS device)

# The CI scripts' package installs, as root and as a sudo user, with fake apt-get and sudo.
add_test(NAME faults.install_packages
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_install_packages.py" "${PROJECT_SOURCE_DIR}")

# The current lavapipe from bookworm-backports (tools/install_mesa.sh), with fake apt tools and a scratch /etc.
add_test(NAME faults.install_mesa
  COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/test_install_mesa.py" "${PROJECT_SOURCE_DIR}")
