# The renderer against the Embree 3 reference (tools/bench/embree_ref), where
# libembree-dev is installed: an independent tracer of the same rays.
if(NOT TARGET embree_ref)
  return()
endif()
add_test(NAME embree_reference_agrees
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/embree_oracle_check.py -v)
set_tests_properties(embree_reference_agrees PROPERTIES
  ENVIRONMENT "RT_RAYTRACE_BINARY=$<TARGET_FILE:raytrace>;RT_EMBREE_REF_BINARY=$<TARGET_FILE:embree_ref>"
  LABELS device)
