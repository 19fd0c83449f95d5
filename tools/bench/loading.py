#!/usr/bin/python3
"""Scene loading at a million primitives: load, pack and BVH build times and peak memory.

Generates the load benchmark scenes (1 M spheres as compact JSON and as
indented JSON, and a 1 M-triangle heightfield as OBJ and as binary PLY, all
from scene_gen.py),
then runs `raytrace render` on each with every given binary in alternation
(round r runs binary A then B on every scene) and reports the median of
time_s.load, time_s.pack, time_s.bvh_build (from --stats-json), the process's
user CPU seconds and its maximum resident set (wait4's ru_maxrss, the number
`/usr/bin/time -f %M` prints). The image is 64x36 so the render itself does
not matter. `raytrace validate` (load only, no device) is timed too.

With --profile, each binary's `validate` of each scene runs once under
`perf record` instead, and the samples are summed by what they were doing
(JSON parsing, the validation walk, the duplicate-sphere check, the OBJ
parser, allocation, process start-up); a symbol that the compiler inlined
into another is counted with the one it was inlined into.

The before/after table of docs/bench/loading.md, with BASE a build of the
base commit (each binary finds its modules beside it):
  tools/bench/loading.py --rounds 5 --work /tmp/loading --label before=BASE/raytrace \
      --label after=build/raytrace

Writes docs/bench/loading.csv and loading_table.md (the table, stamped); loading.md
is the history around it.

Usage:
  tools/bench/loading.py [--rounds N] [--work DIR] [--profile] [--label NAME=BINARY ...] [--count N]
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_gen  # noqa: E402
import report  # noqa: E402
from raytrace_cli import DEFAULT_BINARY, Raytrace, add_out_dir_argument, add_rounds_arguments  # noqa: E402

COUNT = 1_000_000


def make_scenes(work, count=COUNT):
    """{name: (scene path, bytes of JSON + OBJ)}; reuses files from an earlier run (of the same count)."""
    scenes = {}
    compact = os.path.join(work, "spheres_1m.json")
    if not os.path.exists(compact):
        scene_gen.write_sphere_scene(count, compact)
    indented = os.path.join(work, "spheres_1m_indented.json")
    if not os.path.exists(indented):
        with open(indented, "w", encoding="utf-8") as f:
            json.dump(scene_gen.sphere_field(count), f, indent=1)
    mesh = os.path.join(work, "heightfield_1m.json")
    if not os.path.exists(mesh):
        scene_gen.write_heightfield_scene(count, mesh)
    ply = os.path.join(work, "heightfield_1m_ply.json")
    if not os.path.exists(ply):
        scene_gen.write_heightfield_scene(count, ply, ".ply")
    for name, path, mesh_extension in (("spheres_1m", compact, None), ("spheres_1m_indented", indented, None),
                                       ("heightfield_1m", mesh, ".obj"), ("heightfield_1m_ply", ply, ".ply")):
        size = os.path.getsize(path)
        if mesh_extension:
            size += os.path.getsize(os.path.splitext(path)[0] + mesh_extension)
        scenes[name] = (path, size)
    return scenes


def run(argv):
    """(wall seconds, user CPU seconds, max RSS in MB) of one command; raises if it fails."""
    start = time.perf_counter()
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    stderr = child.stderr.read()
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(argv)} failed: {stderr.decode(errors='replace')[-400:]}")
    return wall, usage.ru_utime, usage.ru_maxrss / 1024.0


def measure(binary, scene, work, validate=True):
    stats = os.path.join(work, "stats.json")
    _, user, rss = run([binary, "render", scene, "-o", os.path.join(work, "out.png"), "--width", "64",
                        "--height", "36", "-q", "--stats-json", stats])
    with open(stats, encoding="utf-8") as f:
        times = json.load(f)["time_s"]
    validate_wall, validate_rss = run([binary, "validate", scene])[::2] if validate else (float("nan"),) * 2
    bvh = times.get("bvh_build", 0.0)
    return {"load": times["load"], "pack": times["pack"], "bvh_build": bvh,
            "load+pack": times["load"] + times["pack"], "load+pack-bvh": times["load"] + times["pack"] - bvh,
            "user_cpu": user, "max_rss_mb": rss,
            "validate": validate_wall, "validate_rss_mb": validate_rss}


# First matching pattern wins; matched against "shared object: symbol".
PHASES = [
    ("process start-up (dynamic linking)", r"ld-linux"),
    ("duplicate-sphere check", r"Rb_tree|_Hashtable|findDuplicateSpheres|introsort|insertion_sort|SphereIndex"),
    ("UTF-8 check", r"findInvalidUtf8"),
    ("JSON syntax + tree (nlohmann lexer/DOM, simdjson, TreeBuilder)",
     r"nlohmann|simdjson|TreeBuilder|DocumentBuilder|parseJsonDocument|strtod|strtoll|basic_string.*push_back"),
    ("OBJ text (before: tinyobjloader and its check pass; after: obj_text.cpp)",
     r"tinyobj|checkObj|parseObjText|resolveObjIndex|finiteObjNumber|Triangulator|forEachLine|"
     r"requireFiniteCoordinates|istream|istringstream|dynamic_cast|do_dyncast|locale|getline|strtof"),
    ("PLY (before: assimp and the layout check; after: ply_reader.cpp)",
     r"assimp|Assimp|requirePlyLayout|requireBinaryBody|readPly|decodeBody|BinaryBody|AsciiBody"),
    ("scene validation walk (ObjectReader, section parsers, Location)",
     r"rt::.*(parse|Reader|Location|readKind|read|describe|appendKeyToPath|appendObjMesh|closestMatch)"),
    ("allocation and page faults", r"malloc|free|_int_|consolidate|unlink_chunk|page_fault|memmove|memset|memcmp|"
                                   r"clear_page|operator new|operator delete"),
]


def profile(binary, scene, work):
    """{phase: percent of samples} for `binary validate scene` under perf record."""
    data = os.path.join(work, "perf.data")
    subprocess.run(["perf", "record", "-q", "-o", data, binary, "validate", scene], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = subprocess.run(["perf", "report", "-i", data, "--no-children", "--stdio", "--sort", "dso,symbol"],
                            capture_output=True, text=True, check=True).stdout
    shares = {}
    for line in report.splitlines():
        match = re.match(r"\s+([0-9.]+)%\s+(\S+)\s+\[.\]\s+(.*)", line)
        if not match:
            continue
        percent, where = float(match.group(1)), match.group(2) + ": " + match.group(3)
        phase = next((name for name, pattern in PHASES if re.search(pattern, where)), "other")
        shares[phase] = shares.get(phase, 0.0) + percent
    return shares


def print_profiles(binaries, scenes, work):
    for name, (path, _) in scenes.items():
        print(f"\n{name}: share of `validate` CPU samples (perf record)\n")
        table = {label: profile(binary, path, work) for label, binary in binaries.items()}
        phases = [p for p, _ in PHASES] + ["other"]
        print("| phase | " + " | ".join(binaries) + " |")
        print("| --- | " + " | ".join("---" for _ in binaries) + " |")
        for phase in phases:
            if any(table[label].get(phase, 0.0) >= 0.05 for label in binaries):
                print(f"| {phase} | " + " | ".join(f"{table[label].get(phase, 0.0):.1f}%" for label in binaries) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_rounds_arguments(parser, rounds=5, warmup=None)
    parser.add_argument("--work", help="directory for the generated scenes (kept between runs)")
    parser.add_argument("--label", action="append", default=[],
                        help="NAME=BINARY to compare (default: this checkout's build/raytrace)")
    parser.add_argument("--profile", action="store_true", help="perf profiles of validate instead of timings")
    parser.add_argument("--scenes", help="comma-separated subset of spheres_1m,spheres_1m_indented,heightfield_1m,"
                                            "heightfield_1m_ply")
    parser.add_argument("--no-validate", action="store_true", help="time only render, not also validate")
    parser.add_argument("--count", type=int, default=COUNT,
                        help="primitives per scene (smaller for a smoke run; the names still say 1m)")
    add_out_dir_argument(parser)
    args = parser.parse_args()
    binaries = dict(item.split("=", 1) for item in args.label) or {"build": DEFAULT_BINARY}
    work = args.work or tempfile.mkdtemp(prefix="raytrace_loading_")
    os.makedirs(work, exist_ok=True)
    scenes = make_scenes(work, args.count)
    if args.scenes:
        scenes = {name: scenes[name] for name in args.scenes.split(",")}
    if args.profile:
        print_profiles(binaries, scenes, work)
        return

    samples = {(label, name): [] for label in binaries for name in scenes}
    load_before = os.getloadavg()[0]
    for round_index in range(args.rounds):
        for name, (path, _) in scenes.items():
            for label, binary in binaries.items():
                samples[(label, name)].append(measure(binary, path, work, not args.no_validate))
        print(f"round {round_index + 1}/{args.rounds} done", file=sys.stderr)

    keys = ["load", "pack", "bvh_build", "load+pack", "load+pack-bvh", "validate", "user_cpu", "max_rss_mb"]
    rows = [dict({key: statistics.median(r[key] for r in samples[(label, name)]) for key in keys},
                 scene=name, mb=round(size / 1e6, 1), binary=label)
            for name, (_, size) in scenes.items() for label in binaries]
    report.write_csv(os.path.join(args.out_dir, "loading.csv"), rows, ["scene", "mb", "binary", *keys])
    text = ("# Scene loading at a million primitives: the present figures\n\n"
            f"Made by `tools/bench/loading.py`: medians of {args.rounds} interleaved rounds; seconds except "
            f"max_rss_mb. Load average {load_before:.1f} before, {os.getloadavg()[0]:.1f} after, on "
            f"{os.cpu_count()} CPUs. What the scenes are and how the loader got here: [loading.md](loading.md).\n\n"
            + report.markdown_table(["scene", "MB", "binary", *keys],
                                    [[r["scene"], r["mb"], r["binary"],
                                      *(f"{r[k]:.0f}" if k == "max_rss_mb" else f"{r[k]:.3f}" for k in keys)]
                                     for r in rows]))
    report.write_page(os.path.join(args.out_dir, "loading_table.md"), text, Raytrace(next(iter(binaries.values()))),
                      args.rounds)
    print(text)

if __name__ == "__main__":
    main()
