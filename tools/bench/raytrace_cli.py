"""Driving `raytrace render` from the benchmarks: flags, capability probes, stats.

The renderer grows flags while these tools exist (--accel, --no-specialize,
mesh objects), so every optional feature is probed from the binary itself
and a missing one becomes a printed note, not a crash.
"""

import json
import os
import subprocess
import tempfile

from timing import run_timed

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_BINARY = os.path.join(REPO, "build", "raytrace")


class Raytrace:
    def __init__(self, binary=DEFAULT_BINARY):
        if not os.access(binary, os.X_OK):
            raise SystemExit(f"{binary}: not an executable; build first "
                             "(cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && ninja -C build)")
        self.binary = binary
        self._help = None
        self._meshes = None

    def render_help(self):
        if self._help is None:
            self._help = subprocess.run([self.binary, "render", "--help"], capture_output=True,
                                        text=True).stdout
        return self._help

    def supports_flag(self, flag):
        """Whether `raytrace render --help` lists this flag (e.g. "--accel")."""
        # CLI11 prints "-q,--quiet" and "--accel TEXT:{...}": split on commas, keep the option part.
        return any(flag in word.split(",")
                   for line in self.render_help().splitlines() for word in line.split())

    def supports_meshes(self):
        """Render a one-triangle OBJ mesh at 4x4: the loader either knows 'mesh' or rejects it."""
        if self._meshes is None:
            with tempfile.TemporaryDirectory(prefix="bench_probe_") as tmp:
                with open(os.path.join(tmp, "t.obj"), "w") as f:
                    f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
                scene = {"version": 1,
                         "camera": {"eye": [0, 0, -3], "look_at": [0, 0, 0]},
                         "render": {"width": 4, "height": 4, "max_depth": 0},
                         "lights": [{"type": "point", "position": [0, 0, -5]}],
                         "materials": {"m": {}},
                         "objects": [{"type": "mesh", "file": "t.obj", "material": "m"}]}
                with open(os.path.join(tmp, "s.json"), "w") as f:
                    json.dump(scene, f)
                result = subprocess.run([self.binary, "render", os.path.join(tmp, "s.json"), "-o",
                                         os.path.join(tmp, "s.png"), "-q"], capture_output=True)
                self._meshes = result.returncode == 0
        return self._meshes

    def render(self, scene, output, args=(), stats_path=None):
        """Run one render; return (whole-process wall seconds, --stats-json dict or None)."""
        argv = [self.binary, "render", scene, "-o", output, "-q", *args]
        if stats_path:
            argv += ["--stats-json", stats_path]
        wall = run_timed(argv)
        if not stats_path:
            return wall, None
        with open(stats_path, encoding="utf-8") as f:
            return wall, json.load(f)

    def device_name(self):
        """The device `raytrace devices` marks as default (else the first listed), for chart titles."""
        out = subprocess.run([self.binary, "devices"], capture_output=True, text=True).stdout
        listed, current = [], None
        for line in out.splitlines():
            if line[:1].isdigit() and ": " in line:
                current = line.split(": ", 1)[1]
                listed.append(current)
            elif "(default)" in line and current:
                return current
        return listed[0] if listed else "unknown device"

    def device_and_driver(self):
        """(device, 'name info') as the renderer reports them in --stats-json, from an 8x8 render."""
        with tempfile.TemporaryDirectory(prefix="bench_probe_") as tmp:
            scene = os.path.join(REPO, "scenes", "shadow.json")
            _, stats = self.render(scene, os.path.join(tmp, "p.png"), ["--width", "8", "--height", "8"],
                                   os.path.join(tmp, "p.json"))
        driver = stats.get("driver", {})
        return stats.get("device", "unknown device"), f"{driver.get('name', '?')} {driver.get('info', '?')}"


def add_binary_argument(parser):
    """--binary: the raytrace under test (default: this checkout's build/raytrace)."""
    parser.add_argument("--binary", default=DEFAULT_BINARY)


def add_rounds_arguments(parser, rounds, warmup=1):
    """--rounds (timed, interleaved) and, unless warmup is None, --warmup (thrown away)."""
    parser.add_argument("--rounds", type=int, default=rounds)
    if warmup is not None:
        parser.add_argument("--warmup", type=int, default=warmup)


def add_size_arguments(parser):
    """--width and --height of the benchmark image: the issue's 1920x1080."""
    parser.add_argument("--width", type=int, default=1920)
    parser.add_argument("--height", type=int, default=1080)


def add_max_depth_argument(parser):
    """--max-depth of the benchmark renders: 5, the scenes' own setting."""
    parser.add_argument("--max-depth", type=int, default=5)


def add_out_dir_argument(parser):
    """--out-dir for tables and charts: docs/bench."""
    parser.add_argument("--out-dir", default=os.path.join(REPO, "docs", "bench"))


def size_flags(width, height, max_depth):
    """The render flags for the size and depth the arguments above chose."""
    return ["--width", str(width), "--height", str(height), "--max-depth", str(max_depth)]


def add_benchmark_arguments(parser, rounds, old_binary=False):
    """Every flag the A/B benchmarks share, each declared once above."""
    add_binary_argument(parser)
    add_rounds_arguments(parser, rounds)
    add_size_arguments(parser)
    add_max_depth_argument(parser)
    add_out_dir_argument(parser)
    if old_binary:  # the before-and-after benchmarks
        parser.add_argument("--old", required=True, help="the binary before the change")
