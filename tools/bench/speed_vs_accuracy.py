#!/usr/bin/python3
"""Speed against accuracy: every distinct method set, its GPU time and its image error, on the scenes where
methods differ.

For each scene (default: SCENES below) and each method combination that can
differ on it (see method_sets.py: a family whose primitive the scene lacks is
left at its default, not timed twice): the median of time_s.render over
--runs renders, interleaved across all sets of the scene so load elsewhere
hits every set alike, and the error against the float64 render with the
default (robust) methods: the fraction of 8-bit pixels differing by more than
one level, and the linear RMSE of the EXR. Then a summary over the scenes:
each set's median time relative to the default set, against its worst error.

Before measuring, a pilot renders each scene's default and float64 sets at
two small sizes (PILOT_RENDERS times each, once more with the shader cache
off for the compile each new set costs once) and compares their images,
fits time = start-up + pixels x cost to each, and prints the
estimated running time of the whole run at each of CANDIDATE_SIZES; it
measures at the largest that fits --budget-min (25 min) unless --width and
--height are given (--estimate-only stops there).

Writes docs/bench/speed_vs_accuracy.csv (every scene and set),
speed_vs_accuracy_summary.csv, speed_vs_accuracy.md, the summary chart
speed_vs_accuracy.png and one chart per scene, speed_vs_accuracy_SCENE.png.

Usage: tools/bench/speed_vs_accuracy.py [--runs N] [--width W --height H] [--scene S.json ...] [--estimate-only]
"""

import argparse
import os
import statistics
import tempfile
import time

import image_compare
import method_sets
import report
import speed_vs_accuracy_summary as summary
from raytrace_cli import REPO, Raytrace, add_binary_argument, add_out_dir_argument
from speed_vs_accuracy_chart import draw_chart, draw_summary_chart, pareto_front
from timing import CommandFailed, Summary, interleave

# The scenes where the methods differ, and what each one stresses; the showcase is the benign control.
SCENES = [
    ("scenes/showcase.json", "the benign control: every primitive kind near the origin"),
    ("scenes/stress/showcase_far.json", "the showcase moved 1e4 units from the origin, camera too"),
    ("scenes/stress/mirror_corridor.json", "two facing mirrors, depth 5: errors compound over bounces"),
    ("scenes/stress/grazing_sphere.json", "a 40 k-triangle UV sphere seen at grazing angles"),
    ("scenes/stress/thin_glass.json", "a glass pane 1e-3 thick and rods 6e-3 across: thinner than a loose offset"),
    ("scenes/whitted1980.json", "glass and a mirror: refraction through the ray stack"),
    ("scenes/mesh_knot.json", "a 102 k-triangle mesh through the BVH"),
]
COLUMNS = ["scene", "triangle", "sphere", "cylinder", "offset", "precision", "render_s", "render_min_s",
           "render_max_s", "wall_s", "mrays_per_s", "fraction_over_1_level", "linear_rmse", "is_default",
           "is_reference", "on_pareto_front"]
# The benchmark size of the docs/bench pages, and the sizes tried after it, largest first: unless
# --width/--height say otherwise, the page is measured at the largest whose estimate fits --budget-min
# (on the 2-core machine with other builds running, 1920x1080 took an estimated 102 min, 640x360 26).
WIDTH, HEIGHT = 1920, 1080
CANDIDATE_SIZES = [(WIDTH, HEIGHT), (960, 540), (800, 450), (640, 360), (480, 270), (320, 180)]
PILOT_SIZES = [(160, 90), (480, 270)]
PILOT_RENDERS = 3  # per size and set: the median, since one render on a shared machine is noise


def size_flags(args, width=None, height=None):
    flags = ["--width", str(width or args.width), "--height", str(height or args.height)]
    return flags + (["--max-depth", str(args.max_depth)] if args.max_depth is not None else [])


def scene_sets(raytrace, scene, args, work_dir):
    """(defaults, reference, distinct sets) of one scene."""
    _, stats = raytrace.render(scene, os.path.join(work_dir, "probe.png"), ["--width", "8", "--height", "8"],
                               os.path.join(work_dir, "probe.json"))
    defaults = method_sets.parse_specialization(stats["specialization"])
    names = method_sets.method_names(raytrace.render_help())
    names = {family: names[family] if family in args.vary else [defaults[family]] for family in names}
    sets = method_sets.distinct_method_sets(names, defaults, method_sets.scene_primitive_types(scene))
    reference = dict(defaults, precision="float64")
    return defaults, reference, sets + ([reference] if reference not in sets else [])


def linear_fit(pixels, seconds):
    """(start-up, seconds per pixel) through two (pixels, seconds) points; the slope no less than 0."""
    per_pixel = max(0.0, (seconds[1] - seconds[0]) / (pixels[1] - pixels[0]))
    return seconds[0] - per_pixel * pixels[0], per_pixel


