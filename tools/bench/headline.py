"""The README's headline figures, read from the tables they link.

`readme_section.py --readme README.md` writes them between BEGIN and END;
tests/docs/check_docs.py compares the README's block with what this module
makes of the tables in the tree, and each headline page's stamp with the
kernel in the tree (report.kernel_digest), so that a number typed by hand, a
table regenerated without the README, or a page measured on another kernel
fails the suite. Only this module knows which cell of which table a figure is.
"""

import csv
import os
import re
import textwrap

import report

BEGIN = ("<!-- The headline figures: made by `tools/bench/readme_section.py --readme README.md` from the tables "
         "they link. Do not edit. -->")
END = "<!-- End of the headline figures. -->"
# The docs/bench pages the figures come from, whose stamps must name the kernel in the tree.
PAGES = ["peer.md", "ablation.md", "startup.md", "loading_table.md", "antialiasing.md", "speed_vs_accuracy.md"]
# Every page tools/bench/run_all.sh regenerates: each must carry the stamp of the kernel in the tree too.
STAMPED_PAGES = PAGES + ["scaling.md", "specialization.md", "profile.md", "progress.md"]
# peer.csv's own seed scenes other than the showcase, the mesh and the generated ones.
PEER_SMALL_SCENES = ["triangles_a", "triangles_b", "phong_spheres", "shadow", "reflections", "cylinder"]
# The stability sweep's case families, by what a failure there means. mesh-double-hit counts
# rays that meet both triangles of a shared edge, which the nearest-hit tie-break resolves:
# not a failure of the image.
STABILITY_FAMILIES = {"cracks on closed meshes": ("mesh-crack", "mesh-escape"),
                      "wrong sphere and cylinder hits": ("sphere-far", "sphere-tiny", "cylinder"),
                      "self-intersections or leaks of spawned rays": ("spawn-acne", "spawn-leak", "refraction-acne",
                                                                      "refraction-leak", "refraction-internal",
                                                                      "refraction-axial")}
# The families the sweep tests method by method (precision is a kernel, not a method there).
STABILITY_METHOD_FAMILIES = ["triangle", "sphere", "cylinder", "offset"]
AA_THRESHOLD = "0.05"  # the adaptive setting the README's command tour runs on whitted1980


def read_csv(path):
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8", newline="") as f:
        return list(csv.DictReader(f))


def link(repo_relative):
    return f"[{repo_relative}]({repo_relative})"


def missing(table, tool):
    return f"(`{table}` is not there yet: `tools/bench/{tool}` writes it)"


def peer_line(rows):
    by = {r["scene"]: r for r in rows}
    show = by["showcase"]
    small = [float(by[s]["ratio"]) for s in PEER_SMALL_SCENES if s in by]
    worst = max(rows, key=lambda r: float(r["fraction_over_1_level"]))
    return (f"the showcase at {show['width']}×{show['height']} in {float(show['ratio']):.2f}× POV-Ray's time "
            f"({float(show['ours_s']):.2f} s against {float(show['povray_s']):.2f} s), the other "
            f"{len(small)} assignment scenes in {min(small):.2f}–{max(small):.2f}×, the 102 k-triangle `mesh_knot` "
            f"in {float(by['mesh_knot']['ratio']):.2f}× and 1000 spheres through the BVH in "
            f"{float(by['spheres_1000']['ratio']):.2f}×; the images agree to one 8-bit level on all but "
            f"{100 * float(worst['fraction_over_1_level']):.4f} % of pixels or fewer (the most: `{worst['scene']}`)")


def shipping_row(rows, scene):
    """ablation.csv's last row for the scene: the kernel that ships (ablation.py measures the checkout last)."""
    return [r for r in rows if r["scene"] == scene][-1]


def kernel_lines(rows):
    show, knot = shipping_row(rows, "showcase"), shipping_row(rows, "mesh_knot")
    return (f"the showcase at {show['mrays_per_s']} Mrays/s of GPU time ({show.get('size', '1920x1080')}, "
            f"{show['gpu_ms_median']} ms), every step of the speed work and every rejected attempt timed",
            f"the 102 k-triangle `mesh_knot` at {knot['mrays_per_s']} Mrays/s through a 4-wide BVH "
            f"({knot['gpu_ms_median']} ms)")


def startup_line(rows):
    new = {r["command"]: float(r["new_s"]) for r in rows}
    return (f"`raytrace --version` in {1e3 * new['--version']:.0f} ms, `validate` of the showcase in "
            f"{1e3 * new['validate showcase']:.0f} ms, a 64×36 render in {new['render showcase 64x36 png']:.2f} s "
            f"whole process ({new['render showcase 64x36 png, kernel cache empty']:.2f} s with the kernel cache "
            "empty; lavapipe's own cache of machine code is warm in both)")


def loading_line(rows):
    row = next(r for r in rows if r["scene"] == "spheres_1m")
    return (f"a million spheres of JSON ({row['mb']} MB) loaded and packed in {float(row['load+pack']):.2f} s, "
            f"at most {float(row['max_rss_mb']):.0f} MB resident")


def stability_line(rows, defaults):
    default_methods = {defaults[family] for family in STABILITY_METHOD_FAMILIES}
    counts = []
    for what, families in STABILITY_FAMILIES.items():
        cases = [r for r in rows if r["method"] in default_methods and r["case"].split("/")[0] in families]
        counts.append(f"{sum(int(r['failures']) for r in cases)} {what}")
    others = [r for r in rows if r["method"] not in default_methods and not r["method"].endswith("-float64")
              and r["case"].split("/")[0] != "hostile"]
    worst = max(others, key=lambda r: float(r["failure_rate"]))
    names = ", ".join(defaults[f] for f in STABILITY_METHOD_FAMILIES)
    return (f"the default methods ({names}) show " + ", ".join(counts)
            + f" over {sum(int(r['rays']) for r in rows if r['method'] in default_methods):,} rays, where other "
            f"methods fail for up to {100 * float(worst['failure_rate']):.0f} % of rays ({worst['method']} on "
            f"{worst['case']}, {worst['difficulty']})")


