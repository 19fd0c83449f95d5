#!/bin/sh
# cmake --install into a temporary prefix, then run the installed binary from
# an unrelated directory: the SPIR-V must be embedded, the help text installed
# and the image writer module found beside the installed binary's prefix.
# Usage: install_test.sh CMAKE BUILD_DIR SCENE
set -eu
cmake=$1 build=$2 scene=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
test -x "$prefix/bin/raytrace"
test -f "$prefix/lib/raytrace/raytrace-image.so"
test -f "$prefix/lib/raytrace/raytrace-mesh.so"
grep -q -- "--region" "$prefix/share/doc/raytrace/raytrace.txt"
test -s "$prefix/share/man/man1/raytrace.1"
mkdir "$prefix/elsewhere"
cd "$prefix/elsewhere"
"$prefix/bin/raytrace" --version | grep -q "^raytrace "
"$prefix/bin/raytrace" render "$scene" -o out.png --width 32 --height 24 --quiet
test -s out.png
# JPEG needs the module, found through /proc/self/exe from the installed binary.
"$prefix/bin/raytrace" render "$scene" -o out.jpg --width 32 --height 24 --quiet
test -s out.jpg
echo "installed binary rendered from $(pwd)"
