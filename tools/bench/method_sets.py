"""Which method combinations are distinct for a scene, read from the renderer itself.

The method names come from `raytrace render --help` and the default set from
the specialization line of a plain render, so this file holds no copy of the
renderer's tables. A family whose primitive the scene lacks contributes only
its default: a cylinder test on a scene without cylinders is the same point.
"""

import itertools
import json
import re

# Families in the order of the specialization line and of our CLI flags.
FAMILIES = ["triangle", "sphere", "cylinder", "offset", "precision"]
# Which scene object types make a family matter; None: it matters for every scene.
FAMILY_PRIMITIVES = {"triangle": {"triangle", "mesh"}, "sphere": {"sphere"}, "cylinder": {"cylinder"},
                     "offset": None, "precision": None}


def method_names(help_text):
    """{family: [names]} from the choice lists CLI11 prints, e.g. `--sphere TEXT:{naive,stable}`."""
    names = {}
    for family in FAMILIES:
        match = re.search(r"--" + family + r" TEXT:\{([^}]*)\}", help_text)
        if not match:
            raise ValueError(f"raytrace render --help lists no choices for --{family}")
        names[family] = match.group(1).split(",")
    return names


def parse_specialization(line):
    """{family: name} from a specialization line such as 'spheres=3 ... triangle=watertight ...'."""
    fields = dict(part.split("=", 1) for part in line.split() if "=" in part)
    return {family: fields[family] for family in FAMILIES}


def scene_primitive_types(scene_path):
    with open(scene_path, encoding="utf-8") as f:
        return {obj.get("type") for obj in json.load(f).get("objects", [])}


def distinct_method_sets(names, defaults, primitive_types):
    """Every combination that can change the image or the time for a scene with these primitive types."""
    choices = [names[family] if applies(family, primitive_types) else [defaults[family]] for family in FAMILIES]
    return [dict(zip(FAMILIES, combo)) for combo in itertools.product(*choices)]


def flags(method_set):
    return [arg for family in FAMILIES for arg in (f"--{family}", method_set[family])]


def label(method_set):
    return "/".join(method_set[family] for family in FAMILIES)


def applies(family, primitive_types):
    """Whether a family's method can change a scene with these primitive types."""
    wanted = FAMILY_PRIMITIVES[family]
    return wanted is None or bool(wanted & primitive_types)


def project(method_set, defaults, primitive_types):
    """The set a scene actually runs for method_set: families it cannot tell apart at their default."""
    return {family: method_set[family] if applies(family, primitive_types) else defaults[family]
            for family in FAMILIES}
