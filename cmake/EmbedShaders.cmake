# rt_embed_shaders(<target> SOURCE_DIR <dir> HEADER_NAME <name.h> VARIANTS <name> <file> <defines> ...)
#
# Compiles each GLSL variant to SPIR-V at build time (glslangValidator, with a
# depfile so editing an included .glsl rebuilds) and embeds the words into a
# static library, so the binary needs no shader files at run time. -Os runs
# SPIRV-Tools' size passes: the kernel's SPIR-V shrinks from 139 to 125 KB and
# lavapipe's front end, which every run pays (llvmpipe caches only the machine
# code), compiles it in 0.09-0.13 s instead of 0.16-0.22 s (docs/bench/startup.md),
# with the same images.
# <defines> is a comma-separated list such as "RT_REAL_DOUBLE=1,RT_WORKGROUP_X=8".
# The library exposes `std::span<const uint32_t> <name>()` for each variant in
# the namespace rt::spirv, declared in the generated header <name.h>.
function(rt_embed_shaders target)
  cmake_parse_arguments(ARG "" "SOURCE_DIR;HEADER_NAME" "VARIANTS;INCLUDE_DIRS" ${ARGN})
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  set(include_flags "-I${ARG_SOURCE_DIR}")
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    list(APPEND include_flags "-I${dir}")
  endforeach()
  set(headers "")
  set(decls "")
  set(defs "")
  list(LENGTH ARG_VARIANTS n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 3)
    math(EXPR i_file "${i} + 1")
    math(EXPR i_defs "${i} + 2")
    list(GET ARG_VARIANTS ${i} name)
    list(GET ARG_VARIANTS ${i_file} file)
    list(GET ARG_VARIANTS ${i_defs} defines)
    string(REPLACE "," ";" define_list "${defines}")
    set(define_flags "")
    foreach(d IN LISTS define_list)
      list(APPEND define_flags "-D${d}")
    endforeach()
    set(header "${out_dir}/${name}.spv.h")
    add_custom_command(
      OUTPUT "${header}"
      COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.1 -Os ${include_flags} ${define_flags}
              --depfile "${header}.d" --vn "${name}_words" -o "${header}" "${ARG_SOURCE_DIR}/${file}"
      DEPENDS "${ARG_SOURCE_DIR}/${file}"
      DEPFILE "${header}.d"
      COMMENT "Compiling ${file} -> SPIR-V (${name})"
      VERBATIM)
    list(APPEND headers "${header}")
    string(APPEND decls "std::span<const uint32_t> ${name}();\n")
    string(APPEND defs "namespace {\n#include \"${name}.spv.h\"\n}\nstd::span<const uint32_t> ${name}() { return ${name}_words; }\n")
  endforeach()
  file(WRITE "${out_dir}/${ARG_HEADER_NAME}.in"
       "#pragma once\n#include <cstdint>\n#include <span>\nnamespace rt::spirv {\n${decls}}\n")
  configure_file("${out_dir}/${ARG_HEADER_NAME}.in" "${out_dir}/include/${ARG_HEADER_NAME}" COPYONLY)
  file(WRITE "${out_dir}/${target}.cpp.in"
       "#include \"${ARG_HEADER_NAME}\"\nnamespace rt::spirv {\n${defs}}\n")
  configure_file("${out_dir}/${target}.cpp.in" "${out_dir}/${target}.cpp" COPYONLY)
  add_library(${target} STATIC "${out_dir}/${target}.cpp" ${headers})
  target_include_directories(${target} PUBLIC "${out_dir}/include" PRIVATE "${out_dir}")
endfunction()
