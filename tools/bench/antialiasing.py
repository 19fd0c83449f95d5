#!/usr/bin/python3
"""Anti-aliasing and ray-tree pruning against accuracy (issue 13), on scenes/whitted1980.json.

Settings: N = 1..8 samples per axis (every pixel N x N), N = 4 adaptive with
thresholds from 0.5 down to 0, and min_weight 0, 1/1024, 1/256 at one sample.
Each is rendered --rounds times, interleaved across settings so load elsewhere
hits every setting alike; the GPU time is the median of time_s.render. The
error is against a 16 x 16 float64 render of the same scene: linear RMSE of
the EXR and the fraction of 8-bit pixels more than one level off. Writes
docs/bench/antialiasing.csv, .md and the chart .png.

Usage: tools/bench/antialiasing.py [--rounds N] [--width W --height H]
"""

import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import image_compare  # noqa: E402
import report  # noqa: E402
from raytrace_cli import REPO, Raytrace  # noqa: E402
from timing import Summary, interleave  # noqa: E402

SCENE = os.path.join(REPO, "scenes", "whitted1980.json")
COLUMNS = ["setting", "samples", "aa_threshold", "min_weight", "render_s", "render_min_s", "render_max_s",
           "primary_rays", "supersampled_pixels", "linear_rmse", "fraction_over_1_level"]


def settings():
    """(name, flags, row fields) of every setting measured."""
    out = []
    for n in range(1, 9):
        out.append((f"N={n}", ["--samples", str(n)], {"samples": n, "aa_threshold": "", "min_weight": 0}))
    for t in (0.5, 0.25, 0.1, 0.05, 0.02, 0.01, 0.0):
        out.append((f"N=4 T={t:g}", ["--samples", "4", "--aa-threshold", str(t)],
                    {"samples": 4, "aa_threshold": t, "min_weight": 0}))
    return out


def with_min_weight(scene, weight, directory):
    """A copy of the scene with render.min_weight set (there is no flag for it)."""
    import json
    with open(scene, encoding="utf-8") as f:
        data = json.load(f)
    data["render"]["min_weight"] = weight
    path = os.path.join(directory, f"whitted1980_min_weight_{weight:g}.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f)
    return path


def draw(rows, path):
    figure, axes = plt.subplots(1, 2, figsize=(13, 5.5), constrained_layout=True)
    for axis, (key, label) in zip(axes, (("linear_rmse", "linear RMSE against 16x16 float64"),
                                         ("fraction_over_1_level", "fraction of 8-bit pixels > 1 level off"))):
        for group, colour, test in (("N x N", "tab:blue", lambda r: r["aa_threshold"] == "" and r["min_weight"] == 0),
                                    ("N = 4 adaptive", "tab:orange", lambda r: r["aa_threshold"] != ""),
                                    ("min_weight", "tab:green", lambda r: r["min_weight"] != 0)):
            points = [r for r in rows if test(r)]
            axis.plot([r["render_s"] * 1e3 for r in points], [max(r[key], 1e-7) for r in points], "o-",
                      color=colour, label=group)
            for r in points:
                axis.annotate(r["setting"], (r["render_s"] * 1e3, max(r[key], 1e-7)), fontsize=6,
                              xytext=(4, 3), textcoords="offset points")
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.set_xlabel("GPU render time per frame (ms, median)")
        axis.set_ylabel(label)
        axis.grid(True, which="both", linewidth=0.3)
        axis.legend(fontsize=7)
    figure.suptitle("whitted1980: anti-aliasing and min_weight, time against error")
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=os.path.join(REPO, "build", "raytrace"))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--width", type=int, default=960)
    parser.add_argument("--height", type=int, default=540)
    parser.add_argument("--reference-samples", type=int, default=16)
    parser.add_argument("--out-dir", default=os.path.join(REPO, "docs", "bench"))
    args = parser.parse_args()
    raytrace = Raytrace(args.binary)
    size = ["--width", str(args.width), "--height", str(args.height)]
    with tempfile.TemporaryDirectory() as work:
        reference_exr = os.path.join(work, "reference.exr")
        reference_png = os.path.join(work, "reference.png")
        ref = ["--samples", str(args.reference_samples), "--precision", "float64"]
        for out in (reference_exr, reference_png):
            raytrace.render(SCENE, out, size + ref)

        cases = [(name, SCENE, flags, fields) for name, flags, fields in settings()]
        for weight in (1.0 / 1024, 1.0 / 256):
            cases.append((f"min_weight={weight:g}", with_min_weight(SCENE, weight, work), [],
                          {"samples": 1, "aa_threshold": "", "min_weight": weight}))
        last = {}

        def contender(name, scene, flags):
            def run():
                png = os.path.join(work, f"{name}.png".replace(" ", "_"))
                _, stats = raytrace.render(scene, png, size + flags, os.path.join(work, "stats.json"))
                last[name] = stats
                return {"render": stats["time_s"]["render"]}
            return run

        samples = interleave({name: contender(name, scene, flags) for name, scene, flags, _ in cases},
                             args.rounds, warmup=0)
        rows = []
        for name, scene, flags, fields in cases:
            exr = os.path.join(work, f"{name}.exr".replace(" ", "_"))
            raytrace.render(scene, exr, size + flags)
            render = Summary(samples[name]["render"])
            rows.append(dict(fields, setting=name, render_s=render.median, render_min_s=render.low,
                             render_max_s=render.high, primary_rays=last[name]["rays"]["primary"],
                             supersampled_pixels=last[name]["pixels"]["supersampled"],
                             linear_rmse=image_compare.linear_rmse(exr, reference_exr),
                             fraction_over_1_level=image_compare.level_difference(
                                 os.path.join(work, f"{name}.png".replace(" ", "_")), reference_png)[
                                     "fraction_over_tolerance"]))
    out = args.out_dir
    report.write_csv(os.path.join(out, "antialiasing.csv"), rows, COLUMNS)
    draw(rows, os.path.join(out, "antialiasing.png"))
    table = report.markdown_table(
        ["setting", "GPU ms (median [min..max])", "camera rays", "supersampled pixels", "linear RMSE",
         "8-bit pixels > 1 level off"],
        [[r["setting"], f"{r['render_s'] * 1e3:.0f} [{r['render_min_s'] * 1e3:.0f}..{r['render_max_s'] * 1e3:.0f}]",
          r["primary_rays"], r["supersampled_pixels"], f"{r['linear_rmse']:.5f}",
          f"{100 * r['fraction_over_1_level']:.2f} %"] for r in rows])
    report.write_page(os.path.join(out, "antialiasing.md"),
                      "# Anti-aliasing and min_weight against accuracy (whitted1980)\n\n"
                      f"Generated by `tools/bench/antialiasing.py` at {args.width}x{args.height} on "
                      f"{raytrace.device_name()}; reference: {args.reference_samples}x{args.reference_samples} "
                      "samples in float64. " + report.noisy_machine_note(args.rounds, 0) + "\n\n"
                      "![time against error](antialiasing.png)\n\n" + table, raytrace, args.rounds)
    print(table)


if __name__ == "__main__":
    main()
