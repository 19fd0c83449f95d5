#!/usr/bin/python3
"""Where the time of one render goes (issue 4): phase breakdown and start-up cost.

Interleaves a full showcase render and a 64x64 one for --rounds rounds and
reports the median of every phase of --stats-json (load, pack, device =
instance + device creation, pipeline, upload, render = GPU dispatch from
timestamps, readback, write = image encode), plus the process overhead
outside them (exec, dynamic loading, teardown: wall time minus time_s.total).
The tiny render shows what start-up costs a small job, and `raytrace --version`
what a process costs that loads the binary and does nothing. Writes docs/bench/profile.md.

Usage: tools/bench/profile.py [--rounds K] [--width W --height H]
"""

import argparse
import os
import tempfile

import report
from raytrace_cli import REPO, Raytrace, add_benchmark_arguments
from timing import Summary, interleave, run_timed

PHASES = [("load", "scene load (parse, validate)"), ("pack", "pack scene for the GPU"),
          ("device", "Vulkan instance + device"), ("pipeline", "pipeline (shader compile)"),
          ("upload", "buffer upload"), ("render", "render (GPU dispatch, timestamps)"),
          ("readback", "readback"), ("write", "image encode + write")]
STARTUP_PHASES = ("device", "pipeline")
STARTUP_TARGET_S = 0.100  # the target for instance + device + pipeline
TINY_SIZE = 64


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_benchmark_arguments(parser, rounds=3)
    parser.add_argument("--scene", default=os.path.join(REPO, "scenes", "showcase.json"))
    args = parser.parse_args()

    raytrace = Raytrace(args.binary)
    with tempfile.TemporaryDirectory(prefix="bench_profile_") as work_dir:
        def contender(width, height):
            def run():
                wall, stats = raytrace.render(args.scene, os.path.join(work_dir, "out.png"),
                                              ["--width", str(width), "--height", str(height),
                                               "--max-depth", str(args.max_depth)],
                                              os.path.join(work_dir, "stats.json"))
                times = {key: stats["time_s"][key] for key, _ in PHASES}
                times["total"] = stats["time_s"]["total"]
                times["wall"] = wall
                return times
            return run

        full, tiny = f"{args.width}x{args.height}", f"{TINY_SIZE}x{TINY_SIZE}"
        samples = interleave({full: contender(args.width, args.height), tiny: contender(TINY_SIZE, TINY_SIZE),
                              "version": lambda: {"wall": run_timed([args.binary, "--version"])}},
                             args.rounds, args.warmup)
    bare_process = Summary(samples.pop("version")["wall"]).median
    median = {size: {key: Summary(values).median for key, values in measured.items()}
              for size, measured in samples.items()}
    for size in median:
        median[size]["overhead"] = median[size]["wall"] - median[size]["total"]
        median[size]["startup"] = sum(median[size][key] for key in STARTUP_PHASES)

    def share(size, key):
        return f"{100 * median[size][key] / median[size]['wall']:.1f} %"

    rows = [[title, f"{median[full][key]:.4f}", share(full, key), f"{median[tiny][key]:.4f}", share(tiny, key)]
            for key, title in PHASES + [("overhead", "process start + exit (wall - total)")]]
    rows.append(["**whole process (wall)**", f"**{median[full]['wall']:.4f}**", "100 %",
                 f"**{median[tiny]['wall']:.4f}**", "100 %"])
    startup = median[tiny]["startup"]
    text = "\n".join([
        "### Where the time goes", "",
        f"One render of {os.path.relpath(args.scene, REPO)} at {full} (depth {args.max_depth}) and at {tiny}, "
        f"on {raytrace.device_name()}; seconds, medians of the phases of `--stats-json`. "
        + report.noisy_machine_note(args.rounds, args.warmup), "",
        report.markdown_table(["phase", f"{full} s", "share", f"{tiny} s", "share"], rows),
        f"Start-up (instance + device + pipeline): {1e3 * startup:.0f} ms at {tiny} "
        f"({1e3 * median[full]['startup']:.0f} ms at {full}); target under {1e3 * STARTUP_TARGET_S:.0f} ms: "
        f"{'met' if startup < STARTUP_TARGET_S else 'not met'}.", "",
        f"`raytrace --version`, a process that loads the binary and its shared libraries and does nothing, "
        f"takes {1e3 * bare_process:.0f} ms of wall time: most of the process overhead above is dynamic "
        "loading, not Vulkan.", ""])
    report.write_page(os.path.join(args.out_dir, "profile.md"), text, raytrace, args.rounds)
    print(text)


if __name__ == "__main__":
    main()
