#!/usr/bin/env python3
"""Refreshes the generated parts of README.md from the files they come from.

A block in README.md between
    <!-- BEGIN path/to/FILE.md -->
    <!-- END path/to/FILE.md -->
is replaced by that file (relative to the repository), its headings one level
deeper and its relative links rewritten to work from the repository root.
The sources are written by the tools (benchmarks, stability sweep, gallery)
or kept by hand in docs/; README.md itself is never edited between markers.

    python3 tools/update_readme.py
"""
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BLOCK = re.compile(r"(<!-- BEGIN (\S+) -->\n)(.*?)(<!-- END \2 -->)", re.S)
LINK = re.compile(r"(\]\()([^)#:\s][^):\s]*)(\))")


def embed(source):
    base = os.path.dirname(source)
    text = open(os.path.join(REPO, source)).read()
    out, fenced = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and line.startswith("#"):
            line = "#" + line
        if not fenced:
            line = LINK.sub(lambda m: m.group(1) + rebase(base, m.group(2)) + m.group(3), line)
        out.append(line)
    return "\n".join(out).rstrip() + "\n"


def rebase(base, target):
    if target.startswith("docs/") or target.startswith("/"):
        return target
    return os.path.normpath(os.path.join(base, target))


def main():
    path = os.path.join(REPO, "README.md")
    readme = open(path).read()
    refreshed = BLOCK.sub(lambda m: m.group(1) + embed(m.group(2)) + m.group(4), readme)
    if refreshed != readme:
        open(path, "w").write(refreshed)
    print("README.md: " + ("updated" if refreshed != readme else "up to date"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
