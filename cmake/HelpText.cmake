# cmake -DRAYTRACE=<binary> -DOUT_DIR=<dir> -DVERSION=<x.y.z> -P HelpText.cmake
#
# Writes the installed help from the binary's own --help output, so it cannot
# drift from the code: raytrace.txt (plain text) and raytrace.1 (a man page
# holding the same text in a no-fill block).
set(sections "" "render" "devices" "validate" "info")
set(text "")
foreach(sub IN LISTS sections)
  if(sub STREQUAL "")
    set(title "raytrace")
    execute_process(COMMAND "${RAYTRACE}" --help OUTPUT_VARIABLE help COMMAND_ERROR_IS_FATAL ANY)
  else()
    set(title "raytrace ${sub}")
    execute_process(COMMAND "${RAYTRACE}" ${sub} --help OUTPUT_VARIABLE help COMMAND_ERROR_IS_FATAL ANY)
  endif()
  string(APPEND text "${title}\n\n${help}\n")
endforeach()
string(APPEND text "EXIT STATUS
  0    success (also --help and --version)
  1    failure during or after rendering: no usable Vulkan device, device lost,
       out of memory, a write that fails
  2    problem found before rendering: usage, a missing, unreadable or invalid
       scene, an unsupported or unwritable output path, a bad --region/--tile,
       a --device or RAYTRACE_DEVICE that matches no device
  130  interrupted (SIGINT/SIGTERM); no image is written

ENVIRONMENT
  RAYTRACE_DEVICE      default for --device (index or name substring)
  RAYTRACE_VALIDATION  1 enables the Vulkan validation layer
")
file(WRITE "${OUT_DIR}/raytrace.txt" "${text}")

# roff: escape backslashes, and keep lines starting with . or ' from being requests.
string(REPLACE "\\" "\\e" roff "${text}")
string(REGEX REPLACE "\n" "\n\\\\&" roff "${roff}")
file(WRITE "${OUT_DIR}/raytrace.1" ".TH RAYTRACE 1 \"\" \"raytrace ${VERSION}\" \"User Commands\"
.SH NAME
raytrace \\- Whitted ray tracer in a Vulkan compute shader
.SH DESCRIPTION
.nf
\\&${roff}
.fi
.SH SEE ALSO
oiiotool(1), parallel(1)
")
