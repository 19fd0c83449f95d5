"""POV-Ray renders for the benchmarks: scenes exported by tools/scene2pov.py, timed.

The export itself (meshes included) is scene2pov's; this module only fixes
the benchmarks' thread count and reads POV-Ray's own parse and trace times.
"""

import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import scene2pov  # noqa: E402  (tools/scene2pov.py)
from scene2pov import export_scene_file  # noqa: E402,F401  (the benchmarks export through this module)
from timing import run_timed_with_stderr  # noqa: E402

DEFAULT_POVRAY_THREADS = 2  # the reference machine: +WT2


def command(pov_path, png_path, width, height, threads=DEFAULT_POVRAY_THREADS):
    """scene2pov's own POV-Ray command line, so the image matches ours pixel for pixel."""
    return scene2pov.povray_command(pov_path, png_path, width, height, threads)


def render_timed(pov_path, png_path, width, height, threads=DEFAULT_POVRAY_THREADS, cwd=None):
    """Render with POV-Ray; return {"wall", "parse", "trace"} seconds (the last two from its statistics)."""
    wall, stderr = run_timed_with_stderr(command(pov_path, png_path, width, height, threads), cwd=cwd)
    times = {"wall": wall}
    for key, title in (("parse", "Parse Time"), ("trace", "Trace Time")):
        match = re.search(title + r":.*\(([0-9.]+) seconds\)", stderr)
        if match:
            times[key] = float(match.group(1))
    return times
