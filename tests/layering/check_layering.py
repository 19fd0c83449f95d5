#!/usr/bin/env python3
"""The host's layering, read from the #include lines of host/: each folder is a
room that includes headers only from itself and the rooms below it.

    main.cpp  ->  cli  ->  vk  ->  pack  ->  scene          ->  error
                                   vk  ->  image  ->  io  ->  error
    pack and vk also read shaders/ (host_device.h) and generated headers;
    every room may use base (the stopwatch).

A header of a room above (a host/cli header included by host/image, say) fails
the test, naming the file, the line and the header. Usage: check_layering.py REPO"""
import os
import re
import sys

# The rooms each room may include from, besides itself.
ALLOWED = {
    "base": set(),
    "error": {"base"},
    "io": {"error", "base"},
    "module": {"error", "base"},
    "scene": {"module", "error", "base"},
    "image": {"io", "module", "error", "base"},
    "pack": {"scene", "error", "shaders", "base"},
    "vk": {"pack", "image", "scene", "io", "module", "error", "shaders", "generated", "base"},
    "cli": {"vk", "pack", "image", "scene", "io", "module", "error", "shaders", "generated", "base"},
    "main": {"cli", "vk", "pack", "image", "scene", "io", "module", "error", "shaders", "generated", "base"},
}
# Headers made at build time (rt_embed_shaders, configure_file).
GENERATED = {"embedded_shaders.h", "version.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def room_of(repo, path):
    parts = os.path.relpath(path, os.path.join(repo, "host")).split(os.sep)
    return "main" if len(parts) == 1 else parts[0]


def main():
    repo = sys.argv[1]
    host = os.path.join(repo, "host")
    home = {}  # header name -> room
    for directory, _, files in os.walk(host):
        for name in files:
            if name.endswith(".h"):
                if name in home:
                    sys.exit(f"two headers named {name}: includes by name would be ambiguous")
                home[name] = room_of(repo, os.path.join(directory, name))
    for name in os.listdir(os.path.join(repo, "shaders")):
        if name.endswith(".h"):
            home.setdefault(name, "shaders")
    for name in GENERATED:
        home.setdefault(name, "generated")

    problems = []
    checked = 0
    for directory, _, files in os.walk(host):
        for name in sorted(files):
            if not name.endswith((".h", ".cpp")):
                continue
            path = os.path.join(directory, name)
            room = room_of(repo, path)
            with open(path, encoding="utf-8") as f:
                for number, line in enumerate(f, 1):
                    match = INCLUDE.match(line)
                    if not match:
                        continue
                    checked += 1
                    header = os.path.basename(match.group(1))
                    target = home.get(header)
                    where = f"{os.path.relpath(path, repo)}:{number}"
                    if target is None:
                        problems.append(f"{where}: includes \"{header}\", which is in no room of host/ or shaders/")
                    elif target != room and target not in ALLOWED[room]:
                        problems.append(f"{where}: host/{room} includes \"{header}\" from {target}, a room above it")
    if checked == 0:
        sys.exit("no includes found: wrong repository path?")
    for p in problems:
        print(p)
    print(f"{checked} includes checked, {len(problems)} against the layering")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
