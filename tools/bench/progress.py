#!/usr/bin/python3
"""Progress steps against render time (issue 14): does a finer bar slow the render?

On a terminal the bar moves a percent at a time: the kernel counts its
finished invocations and the renderer reads the count every 2 ms while it
waits for a tile (host/cli/progress.h). An old binary drew the bar from four
1080p tiles; a first design cut the image into 50 tiles instead and cost 13 %.
This times, interleaved, the showcase at the benchmark size (1920x1080, depth
5) with stderr on a pseudo-terminal (script(1)), so both binaries draw a bar:

  old, bar      the binary before the change (four tiles)
  new, bar      this build (four tiles, counted within each)
  new, quiet    this build without a bar (-q)
  new, quiet, 50 tiles
                this build with --tile-pixels set to a 50th of the image: what
                the first design's tile count alone costs

and reads `time_s.render` (GPU time, the sum of the dispatches' timestamps)
and `time_s.render_wall` (the tile loop's wall clock, readback included) from
--stats-json. Writes docs/bench/progress.csv and .md. Run it under
`chrt -f 5` where allowed, so that other load on the machine moves it less.

Usage: tools/bench/progress.py --old OLD_BINARY [--binary NEW] [--rounds K] [--out-dir DIR]
"""

import argparse
import json
import os
import resource
import shlex
import subprocess
import tempfile

import report
from raytrace_cli import REPO, Raytrace, add_benchmark_arguments, size_flags
from timing import Summary, interleave

SHOWCASE = os.path.join(REPO, "scenes", "showcase.json")
MEASURES = ["render", "render_wall", "cpu"]
COLUMNS = ["contender", "tiles", "render_s", "render_min_s", "render_max_s", "render_wall_s", "cpu_s", "cpu_min_s",
           "cpu_max_s", "over_old_bar"]


def contender(binary, argv, stats_path, on_terminal, tiles_seen):
    """A run of binary with argv: its --stats-json GPU and tile-loop times, and
    the CPU time of the whole process (user + system, all threads), which
    other load on the machine slows far less than it slows wall time."""
    def run():
        stats = run_with_stats(binary, argv, stats_path, on_terminal)
        tiles_seen.add(stats["tiles"])
        return {"render": stats["time_s"]["render"], "render_wall": stats["time_s"]["render_wall"],
                "cpu": stats["cpu_s"]}
    return run


def run_with_stats(binary, argv, stats_path, on_terminal):
    """--stats-json of one run, with "cpu_s" added."""
    command = [binary, *argv, "--stats-json", stats_path]
    if on_terminal:  # script -e returns the command's exit status
        command = ["script", "-qec", shlex.join(command), "/dev/null"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(stats_path, encoding="utf-8") as f:
        stats = json.load(f)
    stats["cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return stats


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_benchmark_arguments(parser, rounds=7, old_binary=True)
    args = parser.parse_args()
    os.environ.pop("RAYTRACE_VALIDATION", None)
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as out_dir:
        argv = ["render", SHOWCASE, *size_flags(args.width, args.height, args.max_depth),
                "-o", os.path.join(out_dir, "out.png")]
        stats = os.path.join(out_dir, "stats.json")
        fiftieth = ["--tile-pixels", str(args.width * max(1, args.height // 50))]
        names = ["old, bar", "new, bar", "new, quiet", "new, quiet, 50 tiles"]
        tiles = {name: set() for name in names}
        results = interleave({
            names[0]: contender(args.old, argv, stats, True, tiles[names[0]]),
            names[1]: contender(args.binary, argv, stats, True, tiles[names[1]]),
            names[2]: contender(args.binary, [*argv, "-q"], stats, False, tiles[names[2]]),
            names[3]: contender(args.binary, [*argv, "-q", *fiftieth], stats, False, tiles[names[3]]),
        }, rounds=args.rounds, warmup=args.warmup)
    load = f"1-minute load average {load_before:.1f} at the start, {os.getloadavg()[0]:.1f} at the end " \
           f"({os.cpu_count()} CPUs)."
    summaries = {name: {m: Summary(results[name][m]) for m in MEASURES} for name in results}
    base = summaries["old, bar"]["render"].median
    rows = [{"contender": name, "tiles": "/".join(str(t) for t in sorted(tiles[name])),
             "render_s": s["render"].median, "render_min_s": s["render"].low, "render_max_s": s["render"].high,
             "render_wall_s": s["render_wall"].median, "cpu_s": s["cpu"].median, "cpu_min_s": s["cpu"].low,
             "cpu_max_s": s["cpu"].high, "over_old_bar": s["render"].median / base}
            for name, s in summaries.items()]
    report.write_csv(os.path.join(args.out_dir, "progress.csv"), rows, COLUMNS)
    table = report.markdown_table(
        ["contender", "tiles", "GPU time (time_s.render)", "tile loop (render_wall)", "GPU time / old, bar",
         "process CPU time"],
        [[r["contender"], r["tiles"],
          f"{r['render_s'] * 1000:.0f} ms [{r['render_min_s'] * 1000:.0f}..{r['render_max_s'] * 1000:.0f}]",
          f"{r['render_wall_s'] * 1000:.0f} ms", f"{r['over_old_bar']:.3f}",
          f"{r['cpu_s']:.2f} s [{r['cpu_min_s']:.2f}..{r['cpu_max_s']:.2f}]"] for r in rows])
    text = ("# Progress steps: render time with a finer bar\n\n"
            "Generated by `tools/bench/progress.py`; do not edit by hand. The showcase at "
            f"{args.width}x{args.height}, depth {args.max_depth}, stderr on a pseudo-terminal (script(1)) "
            "for the bar rows; medians [min..max] of `--stats-json` times and of the process's CPU time "
            "(user + system, every thread: the pipeline compile and the render's work, which load elsewhere "
            "inflates far less than wall time). "
            + report.noisy_machine_note(args.rounds, args.warmup) + " " + load + "\n\n" + table)
    report.write_page(os.path.join(args.out_dir, "progress.md"), text, Raytrace(args.binary), args.rounds)
    print(table)


if __name__ == "__main__":
    main()
