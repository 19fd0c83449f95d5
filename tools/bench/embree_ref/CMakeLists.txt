# The Embree 3 reference renderer (issue 19): the same scenes, the same rays,
# traced by Embree on every CPU core, for the peer and scaling benchmarks and
# as an independent oracle for the kernel's images and ray counts. Built only
# where Debian's libembree-dev is installed; nothing of raytrace depends on it.
find_package(embree 3 QUIET)
if(NOT embree_FOUND)
  message(STATUS "Embree 3 not found (apt-get install libembree-dev): no embree_ref")
  return()
endif()
find_package(Threads REQUIRED)

add_executable(embree_ref main.cpp embree_scene.cpp user_geometry.cpp surface.cpp render.cpp)
# rt_scene reads the scene exactly as raytrace does (meshes included), rt_pack
# gives its camera basis, rt_image writes the PNG the same way.
target_link_libraries(embree_ref PRIVATE embree rt_scene rt_pack rt_image rt_io CLI11::CLI11
                      Threads::Threads rt_warnings)
set_target_properties(embree_ref PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
# Scenes with PLY/STL/glTF meshes load through the mesh reader module beside the binary.
add_dependencies(embree_ref raytrace_mesh_module)
