#!/usr/bin/python3
"""How cost grows with the scene (issue 5 section 4): spheres and mesh triangles, 10 to 1 000 000.

For each family (a sphere field; an OBJ heightfield once the renderer loads
meshes) and each size, generated into a temporary folder: renders with
`--accel none` and `--accel bvh` (plain renders when the binary has no
--accel yet), POV-Ray 3.7 and, where it was built, the Embree reference
(tools/bench/embree_ref, single rays and 16-ray packets) on the same scene,
interleaved per size. A
series is dropped at the first size whose estimated time (the previous size's
time scaled linearly by the count) exceeds --cap-s, with a printed note.
Writes docs/bench/scaling.csv, scaling.md and the log-log chart scaling.png.

Usage: tools/bench/scaling.py [--size 1920x1080] [--counts 10 100 ...] [--rounds K] [--cap-s S] [--embree BINARY]
"""

import argparse
import math
import os
import tempfile

import embree_cli
import povray_export
import report
import scene_gen
from raytrace_cli import (Raytrace, add_binary_argument, add_max_depth_argument, add_out_dir_argument,
                          add_rounds_arguments, size_flags)
from scaling_chart import draw_chart
from timing import Summary, interleave

COLUMNS = ["family", "primitives", "method", "render_s", "render_min_s", "render_max_s", "whole_s",
           "whole_min_s", "whole_max_s", "povray_parse_s", "rays_total", "mrays_per_s"]
POVRAY = "povray"
FAMILIES = {"spheres": scene_gen.write_sphere_scene, "mesh": scene_gen.write_heightfield_scene}


def ours_series(raytrace, notes):
    """{series name: extra raytrace args}: none and bvh, or one plain series without --accel."""
    if raytrace.supports_flag("--accel"):
        return {"none": ["--accel", "none"], "bvh": ["--accel", "bvh"]}
    notes.append("The renderer has no --accel flag yet: one series `flat` (today's flat loop), "
                 "no BVH series and no crossover.")
    return {"flat": []}


def estimated_seconds(history, count):
    """One run's wall time at `count`, from a series' measured [(count, seconds)], smallest first.

    The time at the smallest size stands for start-up; everything above it is
    taken to grow linearly with the count, as a flat loop and scene parsing do
    (an overestimate for a BVH, so a series is never dropped too late).
    """
    base = history[0][1]
    last_count, last_seconds = history[-1]
    return base + max(0.0, last_seconds - base) * count / last_count


def measure_family(raytrace, family, args, series, embree, notes, work_dir):
    rows, history, dropped = [], {}, set()
    for requested in args.counts:
        scene = os.path.join(work_dir, f"{family}_{requested}.json")
        count = FAMILIES[family](requested, scene)
        contenders = {}
        for name in list(series) + list(embree) + [POVRAY]:
            if name in dropped:
                continue
            if name in history and estimated_seconds(history[name], count) > args.cap_s:
                dropped.add(name)
                estimate = estimated_seconds(history[name], count)
                notes.append(f"{family}: `{name}` skipped from {count} primitives on: about {estimate:.0f} s "
                             f"a run estimated from {history[name][-1][0]} primitives (cap {args.cap_s:.0f} s).")
                print("note: " + notes[-1])
            elif name == POVRAY:
                contenders[name] = povray_contender(scene, args, work_dir)
            elif name in embree:
                contenders[name] = embree_cli.contender(args.embree, embree[name], scene,
                                                        size_flags(*args.size, args.max_depth), work_dir)
            else:
                contenders[name] = ours_contender(raytrace, scene, series[name], args, work_dir)
        if not contenders:
            break
        print(f"{family}: {count} primitives")
        samples = interleave(contenders, args.rounds, args.warmup)
        for name, measured in samples.items():
            whole = Summary(measured["wall"])
            render = Summary(measured["render"] if "render" in measured else measured.get("trace", [math.nan]))
            history.setdefault(name, []).append((count, whole.median))
            rows.append({"family": family, "primitives": count, "method": name,
                         "render_s": render.median, "render_min_s": render.low, "render_max_s": render.high,
                         "whole_s": whole.median, "whole_min_s": whole.low, "whole_max_s": whole.high,
                         "povray_parse_s": Summary(measured["parse"]).median if "parse" in measured else "",
                         "rays_total": measured.get("rays", [""])[-1],
                         "mrays_per_s": Summary(measured["mrays_per_s"]).median if "mrays_per_s" in measured else ""})
        for path in os.listdir(work_dir):  # a million-primitive scene is large: keep one size at a time
            os.remove(os.path.join(work_dir, path))
    return rows