def uncached_wall(raytrace, scene, output, flags):
    """Wall seconds of a render that compiles its kernel afresh: Mesa's shader cache off (other drivers
    ignore the variable, and the estimate then leaves out the compile)."""
    os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
    try:
        return raytrace.render(scene, output, flags)[0]
    finally:
        del os.environ["MESA_SHADER_CACHE_DISABLE"]


def estimate_seconds(raytrace, scene, args, work_dir, sizes):
    """{(width, height): seconds one scene's measurement will take}, from the pilot: renders of the default and
    float64 sets and one comparison of their images at each pilot size, fitted linearly in the pixel count."""
    defaults, reference, sets = scene_sets(raytrace, scene, args, work_dir)
    pixels = [w * h for w, h in PILOT_SIZES]

    def pilot(method_set, w, h, extension):
        return os.path.join(work_dir, f"pilot_{method_set['precision']}_{w}.{extension}")

    walls = {s["precision"]: [] for s in (defaults, reference)}
    compares, compiles = [], []
    for w, h in PILOT_SIZES:
        for method_set in (defaults, reference):
            flags = size_flags(args, w, h) + method_sets.flags(method_set)
            raytrace.render(scene, pilot(method_set, w, h, "exr"), flags)
            walls[method_set["precision"]].append(statistics.median(
                raytrace.render(scene, pilot(method_set, w, h, "png"), flags)[0] for _ in range(PILOT_RENDERS)))
            if (w, h) == PILOT_SIZES[0]:
                compiles.append(max(0.0, uncached_wall(raytrace, scene, pilot(method_set, w, h, "png"), flags)
                                    - walls[method_set["precision"]][0]))
        begin = time.monotonic()
        image_compare.level_difference(pilot(defaults, w, h, "png"), pilot(reference, w, h, "png"))
        image_compare.linear_rmse(pilot(defaults, w, h, "exr"), pilot(reference, w, h, "exr"))
        compares.append(time.monotonic() - begin)
    fits = {precision: linear_fit(pixels, seconds) for precision, seconds in walls.items()}
    compare = linear_fit(pixels, compares)
    compile_s = max(compiles)  # each set's kernel is compiled once, in its first render
    renders_per_set = 1 + args.runs  # the EXR warm-up, then the timed PNG rounds

    def per_set(method_set, n):
        start, per_pixel = fits.get(method_set["precision"], fits["float32"])
        return renders_per_set * (start + per_pixel * n) + compile_s + compare[0] + compare[1] * n
    return {(w, h): sum(per_set(s, w * h) for s in sets) for w, h in sizes}, len(sets)


def measure_scene(raytrace, scene, args, work_dir):
    """Every distinct method set of one scene: {name, rows, defaults, primitive_types}."""
    name = os.path.splitext(os.path.basename(scene))[0]
    defaults, reference, sets = scene_sets(raytrace, scene, args, work_dir)
    print(f"{name}: {len(sets)} distinct method sets, reference {method_sets.label(reference)}", flush=True)

    def path(method_set, extension):
        return os.path.join(work_dir, f"{name}_{method_sets.label(method_set).replace('/', '_')}.{extension}")

    def measure(method_set, extension):
        flags = size_flags(args) + method_sets.flags(method_set)
        wall, stats = raytrace.render(scene, path(method_set, extension), flags, os.path.join(work_dir, "stats.json"))
        return {"render": stats["time_s"]["render"], "wall": wall, "mrays_per_s": stats["mrays_per_s"]}

    # The EXR render (for the RMSE) is the warm-up: llvmpipe compiles a new set's kernel during its first
    # dispatch, inside time_s.render. It also finds sets the device rejects. Then the timed PNG rounds.
    usable = []
    for method_set in sets:
        try:
            measure(method_set, "exr")
            usable.append(method_set)
        except CommandFailed as failure:
            print(f"  skipped {method_sets.label(method_set)}: {failure}")
    if reference not in usable:
        raise SystemExit(f"{name}: the float64 reference set does not render on this device")
    samples = interleave({method_sets.label(s): (lambda s=s: measure(s, "png")) for s in usable}, args.runs,
                         warmup=0)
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
    return {"name": name, "rows": rows, "defaults": defaults,
            "primitive_types": method_sets.scene_primitive_types(scene)}


def size_note(args, total):
    """Why the page is at its size, in the pilot's own numbers."""
    if (args.width, args.height) == (WIDTH, HEIGHT):
        return ""
    estimates = ", ".join(f"{w}x{h} {total[(w, h)] / 60:.{0 if total[(w, h)] >= 600 else 1}f} min"
                          for w, h in CANDIDATE_SIZES)
    why = (f"the largest size whose estimate fits the {args.budget_min:.0f} min budget of one run" if args.auto_size
           else "the size asked for")
    return (f"Not {WIDTH}x{HEIGHT}: the pilot estimated, for every set on every scene with {args.runs} interleaved "
            f"run{'s' if args.runs != 1 else ''}: {estimates}; {args.width}x{args.height} is {why}.")


