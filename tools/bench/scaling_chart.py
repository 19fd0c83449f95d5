"""The scaling chart: render and whole-command time against primitive count, log-log."""

import math

import matplotlib

matplotlib.use("Agg")  # headless: no display on the benchmark machines
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [("render_s", "render time (s): GPU for ours, trace for POV-Ray and Embree"),
          ("whole_s", "whole command wall time (s)")]


def draw_chart(rows, path, title):
    """One line per (family, method) in each panel."""
    figure, axes = plt.subplots(1, 2, figsize=(13, 5.5), constrained_layout=True)
    lines = sorted({(r["family"], r["method"]) for r in rows})
    for axis, (key, description) in zip(axes, PANELS):
        for family, method in lines:
            points = sorted((r["primitives"], r[key]) for r in rows
                            if r["family"] == family and r["method"] == method and not math.isnan(r[key]))
            if points:
                axis.plot(*zip(*points), marker="o" if family == "spheres" else "s",
                          linestyle="-" if family == "spheres" else "--", label=f"{family}: {method}")
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.set_xlabel("primitives")
        axis.set_ylabel(description)
        axis.grid(True, which="both", linewidth=0.3)
        axis.legend(fontsize=8)
    figure.suptitle(title)
    figure.savefig(path, dpi=110)
    plt.close(figure)
