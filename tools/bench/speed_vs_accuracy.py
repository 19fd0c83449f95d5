#!/usr/bin/python3
"""Speed against accuracy (issue 4): every distinct method set, its GPU time and its image error.

For each scene (default: the showcase) and each method combination that can
differ on it (see method_sets.py): the median of time_s.render over --runs
renders, interleaved across all sets so load elsewhere hits every set alike,
and the error against the float64 render with the default (robust) methods:
the fraction of 8-bit pixels differing by more than one level, and the
linear RMSE of the EXR. Writes docs/bench/speed_vs_accuracy.csv, .md and the
chart .png (time against error, Pareto front, default highlighted).

Usage: tools/bench/speed_vs_accuracy.py [--runs N] [--width W --height H] [--scene S.json ...]
"""

import argparse
import os
import tempfile

import image_compare
import method_sets
import report
from raytrace_cli import (REPO, Raytrace, add_binary_argument, add_max_depth_argument, add_out_dir_argument,
                          add_size_arguments, size_flags)
from speed_vs_accuracy_chart import draw_chart, pareto_front
from timing import CommandFailed, Summary, interleave

COLUMNS = ["scene", "triangle", "sphere", "cylinder", "offset", "precision", "render_s", "render_min_s",
           "render_max_s", "wall_s", "mrays_per_s", "fraction_over_1_level", "linear_rmse", "is_default",
           "is_reference", "on_pareto_front"]
DEFAULT_TIME_MARGIN = 0.15  # the target: default within 15 % of the fastest set


def measure_scene(raytrace, scene, args, work_dir):
    """Rows for every distinct method set of one scene; also returns the default set."""
    name = os.path.splitext(os.path.basename(scene))[0]
    size = size_flags(args.width, args.height, args.max_depth)
    _, stats = raytrace.render(scene, os.path.join(work_dir, "probe.png"), ["--width", "8", "--height", "8"],
                               os.path.join(work_dir, "probe.json"))
    defaults = method_sets.parse_specialization(stats["specialization"])
    reference = dict(defaults, precision="float64")
    names = method_sets.method_names(raytrace.render_help())
    names = {family: names[family] if family in args.vary else [defaults[family]] for family in names}
    sets = method_sets.distinct_method_sets(names, defaults, method_sets.scene_primitive_types(scene))
    print(f"{name}: {len(sets)} distinct method sets, reference {method_sets.label(reference)}")

    def path(method_set, extension):
        return os.path.join(work_dir, f"{name}_{method_sets.label(method_set).replace('/', '_')}.{extension}")

    usable = []
    for method_set in sets:  # the EXR render doubles as warm-up and finds sets the device rejects
        try:
            raytrace.render(scene, path(method_set, "exr"), size + method_sets.flags(method_set))
            usable.append(method_set)
        except CommandFailed as failure:
            print(f"  skipped {method_sets.label(method_set)}: {failure}")
    if reference not in usable:
        raise SystemExit(f"{name}: the float64 reference set does not render on this device")

    def contender(method_set):
        def run():
            wall, stats = raytrace.render(scene, path(method_set, "png"), size + method_sets.flags(method_set),
                                          os.path.join(work_dir, "stats.json"))
            return {"render": stats["time_s"]["render"], "wall": wall, "mrays_per_s": stats["mrays_per_s"]}
        return run

    samples = interleave({method_sets.label(s): contender(s) for s in usable}, args.runs, warmup=0)
    rows = []
    for method_set in usable:
        measured = samples[method_sets.label(method_set)]
        render = Summary(measured["render"])
        difference = image_compare.level_difference(path(method_set, "png"), path(reference, "png"))
        rows.append(dict(method_set, scene=name, render_s=render.median, render_min_s=render.low,
                         render_max_s=render.high, wall_s=Summary(measured["wall"]).median,
                         mrays_per_s=Summary(measured["mrays_per_s"]).median,
                         fraction_over_1_level=difference["fraction_over_tolerance"],
                         linear_rmse=image_compare.linear_rmse(path(method_set, "exr"), path(reference, "exr")),
                         is_default=method_set == defaults, is_reference=method_set == reference))
    front = pareto_front(rows, "linear_rmse")
    for row in rows:
        row["on_pareto_front"] = any(row is f for f in front)
    return name, rows


