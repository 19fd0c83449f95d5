"""Driving the Embree 3 reference (tools/bench/embree_ref) from the benchmarks.

embree_ref is built only where libembree-dev is installed, so a missing
binary becomes a printed note and no Embree rows, not a crash. It reads the
same scene files and takes the same --width/--height/--max-depth flags as
`raytrace render`, and reports its trace time (build excluded) and the rays
it traced, counted as our --stats-json counts them.
"""

import json
import os

from raytrace_cli import REPO
from timing import run_timed

DEFAULT_BINARY = os.path.join(REPO, "build", "embree_ref")
# Series name -> embree_ref --mode: one ray at a time, or 4 x 4 pixel packets.
SERIES = {"embree1": "single", "embree16": "packet16"}
LABELS = {"embree1": "Embree rtcIntersect1", "embree16": "Embree rtcIntersect16"}


def add_embree_argument(parser):
    parser.add_argument("--embree", default=DEFAULT_BINARY,
                        help="the Embree reference binary (built where libembree-dev is installed); "
                             "'' leaves Embree out")


def series(binary, notes):
    """SERIES when the binary exists, else {} with a note saying why there are no Embree rows."""
    if binary and os.access(binary, os.X_OK):
        return dict(SERIES)
    if binary:
        notes.append(f"No Embree rows: {binary} was not built (apt-get install libembree-dev, then rebuild).")
    return {}


def contender(binary, mode, scene, size_args, work_dir, output=None):
    """A timing.interleave contender: one embree_ref process; its trace time stands as `render`."""
    stats_path = os.path.join(work_dir, f"embree_{mode}.json")
    argv = [binary, scene, "--mode", mode, *size_args, "--stats-json", stats_path]
    if output:
        argv += ["-o", output]

    def run():
        wall = run_timed(argv)
        with open(stats_path, encoding="utf-8") as f:
            stats = json.load(f)
        return {"wall": wall, "render": stats["trace_s"], "mrays_per_s": stats["rays"] / stats["trace_s"] / 1e6,
                "rays": stats["rays"]}
    return run
