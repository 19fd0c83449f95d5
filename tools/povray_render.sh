#!/bin/sh
# Export a scene JSON with tools/scene2pov.py and render it with POV-Ray using the
# command scene2pov prints, so the image is comparable with ours pixel for pixel.
# POV-Ray's statistics (parse and trace times) go to stderr.
# Usage: tools/povray_render.sh SCENE.json OUT.png [--width W] [--height H] [--max-depth N] [--threads T]
set -eu
if [ $# -lt 2 ]; then
    echo "usage: $0 SCENE.json OUT.png [scene2pov options]" >&2
    exit 2
fi
scene=$1
png=$2
shift 2
pov="${png%.*}.pov"
command=$(python3 "$(dirname "$0")/scene2pov.py" "$scene" -o "$pov" --png "$png" --print-command "$@")
echo "$command" >&2
eval "$command"
