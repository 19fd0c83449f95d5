# What every room may use, below the error types: the stopwatch of phase times,
# the content hash and the threads for work cut into ranges.
add_library(rt_base INTERFACE)
target_include_directories(rt_base INTERFACE base)

# The error types every layer throws (error/error.h); main maps their kinds to exit codes.
add_library(rt_error INTERFACE)
target_include_directories(rt_error INTERFACE error)

# Finding and opening the dlopen'ed modules (the image writer, the mesh reader).
add_library(rt_module STATIC module/module_file.cpp)
target_include_directories(rt_module PUBLIC module)
target_link_libraries(rt_module PRIVATE ${CMAKE_DL_LIBS} rt_warnings)

add_subdirectory(scene)

# The scene made ready for the kernel, on the CPU: packed arrays and frame, the
# BVH, specialization constants, the buffer plan and pixel windows. No Vulkan.
add_library(rt_pack STATIC pack/gpu_scene.cpp pack/bvh.cpp pack/bvh_wide.cpp pack/buffer_plan.cpp pack/supersampling.cpp)
target_include_directories(rt_pack PUBLIC pack)
target_link_libraries(rt_pack PUBLIC rt_scene rt_host_device glm::glm PRIVATE rt_base rt_warnings)

# Files and temporaries, the lowest room that writes: the all-or-none writer
# and the table of temporaries a signal handler can unlink. Image files, the
# stats JSON and the command line all stand on it.
add_library(rt_io STATIC io/atomic_write.cpp io/fd_io.cpp io/file_extension.cpp io/temp_files.cpp)
target_include_directories(rt_io PUBLIC io)
target_link_libraries(rt_io PUBLIC rt_error PRIVATE rt_warnings)

# Image files without OpenImageIO: channels, sRGB, PNG through libpng and the
# loader of the encoder module below; the bytes are written through rt_io.
add_library(rt_image STATIC image/image.cpp image/aov_files.cpp image/encode_png.cpp
                     image/source_date.cpp
                     image/image_module.cpp)
target_include_directories(rt_image PUBLIC image)
target_link_libraries(rt_image PUBLIC rt_io rt_error PRIVATE PNG::PNG rt_module rt_base rt_warnings)

# The encoder for every other format, the only code linked to OpenImageIO: a
# module loaded with dlopen when a render writes such a file, so that nothing
# else pays for OpenImageIO's ~260 shared libraries. It sits beside the binary in the build tree and in
# lib/raytrace/ of an installed prefix (see image/image_module.h).
add_library(raytrace_image_module MODULE image/encode_oiio.cpp)
target_include_directories(raytrace_image_module PRIVATE image)
target_link_libraries(raytrace_image_module PRIVATE PkgConfig::OIIO rt_error rt_warnings)
set_target_properties(raytrace_image_module PROPERTIES OUTPUT_NAME raytrace-image PREFIX ""
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}" CXX_VISIBILITY_PRESET hidden)
install(TARGETS raytrace_image_module LIBRARY DESTINATION lib/raytrace)

add_library(rt_vk STATIC vk/check.cpp vk/context.cpp vk/driver_facts.cpp vk/buffer.cpp vk/kernel.cpp vk/renderer.cpp
                   vk/antialias.cpp vk/work_tally.cpp vk/cpu_threads.cpp vk/tile_loop.cpp vk/specialize_spirv.cpp
                   vk/kernel_cache.cpp)
target_include_directories(rt_vk PUBLIC vk)
# SPIRV-Tools' optimizer specializes the kernel before the driver sees it (vk/specialize_spirv.h).
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
target_link_libraries(rt_vk PUBLIC Vulkan::Vulkan rt_pack rt_image rt_error PRIVATE rt_base rt_shaders rt_warnings
                      SPIRV-Tools-opt)

configure_file(version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/version.h" @ONLY)
add_library(rt_cli STATIC cli/cli_options.cpp cli/render_report.cpp cli/progress.cpp cli/render_window.cpp
                   cli/scene_info.cpp cli/preflight.cpp cli/output_clash.cpp cli/band_identity.cpp cli/kept_tiles.cpp cli/stitch.cpp)
target_include_directories(rt_cli PUBLIC cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(rt_cli PUBLIC rt_vk rt_scene rt_io PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json rt_base rt_warnings)

add_executable(raytrace main.cpp)
target_include_directories(raytrace PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(raytrace PRIVATE rt_cli rt_vk rt_scene rt_io rt_base rt_warnings)
set_target_properties(raytrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
# Anything that builds or tests the binary gets the modules it loads.
add_dependencies(raytrace raytrace_image_module raytrace_mesh_module)
install(TARGETS raytrace RUNTIME DESTINATION bin)

# Help text generated from the binary's own --help, installed as a man page and plain text.
set(help_outputs "${CMAKE_BINARY_DIR}/raytrace.txt" "${CMAKE_BINARY_DIR}/raytrace.1")
add_custom_command(OUTPUT ${help_outputs}
  COMMAND "${CMAKE_COMMAND}" -DRAYTRACE=$<TARGET_FILE:raytrace> -DOUT_DIR=${CMAKE_BINARY_DIR}
          -DVERSION=${PROJECT_VERSION} -P "${PROJECT_SOURCE_DIR}/cmake/HelpText.cmake"
  DEPENDS raytrace "${PROJECT_SOURCE_DIR}/cmake/HelpText.cmake"
  COMMENT "Generating raytrace.1 and raytrace.txt from --help")
add_custom_target(raytrace_help ALL DEPENDS ${help_outputs})
install(FILES "${CMAKE_BINARY_DIR}/raytrace.1" DESTINATION share/man/man1)
install(FILES "${CMAKE_BINARY_DIR}/raytrace.txt" "${PROJECT_SOURCE_DIR}/docs/cli.md"
              "${PROJECT_SOURCE_DIR}/docs/scene-format.md"
        DESTINATION share/doc/raytrace)
