"""The defaults the POV-Ray exporter (tools/scene2pov.py) and the reference
model assume for keys a scene leaves out are the ones docs/scene-format.md
documents (and tests/scene/documented_defaults_test.cpp ties to the
renderer's scene.h). Every default a tool passes to .get() on the camera,
render, light and material objects of a scene is recorded and compared."""
import os
import re
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path[:0] = [HERE, os.path.join(REPO, "tools")]

import scene2pov  # noqa: E402
from reference_model import ReferenceScene  # noqa: E402

SECTIONS = ("camera", "render", "lights", "materials")


def documented_defaults():
    """{(section, key): [numbers]} from the tables of the four sections."""
    defaults, section = {}, None
    with open(os.path.join(REPO, "docs", "scene-format.md"), encoding="utf-8") as f:
        for line in f:
            if line.startswith("## "):
                section = line[3:].strip()
            row = re.match(r"\| `(\w+)` \| `([^`]*)` \|", line)
            if section in SECTIONS and row:
                numbers = [float(x) for x in re.findall(r"-?[\d.]+", row.group(2))]
                defaults[(section, row.group(1))] = numbers
    return defaults


class Recording(dict):
    """A scene object that notes every default asked of it."""

    def __init__(self, section, items, seen):
        super().__init__(items)
        self.section, self.seen = section, seen

    def get(self, key, default=None):
        if key not in self and default is not None and not isinstance(default, dict):
            self.seen.append((self.section, key, default))
        return super().get(key, default)


def minimal_scene(seen):
    return {
        "version": 1,
        "camera": Recording("camera", {"eye": [0, 0, 5], "look_at": [0, 0, 0]}, seen),
        "render": Recording("render", {}, seen),
        "lights": [Recording("lights", {"type": "point", "position": [0, 5, 0]}, seen)],
        "materials": {"m": Recording("materials", {}, seen)},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
    }


def numbers(value):
    if isinstance(value, bool):
        return None
    return [float(x) for x in value] if isinstance(value, list) else [float(value)]


class DocumentedDefaults(unittest.TestCase):
    def check(self, tool, run):
        documented = documented_defaults()
        self.assertGreaterEqual(len(documented), 15, "the tables of docs/scene-format.md were not found")
        seen = []
        run(minimal_scene(seen))
        self.assertGreaterEqual(len(seen), 8, f"{tool} read almost no defaults: did the recording miss them?")
        for section, key, default in seen:
            with self.subTest(tool=tool, key=f"{section}.{key}"):
                if numbers(default) is None:
                    continue
                self.assertIn((section, key), documented, f"{tool} assumes a default the docs do not give")
                self.assertEqual(numbers(default), documented[(section, key)])

    def test_exporter_defaults_are_the_documented_ones(self):
        self.check("scene2pov", lambda scene: scene2pov.scene_to_pov(scene))

    def test_reference_model_defaults_are_the_documented_ones(self):
        self.check("reference_model", ReferenceScene)


if __name__ == "__main__":
    unittest.main()
