#!/usr/bin/python3
"""Peer run (issues 4, 19): our renderer against POV-Ray 3.7 and Embree 3 on the same scenes, interleaved.

For each scene of the benchmark set: export it with tools/scene2pov.py, then
alternate whole-process renders (`raytrace render -o x.png` and `povray
+WT2 -A`, same size, max_trace_level = max_depth + 1, and the Embree
reference tools/bench/embree_ref in its single-ray and 16-ray packet modes
where it was built) for --rounds rounds after --warmup. Embree's throughput
is its rays over its trace time (build excluded), ours rays.total over
time_s.render; the ratio of the two is taken per round. Writes docs/bench/peer.csv, docs/bench/peer.md (the README
table) and docs/bench/peer/SCENE.png (both images side by side). The 8-bit
difference between the two images is the independent-oracle check: with the
exporter's mapping POV-Ray renders our shading model, so they should agree
to about one level.

Usage: tools/bench/peer.py [--rounds K] [--width W --height H] [--scene EXTRA.json ...] [--embree BINARY]
"""

import argparse
import os
import tempfile

import embree_cli
import image_compare
import povray_export
import report
import scene_gen
from raytrace_cli import REPO, Raytrace, add_benchmark_arguments, size_flags
from timing import Summary, interleave

SEED_SCENES = ["showcase", "triangles_a", "triangles_b", "phong_spheres", "shadow", "reflections", "cylinder",
               "mesh_knot"]  # whitted1980 is left out: scene2pov cannot export glass
COLUMNS = ["scene", "width", "height", "max_depth", "ours_s", "ours_min_s", "ours_max_s", "povray_s",
           "povray_min_s", "povray_max_s", "povray_parse_s", "povray_trace_s", "ratio", "ours_render_s",
           "rays_total", "mrays_per_s", "max_level_diff", "fraction_over_1_level"]
EMBREE_COLUMNS = ["trace_s", "mrays_per_s", "rays_total", "ours_per_embree", "ours_per_embree_min",
                  "ours_per_embree_max", "max_level_diff"]
COLUMNS += [f"{series}_{column}" for series in embree_cli.SERIES for column in EMBREE_COLUMNS]


def benchmark_set(work_dir, extra):
    """(name, path) of every scene in the set; the 1 000-sphere scene is generated into work_dir."""
    scenes = [(name, os.path.join(REPO, "scenes", name + ".json")) for name in SEED_SCENES]
    spheres = os.path.join(work_dir, "spheres_1000.json")
    scene_gen.write_sphere_scene(1000, spheres)
    scenes.append(("spheres_1000", spheres))
    for name, write in scene_gen.NAMED_SCENES.items():  # issue 19's Embree workloads
        path = os.path.join(work_dir, name + ".json")
        write(path)
        scenes.append((name, path))
    scenes += [(os.path.splitext(os.path.basename(p))[0], p) for p in extra]
    return scenes


def median_or_blank(samples):
    return Summary(samples).median if samples else ""


def embree_columns(series, samples, ours_png, embree_png):
    """The CSV columns of one Embree series: its throughput, and ours over it round by round."""
    measured = samples[series]
    ratios = Summary([a / b for a, b in zip(samples["ours"]["mrays_per_s"], measured["mrays_per_s"])])
    values = {"trace_s": Summary(measured["render"]).median, "mrays_per_s": Summary(measured["mrays_per_s"]).median,
              "rays_total": measured["rays"][-1], "ours_per_embree": ratios.median,
              "ours_per_embree_min": ratios.low, "ours_per_embree_max": ratios.high,
              "max_level_diff": image_compare.level_difference(ours_png, embree_png)["max_level_diff"]}
    return {f"{series}_{column}": value for column, value in values.items()}


