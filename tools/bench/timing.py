"""Wall-clock timing of whole commands, A/B interleaved, summarised robustly.

The machine these benchmarks run on is shared, so a single timing means
little: every tool here runs the contenders in alternation (one round = each
contender once, after warm-up rounds that are thrown away) and reports the
median with the min..max range, which a burst of load elsewhere widens but
rarely moves the median of.
"""

import statistics
import subprocess
import sys
import time


class Summary:
    """Median and spread of repeated measurements (seconds)."""

    def __init__(self, samples):
        if not samples:
            raise ValueError("Summary of no samples")
        self.samples = list(samples)
        self.median = statistics.median(self.samples)
        self.low = min(self.samples)
        self.high = max(self.samples)

    @property
    def spread_percent(self):
        """(max - min) / median: how much the runs disagreed."""
        return 100.0 * (self.high - self.low) / self.median if self.median > 0 else 0.0

    def __str__(self):
        return f"{self.median:.3f} s [{self.low:.3f}..{self.high:.3f}, n={len(self.samples)}]"


class CommandFailed(Exception):
    """A benchmarked command exited non-zero; carries its stderr tail."""


def run_timed(argv, cwd=None):
    """Run argv to completion; return its whole-process wall time in seconds."""
    return run_timed_with_stderr(argv, cwd)[0]


def run_timed_with_stderr(argv, cwd=None):
    """Run argv to completion; return (whole-process wall seconds, its stderr text)."""
    start = time.perf_counter()
    result = subprocess.run(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    elapsed = time.perf_counter() - start
    if result.returncode != 0:
        tail = result.stderr.strip().splitlines()[-5:]
        raise CommandFailed(f"{' '.join(argv)} exited {result.returncode}: " + " | ".join(tail))
    return elapsed, result.stderr


def interleave(contenders, rounds, warmup=1, log=sys.stderr):
    """Run each contender once per round, in the same order, `warmup` + `rounds` times.

    contenders: {name: callable() -> dict of named measurements (seconds)}.
    Returns {name: {measurement: [samples]}} for the timed rounds only.
    """
    results = {name: {} for name in contenders}
    for round_index in range(warmup + rounds):
        timed = round_index >= warmup
        label = f"round {round_index - warmup + 1}/{rounds}" if timed else f"warm-up {round_index + 1}/{warmup}"
        for name, run in contenders.items():
            measurements = run()
            if log:
                shown = ", ".join(f"{k} {v:.3f}" for k, v in measurements.items())
                print(f"  {label} {name}: {shown}", file=log, flush=True)
            if timed:
                for key, value in measurements.items():
                    results[name].setdefault(key, []).append(value)
    return results
