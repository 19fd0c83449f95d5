"""The speed-against-accuracy chart: one point per method set, Pareto front, default marked."""

import matplotlib

matplotlib.use("Agg")  # headless: no display on the benchmark machines
import matplotlib.pyplot as plt  # noqa: E402

ERRORS = [("linear_rmse", "linear RMSE against float64"),
          ("fraction_over_1_level", "fraction of 8-bit pixels > 1 level off")]


def pareto_front(rows, error_key):
    """Rows no other row beats in both render time and error, fastest first."""
    front, best_error = [], float("inf")
    for row in sorted(rows, key=lambda r: (r["render_s"], r[error_key])):
        if row[error_key] < best_error:
            front.append(row)
            best_error = row[error_key]
    return front


def draw_chart(rows, path, title):
    """Two panels (RMSE, 8-bit fraction) of time per frame against error on a log axis.

    A log axis cannot show 0: sets that match the reference exactly (the
    reference itself at least) are drawn at half the smallest non-zero error
    and said so in the legend.
    """
    figure, axes = plt.subplots(1, 2, figsize=(13, 5.5), constrained_layout=True)
    for axis, (key, description) in zip(axes, ERRORS):
        nonzero = [r[key] for r in rows if r[key] > 0]
        floor = min(nonzero) / 2 if nonzero else 1e-9

        def shown(row):
            return row[key] if row[key] > 0 else floor

        for precision, colour in (("float32", "tab:blue"), ("float64", "tab:orange")):
            points = [r for r in rows if r["precision"] == precision]
            axis.scatter([r["render_s"] * 1e3 for r in points], [shown(r) for r in points], s=18,
                         color=colour, alpha=0.7, label=precision)
        front = pareto_front(rows, key)
        axis.plot([r["render_s"] * 1e3 for r in front], [shown(r) for r in front], "-", color="tab:green",
                  label="Pareto front")
        for row in front:
            axis.annotate(f"{row['triangle']}/{row['sphere']}/{row['cylinder']}/{row['offset']}",
                          (row["render_s"] * 1e3, shown(row)), fontsize=6, xytext=(4, 3),
                          textcoords="offset points")
        for row in rows:
            if row["is_default"]:
                axis.scatter([row["render_s"] * 1e3], [shown(row)], s=160, marker="*", color="tab:red",
                             zorder=3, label="default set")
        axis.axhline(floor, color="grey", linewidth=0.5, linestyle=":", label=f"error 0 drawn at {floor:.2g}")
        axis.set_yscale("log")
        axis.set_xlabel("GPU render time per frame (ms, median)")
        axis.set_ylabel(description)
        axis.grid(True, which="both", linewidth=0.3)
        axis.legend(fontsize=7)
    figure.suptitle(title)
    figure.savefig(path, dpi=110)
    plt.close(figure)
