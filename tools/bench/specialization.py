#!/usr/bin/python3
"""The gain of scene specialization (issue 5 section 1): specialized pipeline against the general one.

The kernel is specialized through Vulkan specialization constants derived
from the scene (primitive counts, lights, whether any material reflects).
`raytrace render --no-specialize` forces the general kernel (every primitive
kind via dynamic counts, the reflection loop always present); this tool
renders, interleaved, each test scene both ways and reports the GPU time
ratio. Test scenes are derived from the showcase at run time: spheres only
(triangles and cylinder removed), no reflection (every reflectivity 0), and
the showcase itself. Writes docs/bench/specialization.csv and .md.

Usage: tools/bench/specialization.py [--rounds K] [--width W --height H]
"""

import argparse
import copy
import json
import os
import tempfile

import report
from raytrace_cli import REPO, Raytrace, add_benchmark_arguments, size_flags
from timing import Summary, interleave

GENERAL_FLAG = "--no-specialize"
COLUMNS = ["scene", "pipeline", "render_s", "render_min_s", "render_max_s", "whole_s", "specialization",
           "general_over_specialized"]


def derived_scenes(work_dir):
    """(name, path) of the test scenes, written into work_dir from scenes/showcase.json."""
    with open(os.path.join(REPO, "scenes", "showcase.json"), encoding="utf-8") as f:
        showcase = json.load(f)
    spheres_only = copy.deepcopy(showcase)
    spheres_only["objects"] = [o for o in showcase["objects"] if o["type"] == "sphere"]
    no_reflection = copy.deepcopy(showcase)
    for material in no_reflection["materials"].values():
        material["reflectivity"] = 0
    scenes = []
    for name, scene in (("spheres_only", spheres_only), ("no_reflection", no_reflection), ("showcase", showcase)):
        path = os.path.join(work_dir, name + ".json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(scene, f)
        scenes.append((name, path))
    return scenes


def measure(raytrace, name, scene, pipelines, args, work_dir):
    size = size_flags(args.width, args.height, args.max_depth)
    specializations = {}

    def contender(pipeline, extra):
        def run():
            wall, stats = raytrace.render(scene, os.path.join(work_dir, "out.png"), size + extra,
                                          os.path.join(work_dir, "stats.json"))
            specializations[pipeline] = stats.get("specialization", "")
            return {"render": stats["time_s"]["render"], "wall": wall}
        return run

    print(f"{name}:")
    samples = interleave({p: contender(p, extra) for p, extra in pipelines.items()}, args.rounds, args.warmup)
    rows = []
    for pipeline, measured in samples.items():
        render = Summary(measured["render"])
        rows.append({"scene": name, "pipeline": pipeline, "render_s": render.median, "render_min_s": render.low,
                     "render_max_s": render.high, "whole_s": Summary(measured["wall"]).median,
                     "specialization": specializations[pipeline], "general_over_specialized": ""})
    by_pipeline = {row["pipeline"]: row for row in rows}
    if "general" in by_pipeline:
        gain = by_pipeline["general"]["render_s"] / by_pipeline["specialized"]["render_s"]
        for row in rows:
            row["general_over_specialized"] = gain
        print(f"  general / specialized GPU time: {gain:.2f}")
    return rows


def markdown(rows, args, device, notes):
    table = report.markdown_table(
        ["scene", "pipeline", "render s", "whole command s", "general / specialized", "specialized to"],
        [[r["scene"], r["pipeline"], f"{r['render_s']:.3f} [{r['render_min_s']:.3f}..{r['render_max_s']:.3f}]",
          f"{r['whole_s']:.3f}",
          f"{r['general_over_specialized']:.2f}" if r["general_over_specialized"] != "" else "",
          f"`{r['specialization']}`"] for r in rows])
    return "\n".join([
        "### Scene specialization", "",
        f"{args.width}x{args.height}, depth {args.max_depth}, on {device}: GPU render time (time_s.render) of the "
        f"pipeline specialized to the scene against the general one (`{GENERAL_FLAG}`). "
        + report.noisy_machine_note(args.rounds, args.warmup), "",
        *[f"- {note}" for note in notes], "", table])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_benchmark_arguments(parser, rounds=5)
    args = parser.parse_args()

    raytrace = Raytrace(args.binary)
    pipelines, notes = {"specialized": []}, []
    if raytrace.supports_flag(GENERAL_FLAG):
        pipelines["general"] = [GENERAL_FLAG]
    else:
        notes.append(f"The renderer has no {GENERAL_FLAG} flag yet: only the specialized pipeline was timed, "
                     "so no gain can be stated.")
        print("note: " + notes[-1])
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_specialization_") as work_dir:
        for name, scene in derived_scenes(work_dir):
            rows += measure(raytrace, name, scene, pipelines, args, work_dir)
    report.write_csv(os.path.join(args.out_dir, "specialization.csv"), rows, COLUMNS)
    report.write_page(os.path.join(args.out_dir, "specialization.md"),
                      markdown(rows, args, raytrace.device_name(), notes), raytrace, args.rounds)
    print(f"wrote {args.out_dir}/specialization.csv, .md")


if __name__ == "__main__":
    main()