def choose_size(args, total):
    """The largest candidate within the budget (else the smallest), unless the size was given."""
    if not args.auto_size:
        return args.width, args.height
    fitting = [size for size in CANDIDATE_SIZES if total[size] <= 60 * args.budget_min]
    return fitting[0] if fitting else CANDIDATE_SIZES[-1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_binary_argument(parser)
    parser.add_argument("--runs", type=int, default=3, help="timed renders per method set, interleaved")
    parser.add_argument("--width", type=int, help="default: the largest size whose estimate fits --budget-min")
    parser.add_argument("--height", type=int)
    parser.add_argument("--max-depth", type=int, help="override every scene's own max_depth")
    parser.add_argument("--scene", action="append", help="scene JSON (default: the scenes listed in SCENES)")
    parser.add_argument("--vary", action="append", choices=method_sets.FAMILIES,
                        help="vary only these method families, the others at their default (default: all)")
    parser.add_argument("--budget-min", type=float, default=25.0, help="the running time to fit (minutes)")
    parser.add_argument("--estimate-only", action="store_true", help="print the pilot's estimate and stop")
    add_out_dir_argument(parser)
    args = parser.parse_args()

    args.vary = args.vary or method_sets.FAMILIES
    if (args.width is None) != (args.height is None):
        parser.error("--width and --height go together")
    args.auto_size = args.width is None
    os.makedirs(args.out_dir, exist_ok=True)  # before the measurement, not after it
    raytrace = Raytrace(args.binary)
    device = raytrace.device_name()
    scenes = args.scene or [os.path.join(REPO, scene) for scene, _ in SCENES]
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="bench_speed_") as work_dir:
        sizes = list(dict.fromkeys([*CANDIDATE_SIZES, *([(args.width, args.height)] if not args.auto_size else [])]))
        estimates = [estimate_seconds(raytrace, scene, args, work_dir, sizes) for scene in scenes]
        total = {size: sum(seconds[size] for seconds, _ in estimates) for size in sizes}
        args.width, args.height = choose_size(args, total)
        estimate = total[(args.width, args.height)]
        print(f"{sum(n for _, n in estimates)} scene x set points, {args.runs} runs; estimated running time "
              f"(pilot at {', '.join(f'{w}x{h}' for w, h in PILOT_SIZES)}): "
              + ", ".join(f"{w}x{h} {total[(w, h)] / 60:.1f} min" for w, h in sizes), flush=True)
        print(f"measuring at {args.width}x{args.height}: estimated {estimate / 60:.1f} min", flush=True)
        if estimate > 60 * args.budget_min:
            print(f"warning: over the {args.budget_min:.0f} min budget; --runs or --scene go smaller")
        if args.estimate_only:
            return
        measuring = time.monotonic()
        results = [measure_scene(raytrace, scene, args, work_dir) for scene in scenes]
    pilot, elapsed = measuring - started, time.monotonic() - measuring
    print(f"the measurement took {elapsed / 60:.1f} min (estimated {estimate / 60:.1f} min), "
          f"after a pilot of {pilot / 60:.1f} min")

    title = f"{args.width}x{args.height}, {args.runs} run{'s' if args.runs != 1 else ''} per set\n{device}"
    for result in results:
        draw_chart(result["rows"], os.path.join(args.out_dir, f"speed_vs_accuracy_{result['name']}.png"),
                   f"{result['name']}: time against error, {title}")
    sets = summary.summarise(results)
    draw_summary_chart(sets, os.path.join(args.out_dir, "speed_vs_accuracy.png"),
                       f"Every method set over {len(results)} scenes: median time against worst error, {title}")
    report.write_csv(os.path.join(args.out_dir, "speed_vs_accuracy.csv"),
                     [row for result in results for row in result["rows"]], COLUMNS)
    report.write_csv(os.path.join(args.out_dir, "speed_vs_accuracy_summary.csv"), sets, summary.COLUMNS)
    what = {os.path.splitext(os.path.basename(scene))[0]: why for scene, why in SCENES}
    text = summary.markdown(results, sets, what, dict(
        size=f"{args.width}x{args.height}", runs=args.runs, device=device, estimate_s=estimate, elapsed_s=elapsed,
        pilot_s=pilot,
        size_note=size_note(args, total),
        depth="each scene's own max_depth" if args.max_depth is None else f"depth {args.max_depth}"))
    report.write_page(os.path.join(args.out_dir, "speed_vs_accuracy.md"), text, raytrace, args.runs)
    print(f"wrote {args.out_dir}/speed_vs_accuracy.csv, _summary.csv, .md, .png and one chart per scene")


if __name__ == "__main__":
    main()
