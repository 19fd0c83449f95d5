#!/usr/bin/python3
"""Whole-process start-up (issue 10 part 2): what a command costs from exec to exit.

Times, interleaved, an old and a new binary on: `--version`, `validate` of
the showcase, a 64x36 render of the showcase to PNG and the showcase at the
benchmark size (1920x1080, depth 5) to PNG. Whole-process wall time, as a
user's shell sees it; the 1080p row is dominated by the kernel, the others
by loading libraries, creating the device and compiling the pipeline.
The renderer's kernel cache (host/vk/kernel_cache.h) lives in a folder of
this run's own: warm after the warm-up round, except in the row that gives
each run of the new binary an empty one. lavapipe's own cache of machine code
(MESA_SHADER_CACHE_DIR) stays warm in every row: a kernel new to it also waits
about 0.5 s for LLVM.
Writes docs/bench/startup.csv and .md.

The old binary is a build of the commit before the change, e.g.
  git worktree add /tmp/rt-old af48b2c && cmake -S /tmp/rt-old -B /tmp/rt-old/build -G Ninja \\
      -DCMAKE_BUILD_TYPE=Release -DRT_BUILD_TESTS=OFF && ninja -C /tmp/rt-old/build raytrace

Usage: tools/bench/startup.py --old OLD_BINARY [--binary NEW_BINARY] [--rounds K] [--out-dir DIR]
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile

import report
from raytrace_cli import REPO, Raytrace, add_benchmark_arguments, size_flags
from timing import Summary, interleave, run_timed

SHOWCASE = os.path.join(REPO, "scenes", "showcase.json")
PHASES = ["load", "device", "pipeline", "render", "write", "total"]
COLUMNS = ["command", "old_s", "old_min_s", "old_max_s", "new_s", "new_min_s", "new_max_s", "new_over_old"]


SMALL = "render showcase 64x36 png"


def commands(args, out_dir):
    """(label, argv after the binary, whether the new binary's kernel cache starts empty) for every timed command."""
    big = size_flags(args.width, args.height, args.max_depth)
    small = ["render", SHOWCASE, "--width", "64", "--height", "36", "--quiet", "-o", os.path.join(out_dir, "small.png")]
    return [
        ("--version", ["--version"], False),
        ("validate showcase", ["validate", SHOWCASE], False),
        (SMALL, small, False),
        (SMALL + ", kernel cache empty", small, True),
        (f"render showcase {args.width}x{args.height} png", ["render", SHOWCASE, *big, "--quiet",
                                                             "-o", os.path.join(out_dir, "big.png")], False),
    ]


def run_with_empty_cache(argv, out_dir):
    """run_timed with RAYTRACE_CACHE_DIR a new, empty folder for this run only."""
    warm = os.environ["RAYTRACE_CACHE_DIR"]
    os.environ["RAYTRACE_CACHE_DIR"] = tempfile.mkdtemp(dir=out_dir)
    try:
        return run_timed(argv)
    finally:
        os.environ["RAYTRACE_CACHE_DIR"] = warm


def phase_medians(binaries, rounds, out_dir):
    """Medians of --stats-json time_s phases of the 64x36 render (inside the process),
    {name: {phase: seconds}}, the binaries alternating."""
    samples = {name: {p: [] for p in PHASES} for name in binaries}
    stats = os.path.join(out_dir, "stats.json")
    for _ in range(rounds):
        for name, binary in binaries.items():
            subprocess.run([binary, "render", SHOWCASE, "--width", "64", "--height", "36", "--quiet",
                            "-o", os.path.join(out_dir, "phases.png"), "--stats-json", stats], check=True)
            with open(stats, encoding="utf-8") as f:
                times = json.load(f)["time_s"]
            for p in PHASES:
                samples[name][p].append(times[p])
    return {name: {p: statistics.median(v) for p, v in s.items()} for name, s in samples.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_benchmark_arguments(parser, rounds=7, old_binary=True)
    parser.add_argument("--old-label", default="af48b2c", help="the commit OLD was built from, for the table")
    args = parser.parse_args()
    # Timing runs go without the validation layer, like a user's.
    os.environ.pop("RAYTRACE_VALIDATION", None)
    rows = []
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as out_dir:
        os.environ["RAYTRACE_CACHE_DIR"] = os.path.join(out_dir, "kernel-cache")
        os.environ.pop("RAYTRACE_CACHE_DISABLE", None)
        for label, argv, empty_cache in commands(args, out_dir):
            print(label, flush=True)
            new = (lambda: {"s": run_with_empty_cache([args.binary, *argv], out_dir)}) if empty_cache else \
                (lambda: {"s": run_timed([args.binary, *argv])})
            results = interleave({"old": lambda: {"s": run_timed([args.old, *argv])}, "new": new},
                                 rounds=args.rounds, warmup=args.warmup)
            old, new = Summary(results["old"]["s"]), Summary(results["new"]["s"])
            rows.append({"command": label, "old_s": old.median, "old_min_s": old.low, "old_max_s": old.high,
                         "new_s": new.median, "new_min_s": new.low, "new_max_s": new.high,
                         "new_over_old": new.median / old.median})
        phases = phase_medians({"old": args.old, "new": args.binary}, args.rounds, out_dir)
    load = f"1-minute load average {load_before:.1f} at the start, {os.getloadavg()[0]:.1f} at the end " \
           f"({os.cpu_count()} CPUs)."
    report.write_csv(os.path.join(args.out_dir, "startup.csv"), rows, COLUMNS)
    table = report.markdown_table(
        ["command", f"old ({args.old_label})", "new", "new / old"],
        [[r["command"], f"{r['old_s'] * 1000:.0f} ms [{r['old_min_s'] * 1000:.0f}..{r['old_max_s'] * 1000:.0f}]",
          f"{r['new_s'] * 1000:.0f} ms [{r['new_min_s'] * 1000:.0f}..{r['new_max_s'] * 1000:.0f}]",
          f"{r['new_over_old']:.2f}"] for r in rows])
    text = ("# Start-up: whole-process time per command\n\n"
            "Generated by `tools/bench/startup.py`; do not edit by hand. Wall time from exec to exit, "
            "the Vulkan validation layer off. " + report.noisy_machine_note(args.rounds, args.warmup) + " "
            + load + "\n\n"
            + table + "\n## Inside the 64x36 render\n\n"
            "Medians of `--stats-json` `time_s` over as many interleaved runs (ray counting on, so the kernel differs "
            "slightly from the timed runs; the kernel cache warm). `device` is the creation time itself (on a thread while the "
            "scene loads); `pipeline` is lavapipe turning the kernel's SPIR-V into the specialized "
            "pipeline.\n\n"
            + report.markdown_table(["phase", "old s", "new s"],
                                    [[p, f"{phases['old'][p]:.4f}", f"{phases['new'][p]:.4f}"] for p in PHASES])
            + "\n## Where the 64x36 render's time goes, and what did not shorten it\n\n"
            "One-off experiments (not repeated by this script), Mesa 25.0.7 on the 2-core machine:\n\n"
            "- `perf record` of the whole 64x36 render: 43 % of the samples in the kernel (page faults, "
            "reading the libraries), 42 % in `libvulkan_lvp.so` itself (SPIR-V to NIR and NIR passes), "
            "1.7 % in LLVM: llvmpipe's disk cache holds the compiled machine code, so what is left of the "
            "pipeline is lavapipe's front end.\n"
            "- A `VkPipelineCache` loaded from the previous run's `vkGetPipelineCacheData`: lavapipe "
            "returns 32 bytes (the header alone), as Mesa 22.3 did, and the pipeline took 0.17 s with it "
            "and 0.13-0.17 s without (4 alternating runs): it caches nothing, so no cache file is kept.\n"
            "- Kept: the SPIR-V built with glslang's `-Os` (SPIRV-Tools' size passes; "
            "`cmake/EmbedShaders.cmake`): 139 KB -> 125 KB, and the pipeline took 0.09-0.13 s against "
            "0.16-0.22 s for the unoptimized module (5 alternating runs; spirv-opt -O gave the same), "
            "with the same images (11 seed and 3 stress scenes at 320x180 with AOVs and four method "
            "sets, oiiotool --fail 0).\n"
            "- The four method constants compiled in as plain constants instead of specialization "
            "constants: the SPIR-V shrank by 0.2 % (glslang removes no dead branch) and the pipeline took "
            "as long (0.13-0.18 s, 5 alternating runs).\n"
            "- Kept: the first pass's kernel specialized by SPIRV-Tools (its values written in and frozen, "
            "spec-constant ops folded, dead branches and functions removed: the showcase's 125 KB -> 61 KB) "
            "on a thread while the device starts (`host/vk/specialize_spirv.cpp`); the pipeline phase "
            "0.077-0.113 -> 0.055-0.065 s, the whole 64x36 render 0.168 -> 0.159 s (medians of 20 "
            "interleaved rounds), the same pixels ([attempts.md](attempts.md)).\n"
            "- Kept: that kernel kept in a cache on disk (`host/vk/kernel_cache.cpp`; `$XDG_CACHE_HOME/raytrace`, "
            "[cli.md](../cli.md#environment)), so that a scene rendered before gives the driver its specialized "
            "kernel as soon as the device is up, without the optimizer's 25-60 ms: the whole 64x36 render "
            "0.203 -> 0.166 s, the median of the per-round ratios 0.82 (20 interleaved rounds against the "
            "binary before it, in a slow stretch), the same pixels. The row with an empty cache is what a "
            "render costs whose kernel is not in this cache but is in lavapipe's own cache of machine code "
            "(`MESA_SHADER_CACHE_DIR`); a kernel new to both also waits for LLVM, about 0.5 s more at 64x36.\n"
            "- Kept: the scene packed and that kernel's specialization started before the wait for the "
            "device choice (which waits for the Vulkan loader to open every driver), so that a kernel not in "
            "the cache is made while the driver loads: a scene's first 64x36 render 199.5 -> 170.5 ms (ratio "
            "0.85, 16 interleaved rounds, each with an empty cache), the warm one unchanged.\n"
            "- Kept: five more SPIRV-Tools passes after the specialization (private variables to SSA values, "
            "conditional constant propagation, dead branches, aggressive dead-code removal): the showcase's "
            "kernel 61 KB -> 41 KB, the pipeline phase 0.050 -> 0.032 s for about 12 ms more of the "
            "optimizer; the whole 64x36 render 128.4 -> 116.1 ms with the cache warm (ratio 0.92) and "
            "113.9 -> 113.6 ms with it empty (0.94), 16 interleaved rounds each, the same pixels. The first 24 "
            "passes of `spirv-opt -O` saved as much in 40 ms of optimizer "
            "([attempts.md](attempts.md)).\n")
    report.write_page(os.path.join(args.out_dir, "startup.md"), text, Raytrace(args.binary), args.rounds)
    print(table)


if __name__ == "__main__":
    main()