def antialiasing_line(rows):
    by = {r["setting"]: r for r in rows}
    full, adaptive = by["N=4"], by[f"N=4 T={AA_THRESHOLD}"]
    return (f"on `whitted1980`, 4 × 4 samples only where neighbours differ by more than {AA_THRESHOLD} reach an "
            f"RMSE of {float(adaptive['linear_rmse']):.2g} (every pixel at 4 × 4: "
            f"{float(full['linear_rmse']):.2g}) in {float(adaptive['render_s']) / float(full['render_s']):.2f}× "
            "the time")


def accuracy_line(sets):
    default = next(s for s in sets if s["is_default"] == "True")
    fastest = min(sets, key=lambda s: float(s["time_ratio_median"]))
    return (f"every method set on the scenes where methods differ: the default set's worst scene is "
            f"`{default['worst_fraction_scene']}`, "
            f"{100 * float(default['worst_fraction_over_1_level']):.2f} % of pixels more than one level off "
            f"float64; the fastest set ({fastest['triangle']}/{fastest['sphere']}/{fastest['cylinder']}/"
            f"{fastest['offset']}/{fastest['precision']}) takes {float(fastest['time_ratio_median']):.2f}× the "
            f"default's time and is off on up to {100 * float(fastest['worst_fraction_over_1_level']):.2f} % "
            f"(`{fastest['worst_fraction_scene']}`)")


def figures(repo, defaults, bench=None):
    """The markdown between BEGIN and END. defaults: {family: method} of the renderer; bench: the folder of
    the tables (docs/bench; another for a smoke run of the tools)."""
    bench = bench or os.path.join(repo, "docs", "bench")

    def table(name):
        return read_csv(os.path.join(bench, name))

    def bullet(title, text, *links, note=None):
        title = f"**{title}**" + (f" ({note})" if note else "")
        # A no-break space holds a number to its unit while wrapping; the README gets plain spaces.
        text = re.sub(r"(\d) (%|k-|ms|s\b|MB)", "\\1\u00a0\\2", text)
        return textwrap.fill(f"- {title}: {text} — " + ", ".join(links) + ".", width=100, subsequent_indent="  ",
                             break_on_hyphens=False, break_long_words=False).replace("\u00a0", " ")

    peer, ablation, startup = table("peer.csv"), table("ablation.csv"), table("startup.csv")
    loading, aa, sets = table("loading.csv"), table("antialiasing.csv"), table("speed_vs_accuracy_summary.csv")
    stability = read_csv(os.path.join(repo, "docs", "stability", "stability.csv"))
    kernel = kernel_lines(ablation) if ablation else (missing("ablation.csv", "ablation.py"),) * 2
    lines = [
        textwrap.fill("Each figure is read from the table it links, whose page is stamped with the commit, the "
                      "kernel, the driver and the machine that measured it; medians of interleaved runs.", 100), "",
        bullet("Against POV-Ray 3.7", peer_line(peer) if peer else missing("peer.csv", "peer.py"),
               link("docs/bench/peer.md"), note="whole process, PNG written, `povray +WT2 -A`"),
        bullet("Kernel", kernel[0], link("docs/bench/ablation.md")),
        bullet("BVH", kernel[1], link("docs/bench/ablation.md"), "scaling with scene size in "
               + link("docs/bench/scaling.md")),
        bullet("Speed against accuracy", accuracy_line(sets) if sets else missing("speed_vs_accuracy_summary.csv",
                                                                                  "speed_vs_accuracy.py"),
               link("docs/bench/speed_vs_accuracy.md")),
        bullet("Start-up", startup_line(startup) if startup else missing("startup.csv", "startup.py"),
               link("docs/bench/startup.md")),
        bullet("Loading", loading_line(loading) if loading else missing("loading.csv", "loading.py"),
               link("docs/bench/loading_table.md") if loading else link("docs/bench/loading.md")),
        bullet("Accuracy", stability_line(stability, defaults) if stability
               else missing("docs/stability/stability.csv", "../stability/run_full_sweep.sh"),
               link("docs/methods.md"), link("docs/stability/failure_points.md")),
        bullet("Whitted complete", "refraction through a ray stack and adaptive anti-aliasing; "
               + (antialiasing_line(aa) if aa else missing("antialiasing.csv", "antialiasing.py")),
               link("docs/bench/antialiasing.md")),
    ]
    return "\n".join(lines) + "\n"


def block(repo, defaults):
    return f"{BEGIN}\n{figures(repo, defaults)}{END}"


def replace_block(readme_text, new_block):
    """README text with its headline block replaced; ValueError when the markers are missing."""
    start, end = readme_text.find(BEGIN), readme_text.find(END)
    if start < 0 or end < start:
        raise ValueError("README.md has no headline block (the BEGIN and END markers of tools/bench/headline.py)")
    return readme_text[:start] + new_block + readme_text[end + len(END):]


def current_block(readme_text):
    start, end = readme_text.find(BEGIN), readme_text.find(END)
    return readme_text[start:end + len(END)] if 0 <= start < end else None


def stale_pages(repo):
    """(page, its digest or None) of every stamped page not stamped with the kernel in the tree."""
    tree = report.kernel_digest(repo)
    stale = []
    for page in STAMPED_PAGES:
        path = os.path.join(repo, "docs", "bench", page)
        digest = None
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                digest = report.page_digest(f.read())
        if digest != tree:
            stale.append((page, digest))
    return stale
