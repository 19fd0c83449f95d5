#!/usr/bin/env python3
"""The README and docs/ as a reader meets them: every relative link resolves to
a file in the repository, and every `./build/raytrace` command the README shows
runs and exits 0 (outputs redirected to a temporary directory). The README's
first two commands (bootstrap, build, the test suite itself) are what brought
us here and are not rerun.

Usage: check_docs.py REPO RAYTRACE_BINARY
"""
import os
import re
import shlex
import subprocess
import sys
import tempfile
import unittest

REPO, RAYTRACE = sys.argv[1], sys.argv[2]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def documents():
    yield os.path.join(REPO, "README.md")
    for root, _, files in os.walk(os.path.join(REPO, "docs")):
        for name in sorted(files):
            if name.endswith(".md"):
                yield os.path.join(root, name)


def outside_code(text):
    """The text with fenced code blocks and inline code removed."""
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    return re.sub(r"`[^`\n]*`", "", text)


def readme_commands():
    text = open(os.path.join(REPO, "README.md"), encoding="utf-8").read()
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
            line = line.split(" #", 1)[0].strip()
            if line.startswith("./build/raytrace"):
                yield line


class Links(unittest.TestCase):
    def test_every_relative_link_resolves(self):
        broken = []
        for doc in documents():
            for target in LINK.findall(outside_code(open(doc, encoding="utf-8").read())):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                path = os.path.normpath(os.path.join(os.path.dirname(doc), target.split("#", 1)[0]))
                if not os.path.exists(path):
                    broken.append(f"{os.path.relpath(doc, REPO)}: {target}")
        self.assertEqual(broken, [])

    def test_the_documents_are_linked_from_the_readme(self):
        readme = open(os.path.join(REPO, "README.md"), encoding="utf-8").read()
        for doc in ["docs/cli.md", "docs/scene-format.md", "docs/methods.md", "docs/testing.md",
                    "docs/bench/README_SECTION.md", "docs/stability/README_SECTION.md"]:
            self.assertIn(f"]({doc})", readme)


class ReadmeCommands(unittest.TestCase):
    def test_every_raytrace_command_shown_runs(self):
        commands = list(readme_commands())
        self.assertGreaterEqual(len(commands), 5, "the README shows no command tour")
        with tempfile.TemporaryDirectory() as out:
            for command in commands:
                argv = shlex.split(command)
                argv[0] = RAYTRACE
                for i, arg in enumerate(argv[:-1]):
                    if arg in ("-o", "--output"):
                        argv[i + 1] = os.path.join(out, os.path.basename(argv[i + 1]))
                done = subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=300)
                self.assertEqual(done.returncode, 0, f"{command}: {done.stderr}")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