def peer_scene(raytrace, embree, name, scene, args, accel_args, work_dir, out_dir):
    pov = os.path.join(work_dir, name + ".pov")
    ours_png = os.path.join(work_dir, name + "_ours.png")
    pov_png = os.path.join(work_dir, name + "_povray.png")
    stats_path = os.path.join(work_dir, name + "_stats.json")
    povray_export.export_scene_file(scene, pov, args.width, args.height, args.max_depth)
    size = size_flags(args.width, args.height, args.max_depth)
    last_stats = {}

    def ours():
        wall, stats = raytrace.render(scene, ours_png, size + accel_args, stats_path)
        last_stats.update(stats)
        return {"wall": wall, "render": stats["time_s"]["render"], "mrays_per_s": stats["mrays_per_s"]}

    def povray():
        return povray_export.render_timed(pov, pov_png, args.width, args.height, args.povray_threads, work_dir)

    contenders = {"ours": ours, "povray": povray}
    embree_png = {series: os.path.join(work_dir, f"{name}_{series}.png") for series in embree}
    for series, mode in embree.items():
        contenders[series] = embree_cli.contender(args.embree, mode, scene, size, work_dir, embree_png[series])
    print(f"{name}: {scene}")
    samples = interleave(contenders, args.rounds, args.warmup)
    mine, theirs = Summary(samples["ours"]["wall"]), Summary(samples["povray"]["wall"])
    difference = image_compare.level_difference(ours_png, pov_png)
    os.makedirs(os.path.join(out_dir, "peer"), exist_ok=True)
    image_compare.side_by_side(ours_png, pov_png, os.path.join(out_dir, "peer", name + ".png"))
    row = {"scene": name, "width": args.width, "height": args.height, "max_depth": args.max_depth,
           "ours_s": mine.median, "ours_min_s": mine.low, "ours_max_s": mine.high,
           "povray_s": theirs.median, "povray_min_s": theirs.low, "povray_max_s": theirs.high,
           "povray_parse_s": median_or_blank(samples["povray"].get("parse")),
           "povray_trace_s": median_or_blank(samples["povray"].get("trace")),
           "ratio": mine.median / theirs.median,
           "ours_render_s": Summary(samples["ours"]["render"]).median,
           "rays_total": last_stats["rays"]["total"],
           "mrays_per_s": Summary(samples["ours"]["mrays_per_s"]).median,
           "max_level_diff": difference["max_level_diff"],
           "fraction_over_1_level": difference["fraction_over_tolerance"]}
    for series in embree:
        row.update(embree_columns(series, samples, ours_png, embree_png[series]))
    print(f"  ours {mine}  POV-Ray {theirs}  ratio {row['ratio']:.3f}  {row['mrays_per_s']:.1f} Mrays/s  "
          f"max diff {row['max_level_diff']} levels, {100 * row['fraction_over_1_level']:.4f} % of pixels > 1")
    for series in embree:
        print(f"  {embree_cli.LABELS[series]} {row[series + '_mrays_per_s']:.1f} Mrays/s, ours / it "
              f"{row[series + '_ours_per_embree']:.3f}, rays {row[series + '_rays_total']} (ours {row['rays_total']})")
    return row


def embree_table(rows, embree):
    """Throughput beside Embree's, with the per-round ratio's median [min..max]."""
    header = ["scene", "ours Mrays/s"]
    for series in embree:
        header += [f"{embree_cli.LABELS[series]} Mrays/s", f"ours / {embree_cli.LABELS[series]}"]
    header += ["Embree rays - ours", "max level diff"]
    table = []
    for r in rows:
        cells = [r["scene"], f"{r['mrays_per_s']:.1f}"]
        for series in embree:
            cells += [f"{r[series + '_mrays_per_s']:.1f}",
                      f"{r[series + '_ours_per_embree']:.2f} [{r[series + '_ours_per_embree_min']:.2f}.."
                      f"{r[series + '_ours_per_embree_max']:.2f}]"]
        cells.append(" / ".join(str(r[series + "_rays_total"] - r["rays_total"]) for series in embree))
        cells.append(" / ".join(str(r[series + "_max_level_diff"]) for series in embree))
        table.append(cells)
    return report.markdown_table(header, table)