def verdict(rows):
    """The issue's two targets for the default set, as sentences with the numbers."""
    default = next(r for r in rows if r["is_default"])
    fastest = min(rows, key=lambda r: r["render_s"])
    slower = default["render_s"] / fastest["render_s"] - 1.0
    float32 = [r for r in rows if r["precision"] == "float32"]
    best_rmse = min(r["linear_rmse"] for r in float32)
    best_fraction = min(r["fraction_over_1_level"] for r in float32)
    lowest = default["linear_rmse"] <= best_rmse and default["fraction_over_1_level"] <= best_fraction
    return [
        f"- Default set {method_sets.label(default)}: {default['render_s'] * 1e3:.1f} ms, "
        f"{100 * slower:+.1f} % against the fastest set ({method_sets.label(fastest)}, "
        f"{fastest['render_s'] * 1e3:.1f} ms): {'within' if slower <= DEFAULT_TIME_MARGIN else 'NOT within'} "
        f"{100 * DEFAULT_TIME_MARGIN:.0f} %.",
        f"- Its error against float64: RMSE {default['linear_rmse']:.3g}, "
        f"{100 * default['fraction_over_1_level']:.4f} % "
        f"of pixels > 1 level; lowest among the {len(float32)} float32 sets (RMSE {best_rmse:.3g}, "
        f"{100 * best_fraction:.4f} %): {'yes' if lowest else 'no'}.",
    ]


def markdown(scene_rows, args, device):
    parts = ["### Speed against accuracy", "",
             f"{args.width}x{args.height}, depth {args.max_depth}, on {device}; time = median GPU render time "
             f"(time_s.render) of {args.runs} interleaved runs per set, error against the float64 render with "
             "the default methods. " + report.noisy_machine_note(args.runs, 1), ""]
    for name, rows in scene_rows:
        chart = "speed_vs_accuracy.png" if name == scene_rows[0][0] else f"speed_vs_accuracy_{name}.png"
        parts += [f"#### {name}", "", f"![speed against accuracy, {name}]({chart})", "", *verdict(rows), "",
                  "Pareto front (no other set is both faster and more accurate):", "",
                  report.markdown_table(
                      ["methods", "render ms", "RMSE", "pixels > 1 level"],
                      [[method_sets.label(r) + (" (default)" if r["is_default"] else ""),
                        f"{r['render_s'] * 1e3:.1f} [{r['render_min_s'] * 1e3:.1f}..{r['render_max_s'] * 1e3:.1f}]",
                        f"{r['linear_rmse']:.3g}", f"{100 * r['fraction_over_1_level']:.4f} %"]
                       for r in sorted(rows, key=lambda r: r["render_s"]) if r["on_pareto_front"]])]
    return "\n".join(parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_binary_argument(parser)
    parser.add_argument("--runs", type=int, default=3, help="timed renders per method set")
    add_size_arguments(parser)
    add_max_depth_argument(parser)
    parser.add_argument("--scene", action="append", help="scene JSON (default: scenes/showcase.json)")
    parser.add_argument("--vary", action="append", choices=method_sets.FAMILIES,
                        help="vary only these method families, the others at their default (default: all)")
    add_out_dir_argument(parser)
    args = parser.parse_args()

    args.vary = args.vary or method_sets.FAMILIES
    raytrace = Raytrace(args.binary)
    device = raytrace.device_name()
    scenes = args.scene or [os.path.join(REPO, "scenes", "showcase.json")]
    scene_rows = []
    with tempfile.TemporaryDirectory(prefix="bench_speed_") as work_dir:
        for scene in scenes:
            scene_rows.append(measure_scene(raytrace, scene, args, work_dir))
    for index, (name, rows) in enumerate(scene_rows):
        chart = "speed_vs_accuracy.png" if index == 0 else f"speed_vs_accuracy_{name}.png"
        draw_chart(rows, os.path.join(args.out_dir, chart),
                   f"{name}, {args.width}x{args.height}, depth {args.max_depth}: time against error\n{device}")
        print("\n".join(verdict(rows)))
    report.write_csv(os.path.join(args.out_dir, "speed_vs_accuracy.csv"),
                     [row for _, rows in scene_rows for row in rows], COLUMNS)
    report.write_text(os.path.join(args.out_dir, "speed_vs_accuracy.md"), markdown(scene_rows, args, device))
    print(f"wrote {args.out_dir}/speed_vs_accuracy.csv, .md, .png")


if __name__ == "__main__":
    main()