def interleaved_growth(raytrace, family, args, series, embree, work_dir):
    """The growth of render time from the smallest size to 100 000 primitives, with both sizes rendered in
    every round (the size-by-size rows are measured minutes apart, and this machine's speed drifts by a
    third within a run): the median of the per-round ratios, ours with the BVH and each Embree series."""
    sizes = sorted(n for n in args.counts if n <= 100_000)
    if len(sizes) < 2 or "bvh" not in series:
        return None
    counts, contenders = {}, {}
    for label, requested in (("small", sizes[0]), ("large", sizes[-1])):
        scene = os.path.join(work_dir, f"growth_{family}_{label}.json")
        counts[label] = FAMILIES[family](requested, scene)
        contenders[("bvh", label)] = ours_contender(raytrace, scene, series["bvh"], args, work_dir)
        for name in embree:
            contenders[(name, label)] = embree_cli.contender(args.embree, embree[name], scene,
                                                             size_flags(*args.size, args.max_depth), work_dir)
    print(f"{family}: growth from {counts['small']} to {counts['large']} primitives, both in every round")
    named = {f"{name} {label}": run for (name, label), run in contenders.items()}
    samples = interleave(named, args.growth_rounds, args.warmup)

    def growth(name):
        small, large = samples[f"{name} small"]["render"], samples[f"{name} large"]["render"]
        ratios = [b / a for a, b in zip(small, large)]
        return f"{Summary(ratios).median:.2f}x [{min(ratios):.2f}..{max(ratios):.2f}]"

    others = "; ".join(f"{name} {growth(name)}" for name in embree)
    return (f"- {family}: with both sizes in every round ({args.growth_rounds} rounds, the median of the "
            f"per-round ratios), bvh render time grows {growth('bvh')} from {counts['small']} to "
            f"{counts['large']} primitives" + (" (issue 19's target: at most 2x)" if sizes[-1] == 100_000 else "")
            + (f"; {others}." if others else "."))


def povray_contender(scene, args, work_dir):
    width, height = args.size
    pov, png = os.path.join(work_dir, "scene.pov"), os.path.join(work_dir, "povray.png")
    povray_export.export_scene_file(scene, pov, width, height, args.max_depth)
    return lambda: povray_export.render_timed(pov, png, width, height, args.povray_threads, work_dir)


def ours_contender(raytrace, scene, extra, args, work_dir):
    width, height = args.size
    size = size_flags(width, height, args.max_depth)

    def run():
        wall, stats = raytrace.render(scene, os.path.join(work_dir, "ours.png"), size + extra,
                                      os.path.join(work_dir, "stats.json"))
        return {"wall": wall, "render": stats["time_s"]["render"], "mrays_per_s": stats["mrays_per_s"],
                "rays": stats["rays"]["total"]}
    return run


def crossover(rows, family):
    """Sentence on where bvh's render time drops below none's, interpolated log-log between sizes."""
    by_count = {}
    for row in rows:
        if row["family"] == family and row["method"] in ("none", "bvh"):
            by_count.setdefault(row["primitives"], {})[row["method"]] = row["render_s"]
    both = sorted((n, t["bvh"] / t["none"]) for n, t in by_count.items() if len(t) == 2)
    if not both:
        return None
    if both[0][1] < 1:
        return (f"{family}: bvh is already faster at {both[0][0]} primitives (ratio {both[0][1]:.2f}): "
                "crossover below it.")
    for (n0, r0), (n1, r1) in zip(both, both[1:]):
        if r0 >= 1 > r1:
            fraction = math.log(r0) / (math.log(r0) - math.log(r1))
            estimate = math.exp(math.log(n0) + fraction * (math.log(n1) - math.log(n0)))
            return (f"{family}: bvh becomes faster than none between {n0} and {n1} primitives, "
                    f"about {estimate:.0f} (log-log interpolation of bvh/none render time).")
    return f"{family}: none stays faster up to {both[-1][0]} primitives measured with both."


def crossovers(rows):
    return [sentence for sentence in (crossover(rows, family) for family in FAMILIES) if sentence]


def targets(rows):
    """The issue's growth and POV-Ray targets, as sentences with the measured numbers."""
    lines = []
    for family in FAMILIES:
        bvh = {r["primitives"]: r for r in rows if r["family"] == family and r["method"] == "bvh"}
        up_to_target = [n for n in bvh if n <= 100_000]
        if len(up_to_target) > 1:
            small, large = min(up_to_target), max(up_to_target)
            growth = bvh[large]["render_s"] / bvh[small]["render_s"]
            lines.append(f"- {family}: bvh render time grows {growth:.2f}x from {small} to {large} primitives "
                         "(target: at most 4x from 10 to 100 000).")
        povray = {r["primitives"]: r for r in rows if r["family"] == family and r["method"] == POVRAY}
        best = {}
        for r in rows:
            if r["family"] == family and r["method"] not in (POVRAY, "none", *embree_cli.SERIES):
                best[r["primitives"]] = min(best.get(r["primitives"], math.inf), r["whole_s"])
        threshold = 10_000 if family == "spheres" else 100_000
        for n in sorted(n for n in best if n >= threshold and n in povray):
            lines.append(f"- {family}, {n} primitives: whole command {best[n]:.2f} s against POV-Ray "
                         f"{povray[n]['whole_s']:.2f} s, ratio {best[n] / povray[n]['whole_s']:.2f} "
                         "(target: at most 1/3).")
    return lines