def markdown(rows, args, device, notes, embree):
    table = report.markdown_table(
        ["scene", "ours s", "POV-Ray s", "ratio", "Mrays/s", "max level diff", "pixels > 1 level"],
        [[f"[{r['scene']}](peer/{r['scene']}.png)",
          f"{r['ours_s']:.3f} [{r['ours_min_s']:.3f}..{r['ours_max_s']:.3f}]",
          f"{r['povray_s']:.3f} [{r['povray_min_s']:.3f}..{r['povray_max_s']:.3f}]",
          f"{r['ratio']:.3f}", f"{r['mrays_per_s']:.1f}", r["max_level_diff"],
          f"{100 * r['fraction_over_1_level']:.4f} %"] for r in rows])
    return "\n".join([
        "### Against POV-Ray 3.7 (peer run)", "",
        f"{args.width}x{args.height}, depth {args.max_depth}, no antialiasing; whole-process wall time of "
        f"`raytrace render ... -o x.png` and `povray +WT{args.povray_threads} -A` on the scene exported by "
        f"tools/scene2pov.py; ours on {device}. Ratio = ours / POV-Ray (lower is better). "
        + report.noisy_machine_note(args.rounds, args.warmup), "",
        *[note.rstrip("\n") + "\n" for note in notes], table,
        "Each scene name links to both images side by side (ours left). The level columns compare the two "
        "8-bit images: POV-Ray is an independent oracle for our shading model.", "",
        *(["### Against Embree 3 (same sitting)", "",
           "Embree's rtcIntersect1 traces one ray at a time, rtcIntersect16 the 16 pixels of a 4x4 tile as one "
           "packet (their shadow "
           "feelers and children as packets of the lanes that have one), on every core of this machine with "
           "std::thread, the same rays as ours (tools/bench/embree_ref). Throughput = rays / trace time, the BVH "
           "build excluded; ours = rays.total / time_s.render. Ratios are ours / Embree per interleaved round, "
           "median [min..max]. The last columns give, for each mode, the difference in rays counted and the largest "
           "8-bit difference from our image (Embree's triangle test is not watertight, so a few grazing rays may "
           "go differently).", "",
           embree_table(rows, embree), ""] if embree else [])])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_benchmark_arguments(parser, rounds=5)
    parser.add_argument("--povray-threads", type=int, default=povray_export.DEFAULT_POVRAY_THREADS)
    parser.add_argument("--accel", help="pass --accel MODE to raytrace (when it has the flag)")
    parser.add_argument("--scene", action="append", default=[], help="extra scene JSON (e.g. a stress scene)")
    parser.add_argument("--only", action="append", help="run only these scene names")
    embree_cli.add_embree_argument(parser)
    args = parser.parse_args()

    raytrace = Raytrace(args.binary)
    notes, accel_args = [], []
    embree = embree_cli.series(args.embree, notes)
    if args.accel:
        if raytrace.supports_flag("--accel"):
            accel_args = ["--accel", args.accel]
            notes.append(f"Our renderer ran with `--accel {args.accel}`.\n")
        else:
            print(f"note: {args.binary} has no --accel flag yet; rendering without it")
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_peer_") as work_dir:
        for name, scene in benchmark_set(work_dir, args.scene):
            if args.only and name not in args.only:
                continue
            rows.append(peer_scene(raytrace, embree, name, scene, args, accel_args, work_dir, args.out_dir))
    report.write_csv(os.path.join(args.out_dir, "peer.csv"), rows, COLUMNS)
    report.write_page(os.path.join(args.out_dir, "peer.md"),
                      markdown(rows, args, raytrace.device_name(), notes, embree), raytrace, args.rounds)
    print(f"wrote {args.out_dir}/peer.csv, peer.md, peer/*.png")


if __name__ == "__main__":
    main()
