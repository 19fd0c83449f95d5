"""The speed-against-accuracy summary over scenes, and the page's markdown.

A method set names a method for every family; on a scene without cylinders
the cylinder method cannot matter, so there the set runs as its projection
(method_sets.project), the same point as the default cylinder method.
"""

import itertools
import statistics

import method_sets
import report
from speed_vs_accuracy_chart import pareto_front

COLUMNS = ["triangle", "sphere", "cylinder", "offset", "precision", "time_ratio_median", "time_ratio_min",
           "time_ratio_max", "worst_linear_rmse", "worst_rmse_scene", "worst_fraction_over_1_level",
           "worst_fraction_scene", "is_default", "is_reference", "on_pareto_front"]


def default_row(result):
    return next(r for r in result["rows"] if r["is_default"])


def row_for(result, method_set):
    """The row a scene measured for method_set, or None where the device rejected it."""
    wanted = method_sets.project(method_set, result["defaults"], result["primitive_types"])
    return next((r for r in result["rows"] if all(r[f] == wanted[f] for f in method_sets.FAMILIES)), None)


def summarise(results):
    """One row per method set seen on any scene: time relative to each scene's default, worst errors."""
    names = {f: sorted({r[f] for result in results for r in result["rows"]}) for f in method_sets.FAMILIES}
    defaults = results[0]["defaults"]
    reference = dict(defaults, precision="float64")
    sets = []
    for combo in itertools.product(*(names[f] for f in method_sets.FAMILIES)):
        method_set = dict(zip(method_sets.FAMILIES, combo))
        measured = [(result, row_for(result, method_set)) for result in results]
        if any(row is None for _, row in measured):
            continue
        ratios = [row["render_s"] / default_row(result)["render_s"] for result, row in measured]
        entry = dict(method_set, time_ratio_median=statistics.median(ratios), time_ratio_min=min(ratios),
                     time_ratio_max=max(ratios), is_default=method_set == defaults,
                     is_reference=method_set == reference)
        for key, column, scene_column in (("linear_rmse", "worst_linear_rmse", "worst_rmse_scene"),
                                          ("fraction_over_1_level", "worst_fraction_over_1_level",
                                           "worst_fraction_scene")):
            worst_result, worst = max(measured, key=lambda pair: pair[1][key])
            entry[column], entry[scene_column] = worst[key], worst_result["name"]
        sets.append(entry)
    front = pareto_front(sets, "worst_fraction_over_1_level", "time_ratio_median")
    for entry in sets:
        entry["on_pareto_front"] = any(entry is f for f in front)
    return sets


def percent(fraction):
    return f"{100 * fraction:.4f} %"


def one_change_rows(sets):
    """The default set with one family changed: what that one method costs and where it breaks."""
    default = next(s for s in sets if s["is_default"])
    rows = []
    for family in method_sets.FAMILIES:
        for entry in sets:
            changed = [f for f in method_sets.FAMILIES if entry[f] != default[f]]
            if changed == [family]:
                rows.append([f"{family} {entry[family]}", f"{entry['time_ratio_median']:.2f} "
                             f"[{entry['time_ratio_min']:.2f}..{entry['time_ratio_max']:.2f}]",
                             f"{percent(entry['worst_fraction_over_1_level'])} ({entry['worst_fraction_scene']})",
                             f"{entry['worst_linear_rmse']:.3g} ({entry['worst_rmse_scene']})"])
    return rows


def scene_rows(results):
    """Per scene: distinct sets, the default's time and error, the fastest and the worst set."""
    rows = []
    for result in results:
        default, all_rows = default_row(result), result["rows"]
        fastest = min(all_rows, key=lambda r: r["render_s"])
        worst = max(all_rows, key=lambda r: r["fraction_over_1_level"])
        rows.append([result["name"], len(all_rows),
                     ", ".join(f for f in method_sets.FAMILIES
                               if not method_sets.applies(f, result["primitive_types"])) or "none",
                     f"{default['render_s'] * 1e3:.1f} [{default['render_min_s'] * 1e3:.1f}.."
                     f"{default['render_max_s'] * 1e3:.1f}]",
                     f"{percent(default['fraction_over_1_level'])}, {default['linear_rmse']:.3g}",
                     f"{method_sets.label(fastest)} {fastest['render_s'] / default['render_s']:.2f}×",
                     f"{method_sets.label(worst)} {percent(worst['fraction_over_1_level'])}"])
    return rows


