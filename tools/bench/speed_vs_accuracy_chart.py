"""The speed-against-accuracy charts: one point per method set, Pareto front, default marked.

draw_chart: one scene, GPU time in ms (bars: min..max over the runs).
draw_summary_chart: every scene, time relative to the default set (median over
the scenes; bars: min..max over the scenes) against the worst error on any scene.
"""

import matplotlib

matplotlib.use("Agg")  # headless: no display on the benchmark machines
import matplotlib.pyplot as plt  # noqa: E402

ERRORS = [("linear_rmse", "linear RMSE against float64"),
          ("fraction_over_1_level", "fraction of 8-bit pixels > 1 level off")]
SUMMARY_ERRORS = [("worst_linear_rmse", "worst linear RMSE against float64, over the scenes"),
                  ("worst_fraction_over_1_level", "worst fraction of 8-bit pixels > 1 level off")]


def pareto_front(rows, error_key, time_key="render_s"):
    """Rows no other row beats in both time and error, fastest first."""
    front, best_error = [], float("inf")
    for row in sorted(rows, key=lambda r: (r[time_key], r[error_key])):
        if row[error_key] < best_error:
            front.append(row)
            best_error = row[error_key]
    return front


def method_label(row):
    return f"{row['triangle']}/{row['sphere']}/{row['cylinder']}/{row['offset']}/{row['precision']}"


def _panels(rows, path, title, errors, x, x_low, x_high, time_key, xlabel):
    """Two panels of time against error on a log axis, one per error measure.

    A log axis cannot show 0: sets that match the reference exactly (the
    reference itself at least) are drawn at half the smallest non-zero error
    and said so in the legend.
    """
    figure, axes = plt.subplots(1, 2, figsize=(13, 5.5), constrained_layout=True)
    for axis, (key, description) in zip(axes, errors):
        nonzero = [r[key] for r in rows if r[key] > 0]
        floor = min(nonzero) / 2 if nonzero else 1e-9

        def shown(row):
            return row[key] if row[key] > 0 else floor

        for precision, colour in (("float32", "tab:blue"), ("float64", "tab:orange")):
            points = [r for r in rows if r["precision"] == precision]
            axis.errorbar([x(r) for r in points], [shown(r) for r in points],
                          xerr=[[x(r) - x_low(r) for r in points], [x_high(r) - x(r) for r in points]],
                          fmt="o", markersize=4, elinewidth=0.6, color=colour, alpha=0.7, label=precision)
        front = pareto_front(rows, key, time_key)
        axis.plot([x(r) for r in front], [shown(r) for r in front], "-", color="tab:green", label="Pareto front")
        for row in front:
            axis.annotate(method_label(row), (x(row), shown(row)), fontsize=6, xytext=(4, 3),
                          textcoords="offset points")
        for row in rows:
            if row["is_default"]:
                axis.scatter([x(row)], [shown(row)], s=160, marker="*", color="tab:red", zorder=3,
                             label="default set")
        axis.axhline(floor, color="grey", linewidth=0.5, linestyle=":", label=f"error 0 drawn at {floor:.2g}")
        axis.set_yscale("log")
        axis.set_xlabel(xlabel)
        axis.set_ylabel(description)
        axis.grid(True, which="both", linewidth=0.3)
        axis.legend(fontsize=7)
    figure.suptitle(title)
    figure.savefig(path, dpi=110)
    plt.close(figure)


def draw_chart(rows, path, title):
    _panels(rows, path, title, ERRORS, lambda r: r["render_s"] * 1e3, lambda r: r["render_min_s"] * 1e3,
            lambda r: r["render_max_s"] * 1e3, "render_s", "GPU render time per frame (ms, median; bar: min..max)")


def draw_summary_chart(sets, path, title):
    _panels(sets, path, title, SUMMARY_ERRORS, lambda s: s["time_ratio_median"], lambda s: s["time_ratio_min"],
            lambda s: s["time_ratio_max"], "time_ratio_median",
            "GPU time relative to the default set (median over the scenes; bar: min..max)")
