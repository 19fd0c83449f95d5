#!/usr/bin/env python3
"""Kernel ablation: the speed work's steps and rejected attempts, timed A/B.

Each variant is a git revision of this repository, optionally with a patch
from tools/bench/ablation/ applied (the attempts that were measured and not
kept). Every variant is built once into build/ablation/<name>/ (only the
`raytrace` target), then all variants render each scene in alternation for
--rounds rounds. Reported per variant and scene: GPU milliseconds (median and
min of `time_s.render`), Mrays/s from `rays.total`, and whether the image is
bit-identical to the first variant's (float EXR; RMSE when not).

Writes docs/bench/ablation.csv and docs/bench/ablation.md.
Usage: tools/bench/ablation.py [--rounds N] [--scenes a.json ...] [--out-dir DIR]
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from image_compare import linear_rmse  # noqa: E402
import report  # noqa: E402
from raytrace_cli import REPO, Raytrace, add_binary_argument, add_out_dir_argument, add_rounds_arguments  # noqa: E402
from timing import Summary, interleave  # noqa: E402

PATCHES = os.path.join(REPO, "tools", "bench", "ablation")
SHIPPING = "this-tree"

# (name, revision, patch or None, what it is). The revisions are the commits
# of the speed work on main; each row adds one step to the row before it,
# except the rejected attempts, which say what they start from.
VARIANTS = [
    ("baseline", "af48b2c", None, "main before the speed work"),
    ("straight-line", "e4b5e0b", None, "no early exits in shadow loops, straight-line cylinder, guarded light loop"),
    ("no-fp64-fallback", "06536a8", None, "float32 kernel without the watertight test's double fallback"),
    ("compact-feelers (rejected)", "06536a8", "compact-feelers.patch",
     "shadow feelers dealt out over the subgroup (ballot + shuffle), on no-fp64-fallback"),
    ("one-feeler-origin", "66e1f26", None, "one offset origin per shading point for all lights"),
    ("bvh-packets (rejected)", "66e1f26", "bvh-packets.patch",
     "subgroup packet BVH traversal with elected uniform loads, on one-feeler-origin"),
    ("texel-buffers", "1c0172d", None, "scene arrays read as uniform texel buffers"),
    ("spread-rows", "3475072", None, "workgroup rows spread over the tile, balancing llvmpipe's per-thread runs"),
    ("bvh4", "9c34ea1", None, "BVH walked 4-wide, collapsed from the binary tree"),
    ("mesa25-tree", "bba892d", None,
     "issue 19 on Mesa 25: quantized 4-wide nodes, leaf entries read in place, the kernel specialized by the host"),
    # The last row is the checkout itself (--binary): the kernel that ships, which the README quotes.
    (SHIPPING, None, None, "the kernel that ships: this checkout's build"),
]

DEFAULT_SCENES = ["scenes/showcase.json", "scenes/mesh_knot.json"]


def build_variant(name, revision, patch, root):
    """Build `raytrace` for one variant into root/<name>/; returns the binary path."""
    slug = name.split(" ")[0]
    build = os.path.join(root, slug)
    binary = os.path.join(build, "raytrace")
    if os.path.exists(binary):
        return binary
    source = os.path.join(root, slug + "-src")
    shutil.rmtree(source, ignore_errors=True)
    subprocess.run(["git", "-C", REPO, "worktree", "add", "--force", "--detach", source, revision], check=True,
                   stdout=subprocess.DEVNULL)
    try:
        if patch:
            subprocess.run(["git", "-C", source, "apply", os.path.join(PATCHES, patch)], check=True)
        # ccache, where installed, makes a second run's builds near free.
        launcher = ([f"-DCMAKE_{lang}_COMPILER_LAUNCHER=ccache" for lang in ("C", "CXX")]
                    if shutil.which("ccache") else [])
        subprocess.run(["cmake", "-S", source, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release", *launcher],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", build, "--target", "raytrace"], check=True, stdout=subprocess.DEVNULL)
    finally:
        subprocess.run(["git", "-C", REPO, "worktree", "remove", "--force", source], check=False)
    return binary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_binary_argument(parser)
    add_rounds_arguments(parser, rounds=5)
    parser.add_argument("--scenes", nargs="+", default=DEFAULT_SCENES)
    parser.add_argument("--build-root", default=os.path.join(REPO, "build", "ablation"))
    add_out_dir_argument(parser)
    parser.add_argument("--build-only", action="store_true", help="build the variants, time nothing")
    parser.add_argument("--variant", action="append", choices=[v[0].split(" ")[0] for v in VARIANTS],
                        help="only these variants (default: all; the first in the table is the images' baseline)")
    parser.add_argument("--size", help="WIDTHxHEIGHT instead of each scene's own (a smoke run)")
    args = parser.parse_args()

    variants = [v for v in VARIANTS if not args.variant or v[0].split(" ")[0] in args.variant]
    size = ["--width", args.size.split("x")[0], "--height", args.size.split("x")[1]] if args.size else []
    os.makedirs(args.build_root, exist_ok=True)
    binaries = {name: Raytrace(build_variant(name, rev, patch, args.build_root) if rev else args.binary)
                for name, rev, patch, _ in variants}
    if args.build_only:
        return
    device = next(iter(binaries.values())).device_name()
    rows = []
    with tempfile.TemporaryDirectory(prefix="ablation_") as tmp:
        for scene in args.scenes:
            stem = os.path.splitext(os.path.basename(scene))[0]
            rays, sizes = {}, {}

            def contender(name, rt):
                def run():
                    out = os.path.join(tmp, f"{stem}-{name.split(' ')[0]}.exr")
                    _, stats = rt.render(os.path.join(REPO, scene), out, size, os.path.join(tmp, "s.json"))
                    rays[name] = stats["rays"]["total"]
                    sizes[name] = f"{stats['width']}x{stats['height']}"
                    return {"gpu": stats["time_s"]["render"]}
                return run

            results = interleave({n: contender(n, rt) for n, rt in binaries.items()}, args.rounds, args.warmup)
            reference = os.path.join(tmp, f"{stem}-{variants[0][0].split(' ')[0]}.exr")
            for name, rev, patch, what in variants:
                gpu = Summary(results[name]["gpu"])
                image = os.path.join(tmp, f"{stem}-{name.split(' ')[0]}.exr")
                rmse = linear_rmse(reference, image)
                rows.append({"scene": stem, "variant": name, "revision": rev or report.commit(),
                             "patch": patch or "",
                             "what": what, "gpu_ms_median": round(gpu.median * 1e3, 1),
                             "gpu_ms_min": round(gpu.low * 1e3, 1),
                             "mrays_per_s": round(rays[name] / gpu.median / 1e6, 2), "size": sizes[name],
                             "image_vs_baseline": "identical" if rmse == 0.0 else f"RMSE {rmse:.3g}"})

    report.write_csv(os.path.join(args.out_dir, "ablation.csv"), rows, list(rows[0]))
    built = [f"{rev}{' + ' + patch if patch else ''}" if rev else f"{report.commit()} (this checkout's build)"
             for _, rev, patch, _ in variants]
    text = ("# Kernel ablation\n\n"
            f"Made by `tools/bench/ablation.py` on {device}: {args.size or '1920x1080 as each scene file says'}, "
            f"{args.rounds} interleaved rounds after {args.warmup} warm-up; GPU time is `time_s.render` "
            "(timestamp queries). Each row is a git revision of main (plus a patch from "
            "`tools/bench/ablation/` for the rejected attempts), built by the tool, the last row this "
            "checkout's own build; images compared as float EXR with the baseline's. Attempts measured "
            "once and not scripted, and what limits: [attempts.md](attempts.md).\n\n"
            + report.markdown_table(
                ["scene", "variant", "GPU ms median", "GPU ms min", "Mrays/s", "image vs baseline", "what"],
                [[r["scene"], r["variant"], r["gpu_ms_median"], r["gpu_ms_min"], r["mrays_per_s"],
                  r["image_vs_baseline"], r["what"]] for r in rows]))
    report.write_page(os.path.join(args.out_dir, "ablation.md"), text, binaries.get(SHIPPING) or Raytrace(args.binary),
                      args.rounds, built)
    print(f"wrote {args.out_dir}/ablation.csv and ablation.md", file=sys.stderr)


if __name__ == "__main__":
    main()