def markdown(results, sets, what, run):
    """The page. run: size, runs, device, depth, estimate_s, elapsed_s, size_note."""
    scenes = ", ".join(f"`{r['name']}`" for r in results)
    parts = [
        "### Speed against accuracy", "",
        f"Every distinct method set (triangle × sphere × cylinder × offset × precision) on {len(results)} scenes "
        f"where the methods differ: {scenes}. {run['size']}, {run['depth']}, on {run['device']}. Time is the "
        f"median GPU render time (`time_s.render`) of {run['runs']} run(s) per set, interleaved across the sets of a "
        "scene; error is against the float64 render with the default methods, as the linear RMSE of the EXR and "
        "the fraction of 8-bit pixels more than one level off. " + report.noisy_machine_note(run["runs"], 1),
        "",
        f"The measurement took {run['elapsed_s'] / 60:.1f} min, after a pilot of {run['pilot_s'] / 60:.1f} min "
        f"(each scene's default and float64 sets at two small sizes) that estimated it at "
        f"{run['estimate_s'] / 60:.1f} min. {run['size_note']}".rstrip(), "",
        "#### Summary: every set over every scene", "",
        "![median time against worst error](speed_vs_accuracy.png)", "",
        "Each point is one method set: its median, over the scenes, of its GPU time relative to the default "
        "set on the same scene (the bar: the smallest and largest ratio), against its worst error on any scene. "
        "The front joins the sets no other set beats in both.", "",
        "What one method costs and where it breaks: the default set with one family changed.", "",
        report.markdown_table(["changed to", "time vs default, median [min..max] over scenes",
                               "worst pixels > 1 level (scene)", "worst RMSE (scene)"], one_change_rows(sets)),
        "Pareto front of the summary (no other set is both faster and closer to float64 on its worst scene):", "",
        report.markdown_table(
            ["methods", "time vs default", "worst pixels > 1 level", "worst RMSE"],
            [[method_sets.label(s) + (" (default)" if s["is_default"] else ""), f"{s['time_ratio_median']:.2f}",
              f"{percent(s['worst_fraction_over_1_level'])} ({s['worst_fraction_scene']})",
              f"{s['worst_linear_rmse']:.3g}"]
             for s in sorted(sets, key=lambda s: s["time_ratio_median"]) if s["on_pareto_front"] or s["is_default"]]),
        "#### Per scene", "",
        "A family whose primitive a scene lacks cannot change its image or time: it is not timed twice there.", "",
        report.markdown_table(["scene", "distinct sets", "families that cannot matter", "default ms [min..max]",
                               "default error (pixels > 1 level, RMSE)", "fastest set, time vs default",
                               "worst set, pixels > 1 level"], scene_rows(results)),
    ]
    for result in results:
        name = result["name"]
        parts += [f"#### {name}", "", what.get(name, ""), "",
                  f"![speed against accuracy, {name}](speed_vs_accuracy_{name}.png)", "",
                  report.markdown_table(
                      ["methods (Pareto front)", "render ms [min..max]", "RMSE", "pixels > 1 level"],
                      [[method_sets.label(r) + (" (default)" if r["is_default"] else ""),
                        f"{r['render_s'] * 1e3:.1f} [{r['render_min_s'] * 1e3:.1f}..{r['render_max_s'] * 1e3:.1f}]",
                        f"{r['linear_rmse']:.3g}", percent(r["fraction_over_1_level"])]
                       for r in sorted(result["rows"], key=lambda r: r["render_s"])
                       if r["on_pareto_front"] or r["is_default"]])]
    return "\n".join(parts)