def against_embree(rows):
    """Our best series' throughput over each Embree series', size by size."""
    lines = []
    for family in FAMILIES:
        ours, theirs = {}, {}
        for r in rows:
            if r["family"] != family or r["mrays_per_s"] == "" or r["method"] == POVRAY:
                continue
            if r["method"] in embree_cli.SERIES:
                theirs.setdefault(r["primitives"], {})[r["method"]] = r["mrays_per_s"]
            elif r["method"] != "none":
                ours[r["primitives"]] = max(ours.get(r["primitives"], 0.0), r["mrays_per_s"])
        for n in sorted(set(ours) & set(theirs)):
            ratios = ", ".join(f"{embree_cli.LABELS[s]} {m:.1f} (ours / it {ours[n] / m:.2f})"
                               for s, m in sorted(theirs[n].items()))
            lines.append(f"- {family}, {n} primitives: ours {ours[n]:.1f} Mrays/s; {ratios}.")
    return lines


def markdown(rows, args, device, notes, growths):
    table = report.markdown_table(
        ["family", "primitives", "method", "render s", "whole command s", "POV-Ray parse s", "Mrays/s"],
        [[r["family"], r["primitives"], r["method"],
          f"{r['render_s']:.3f} [{r['render_min_s']:.3f}..{r['render_max_s']:.3f}]",
          f"{r['whole_s']:.3f} [{r['whole_min_s']:.3f}..{r['whole_max_s']:.3f}]",
          f"{r['povray_parse_s']:.3f}" if r["povray_parse_s"] != "" else "",
          f"{r['mrays_per_s']:.1f}" if r["mrays_per_s"] != "" else ""] for r in rows])
    width, height = args.size
    return "\n".join([
        "### How cost grows with the scene", "",
        f"{width}x{height}, depth {args.max_depth}, ours on {device}, POV-Ray 3.7 with +WT{args.povray_threads} -A. "
        "Render = GPU time (time_s.render) for ours, POV-Ray's own trace time for POV-Ray, Embree's trace time "
        "(build excluded; embree1 = rtcIntersect1, embree16 = rtcIntersect16 on 4x4 pixel packets, every core) "
        "for Embree; whole command = "
        "process wall time including scene parsing and image writing. " + report.noisy_machine_note(args.rounds,
                                                                                                     args.warmup),
        "", "![time against primitive count](scaling.png)", "",
        *[sentence + "\n" for sentence in crossovers(rows)], *targets(rows), *growths, "",
        *(["Throughput against Embree 3 on the same rays (rays / render time, medians):", "",
           *against_embree(rows), ""] if against_embree(rows) else []),
        *[f"- {note}" for note in notes], "", table])


def parse_size(text):
    width, height = text.lower().split("x")
    return int(width), int(height)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_binary_argument(parser)
    parser.add_argument("--size", type=parse_size, default=(1920, 1080), help="WIDTHxHEIGHT")
    add_max_depth_argument(parser)
    parser.add_argument("--counts", type=int, nargs="+", default=[10, 100, 1000, 10_000, 100_000, 1_000_000])
    parser.add_argument("--family", action="append", choices=sorted(FAMILIES), help="default: both")
    add_rounds_arguments(parser, rounds=3)
    parser.add_argument("--growth-rounds", type=int, default=7,
                        help="rounds of the growth measurement that renders both sizes in every round")
    parser.add_argument("--cap-s", type=float, default=60.0, help="skip a series once one run would take longer")
    parser.add_argument("--povray-threads", type=int, default=povray_export.DEFAULT_POVRAY_THREADS)
    add_out_dir_argument(parser)
    embree_cli.add_embree_argument(parser)
    args = parser.parse_args()

    raytrace = Raytrace(args.binary)
    notes, rows, growths = [], [], []
    series = ours_series(raytrace, notes)
    embree = embree_cli.series(args.embree, notes)
    families = args.family or sorted(FAMILIES)
    if "mesh" in families and not raytrace.supports_meshes():
        families.remove("mesh")
        notes.append("The renderer does not load mesh objects yet: no mesh series.")
    for note in notes:
        print("note: " + note)
    for family in families:
        with tempfile.TemporaryDirectory(prefix=f"bench_scaling_{family}_") as work_dir:
            rows += measure_family(raytrace, family, args, series, embree, notes, work_dir)
        with tempfile.TemporaryDirectory(prefix=f"bench_growth_{family}_") as work_dir:
            if line := interleaved_growth(raytrace, family, args, series, embree, work_dir):
                growths.append(line)
    device = raytrace.device_name()
    report.write_csv(os.path.join(args.out_dir, "scaling.csv"), rows, COLUMNS)
    width, height = args.size
    draw_chart(rows, os.path.join(args.out_dir, "scaling.png"),
               f"Time against primitive count, {width}x{height}, depth {args.max_depth}\n{device}")
    report.write_page(os.path.join(args.out_dir, "scaling.md"), markdown(rows, args, device, notes, growths), raytrace,
                      args.rounds)
    print("\n".join(crossovers(rows)))
    print("\n".join(targets(rows) + growths))
    print("\n".join(against_embree(rows)))
    print(f"wrote {args.out_dir}/scaling.csv, .md, .png")


if __name__ == "__main__":
    main()
