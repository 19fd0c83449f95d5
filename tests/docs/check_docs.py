#!/usr/bin/env python3
"""The README and docs/ as a reader meets them: every relative link resolves to
a file in the repository, and every `./build/raytrace` command the README shows
runs and exits 0 (outputs redirected to a temporary directory). The README's
first two commands (bootstrap, build, the test suite itself) are what brought
us here and are not rerun. docs/cli.md's option table lists exactly the
options `raytrace render --help` does; every message the docs quote
(`error: ...`, `note: ...`) is printed word for word by a run here; and every
```sh block of docs/cli.md runs as pasted (the Slurm ones in farm.slurm_array_job).
The README's headline figures are what tools/bench/headline.py reads from the
tables they link, and every benchmark page is stamped with the kernel in the tree.

Usage: check_docs.py REPO RAYTRACE_BINARY
"""
import os
import re
import resource
import shlex
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "faults"))
from render_process import catches, wait_until_rendering  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "bench"))
import headline  # noqa: E402
import readme_section  # noqa: E402
from raytrace_cli import Raytrace  # noqa: E402

REPO, RAYTRACE = sys.argv[1], sys.argv[2]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def read_text(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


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
    text = read_text(os.path.join(REPO, "README.md"))
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
            line = line.split(" #", 1)[0].strip()
            if line.startswith("./build/raytrace"):
                yield line


class Links(unittest.TestCase):
    def test_every_relative_link_resolves(self):
        broken = []
        for doc in documents():
            for target in LINK.findall(outside_code(read_text(doc))):
                if re.match(r"[a-z]+:", target) or target.startswith("#"):
                    continue
                path = os.path.normpath(os.path.join(os.path.dirname(doc), target.split("#", 1)[0]))
                if not os.path.exists(path):
                    broken.append(f"{os.path.relpath(doc, REPO)}: {target}")
        self.assertEqual(broken, [])

    def test_the_documents_are_linked_from_the_readme(self):
        readme = read_text(os.path.join(REPO, "README.md"))
        for doc in ["docs/cli.md", "docs/scene-format.md", "docs/methods.md", "docs/testing.md",
                    "docs/bench/summary.md", "docs/stability/failure_points.md"]:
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
                self.assertEqual(done.returncode, 0, f"{command} (as {argv}): {done.stdout}\n{done.stderr}")


# --- the README's headline figures against their tables --------------------

class HeadlineFigures(unittest.TestCase):
    maxDiff = None  # the whole block, so that the message shows which figure moved
    def test_the_readme_quotes_its_tables(self):
        readme = read_text(os.path.join(REPO, "README.md"))
        quoted = headline.current_block(readme)
        self.assertIsNotNone(quoted, "README.md lost the markers of its headline figures")
        expected = headline.block(REPO, readme_section.default_methods(Raytrace(RAYTRACE)))
        self.assertEqual(quoted, expected, "README.md's headline figures differ from their tables: "
                                           "tools/bench/readme_section.py --readme README.md rewrites them")

    def test_the_headline_figures_speak_as_facts(self):
        readme = read_text(os.path.join(REPO, "README.md"))
        section = readme.split("\n## Headline figures\n", 1)[1].split("\n## ", 1)[0]
        for word in ("before", "now", "instead of", "no longer"):
            self.assertIsNone(re.search(rf"\b{word}\b", section, flags=re.I), f"changelog voice: {word!r}")

    def test_the_benchmark_pages_measured_the_kernel_in_the_tree(self):
        stale = headline.stale_pages(REPO)
        tree = headline.report.kernel_digest(REPO)
        self.assertEqual(stale, [], f"docs/bench pages not stamped with the kernel in the tree ({tree}; None: no "
                                    "stamp): tools/bench/run_all.sh measures them again")


class CrossoverFigure(unittest.TestCase):
    """docs/cli.md's --accel row quotes the switch the binary makes and the crossover scaling.md measured."""

    def test_the_accel_row_quotes_the_binary_and_the_scaling_table(self):
        row = next(line for line in read_text(os.path.join(REPO, "docs", "cli.md")).splitlines()
                   if line.startswith("| `--accel"))
        help_text = subprocess.run([RAYTRACE, "render", "--help"], capture_output=True, text=True).stdout
        switch = re.search(r"BVH from (\d+) primitives", help_text).group(1)
        self.assertIn(f"from {switch} primitives up", row)
        scaling = read_text(os.path.join(REPO, "docs", "bench", "scaling.md"))
        measured = re.search(r"^spheres: bvh becomes faster than none .*?about (\d+)", scaling, flags=re.M)
        self.assertIsNotNone(measured, "docs/bench/scaling.md states no sphere crossover")
        self.assertIn(f"about {measured.group(1)} spheres", row)


# --- docs/cli.md's option table against the CLI's own options -------------

def help_options(command):
    """The long (else short) name of every option `raytrace COMMAND --help` lists."""
    text = subprocess.run([RAYTRACE, command, "--help"], capture_output=True, text=True, timeout=60).stdout
    names = set()
    for line in text.splitlines():
        match = re.match(r"\s+((?:-\w,)?--?[\w-]+)", line)
        if match:
            names.update(match.group(1).split(","))
    return names - {"-h", "--help"}


def table_options(doc, heading):
    """The options named in the first column of the table under `## heading`."""
    text = read_text(os.path.join(REPO, doc))
    section = text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]
    names = set()
    for row in re.findall(r"^\| (.*?) \|", section, flags=re.M):
        for code in re.findall(r"`([^`]*)`", row):
            names.update(re.findall(r"(?<![\w-])(--[\w-]+|-\w)(?![\w-])", code))
    return names


class OptionTable(unittest.TestCase):
    def test_the_render_table_lists_exactly_the_render_options(self):
        listed, real = table_options("docs/cli.md", "render"), help_options("render")
        self.assertEqual(sorted(real - listed), [], "options `raytrace render --help` has but docs/cli.md lacks")
        self.assertEqual(sorted(listed - real), [], "options docs/cli.md lists that raytrace render does not have")


# --- every message the docs quote, as the program prints it -----------------

# A placeholder in a quoted message: what the docs write in capitals (PATH,
# FILE, N, ...), "<what>" and "...".
PLACEHOLDER = re.compile(r"\\\.\\\.\\\.|<[a-z]+>|\b(?:[A-Z]+(?:\\\.[a-z]+)?|message)\b")
# Quotes a run here cannot produce, and the test that checks each word for word.
CHECKED_ELSEWHERE = {
    "error: out of memory": "cli_errors.endless_inputs (an address-space cap)",
    "error: out of memory: the address-space limit ...": "cli_errors.hostile_ulimit (renders under ulimit -v)",
    "error: interrupted again; stopped at once, no partial file left": "cli_errors.hostile_signals (a second SIGINT)",
    "error: internal error: ...": "none: no input may reach a bug (host/main.cpp's messageOf prefixes a BugError)",
    "error: interrupted; no image written, and the finished rows could not be kept: PATH: ...":
        "faults.continue (a stop under a file-size limit)",
    "note: --threads sets a CPU device's threads; NAME is a discrete GPU, so it is ignored":
        "none here: it needs a GPU (host/main.cpp prints it from the device's type)",
}


def quoted_messages():
    for doc in documents():
        text = re.sub(r"```.*?```", "", read_text(doc), flags=re.S)
        for quote in re.findall(r"`((?:error|warning|note): [^`]*)`", text):
            yield os.path.relpath(doc, REPO), " ".join(quote.split())


def pattern_of(quote):
    return re.compile(PLACEHOLDER.sub(lambda m: ".*" if m.group(0) == r"\.\.\." else ".+?", re.escape(quote)))


class QuotedMessages(unittest.TestCase):
    def run_raytrace(self, args, cwd, env=None, preexec_fn=None):
        done = subprocess.run([RAYTRACE, *args], cwd=cwd, capture_output=True, text=True, timeout=300,
                              env=dict(os.environ, **(env or {})), preexec_fn=preexec_fn)
        return done.stderr

    def messages(self, out):
        """stderr of runs that provoke every message the docs quote."""
        scene = os.path.join(REPO, "scenes", "shadow.json")
        with open(os.path.join(out, "scene.json"), "w", encoding="utf-8") as f:
            f.write('{"version": 1, "render": {"widht": 64},\n'
                    ' "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40}}\n')
        small = ["--width", "160", "--height", "90", "--quiet"]

        def file_limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (192 << 10, 192 << 10))
        # A PNG above the limit (the 1080p showcase: 370 KiB) from device memory
        # below it (tiles of one row: 136 KiB), which a driver that keeps its
        # memory in a file needs within the limit too (tests/faults/test_write_faults.py).
        over_limit = ["--width", "1920", "--height", "1080", "--tile-pixels", "16", "--quiet"]
        showcase = os.path.join(REPO, "scenes", "showcase.json")

        texts = [
            self.run_raytrace(["validate", "scene.json"], out),
            self.run_raytrace(["render", scene, "-o", "x.png"], out, env={"SOURCE_DATE_EPOCH": "soon"}),
            self.run_raytrace(["render", showcase, "-o", "out.png", *over_limit], out, preexec_fn=file_limit),
            self.run_raytrace(["render", showcase, "-o", "y.png", *over_limit], out, preexec_fn=file_limit),
            self.run_raytrace(["render", scene, "-o", "v.png", *small], out,
                              env={"RAYTRACE_VALIDATION": "1",
                                   "VK_LAYER_ENABLES": "VK_VALIDATION_FEATURE_ENABLE_BEST_PRACTICES_EXT"}),
        ]
        # Interrupted: a render stopped at its first tile, once its handler is
        # in place (loading the libraries can take a while on a fresh machine),
        # and a long one stopped once it is under way, which keeps its finished
        # rows; continued with other options, and where nothing is kept.
        knot = [os.path.join(REPO, "scenes", "mesh_knot.json"), "--quiet", "--tile-pixels", "65536"]
        first = subprocess.Popen([RAYTRACE, "render", *knot, "-o", "i.png", "--width", "1920", "--height", "1080"],
                                 cwd=out, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        while not catches(first.pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        first.send_signal(signal.SIGINT)
        texts.append(first.communicate(timeout=300)[1])
        long_render = [*knot, "--width", "4096", "--height", "4096"]
        later = subprocess.Popen([RAYTRACE, "render", *long_render, "--max-depth", "64", "-o", "k.png"], cwd=out,
                                 stderr=subprocess.PIPE, text=True)
        wait_until_rendering(later)
        time.sleep(2.0)  # some rows finished
        later.send_signal(signal.SIGINT)
        texts.append(later.communicate(timeout=300)[1])
        texts.append(self.run_raytrace(["render", *long_render, "--max-depth", "1", "-o", "k.png", "--continue"], out))
        texts.append(self.run_raytrace(["render", scene, "-o", "c.png", "--continue", *small[:-1]], out))
        # Bands that do not belong together.
        for band, more in (("b0.exr", ["--tile", "0/2"]), ("b1.exr", ["--tile", "1/2"]),
                           ("x.exr", ["--tile", "1/2", "--samples", "2"]), ("p.png", [])):
            self.run_raytrace(["render", scene, "-o", band, *small, *more], out)
        for bands in (["b0.exr", "x.exr"], ["b1.exr"], ["b0.exr", "b0.exr"], ["b0.exr", "p.png"]):
            texts.append(self.run_raytrace(["stitch", *bands, "-o", "s.png"], out))
        return "\n".join(texts)

    def test_every_quoted_message_is_printed_word_for_word(self):
        quotes = list(quoted_messages())
        self.assertGreaterEqual(len(quotes), 8, "the docs quote fewer messages than they did")
        with tempfile.TemporaryDirectory() as out:
            printed = [" ".join(line.split()) for line in self.messages(out).splitlines()]
        for doc, quote in quotes:
            if quote in CHECKED_ELSEWHERE:
                continue
            with self.subTest(doc=doc, quote=quote):
                pattern = pattern_of(quote)
                self.assertTrue(any(pattern.match(line) for line in printed),
                                f"{doc} quotes `{quote}`, which no run printed:\n" + "\n".join(printed))


# --- every command block of docs/cli.md, as pasted -----------------------

def sh_blocks(doc):
    """(heading, block) of every ```sh block, under the nearest ### or ## heading."""
    heading, blocks = "", []
    text = read_text(os.path.join(REPO, doc))
    for part in re.split(r"(```sh\n.*?```)", text, flags=re.S):
        if part.startswith("```sh\n"):
            blocks.append((heading, part[len("```sh\n"):-3]))
        else:
            headings = re.findall(r"^#{2,3} (.+)$", part, flags=re.M)
            heading = headings[-1] if headings else heading
    return blocks


# Blocks run elsewhere, and by what.
RUN_ELSEWHERE = {"Slurm array job": "farm.slurm_array_job (tests/farm/slurm_test.sh takes them from docs/cli.md)"}
# The install block's build and test lines are what brought us here (as the
# README's first commands); its install line is run below.
ALREADY_DONE = ("cmake --preset release && cmake --build --preset release", "ctest --preset release")


def checkout_like_root(into):
    """A directory laid out like the repository root after the README's first
    command: scenes/ and build/ (the binary's own directory)."""
    os.symlink(os.path.join(REPO, "scenes"), os.path.join(into, "scenes"))
    os.symlink(os.path.dirname(os.path.abspath(RAYTRACE)), os.path.join(into, "build"))


class CliCommandBlocks(unittest.TestCase):
    def run_block(self, block, cwd, home, env=None):
        done = subprocess.run(["bash", "-e", "-c", block], cwd=cwd, capture_output=True, text=True, timeout=900,
                              env=dict(os.environ, HOME=home, **(env or {})))
        self.assertEqual(done.returncode, 0, f"{block}\n{done.stdout}\n{done.stderr}")

    def test_every_block_is_run(self):
        blocks = sh_blocks("docs/cli.md")
        self.assertGreaterEqual(len(blocks), 5)
        run_here = {"GNU parallel (one machine, or many with `--sshlogin`)", "Install"}
        for heading, _ in blocks:
            self.assertIn(heading, run_here | set(RUN_ELSEWHERE), f"nothing runs the block under {heading!r}")

    def test_gnu_parallel_recipe_stitches_the_whole_render(self):
        [block] = [b for h, b in sh_blocks("docs/cli.md") if h.startswith("GNU parallel")]
        fixed_date = {"SOURCE_DATE_EPOCH": "1700000000"}  # so that the whole render's bytes are fixed
        with tempfile.TemporaryDirectory() as root, tempfile.TemporaryDirectory() as home:
            checkout_like_root(root)
            self.run_block(block, root, home, fixed_date)
            width, height = (re.search(rf"\b{v}=(\d+)", block).group(1) for v in ("W", "H"))
            whole = subprocess.run([RAYTRACE, "render", "scenes/showcase.json", "-o", "whole.png", "--quiet",
                                    "--width", width, "--height", height], cwd=root, capture_output=True, text=True,
                                   env=dict(os.environ, **fixed_date))
            self.assertEqual(whole.returncode, 0, whole.stderr)
            with open(os.path.join(root, "whole.png"), "rb") as a, open(os.path.join(root, "showcase.png"), "rb") as b:
                self.assertTrue(a.read() == b.read(), "the stitched showcase.png is not the whole render's bytes")

    def test_install_block_installs_a_binary_that_runs(self):
        [block] = [b for h, b in sh_blocks("docs/cli.md") if h == "Install"]
        lines = [line for line in block.splitlines() if line.split(" #", 1)[0].strip()]
        rest = [line for line in lines if not line.startswith(ALREADY_DONE)]
        self.assertEqual(len(rest), len(lines) - len(ALREADY_DONE), "the install block changed")
        with tempfile.TemporaryDirectory() as root, tempfile.TemporaryDirectory() as home:
            checkout_like_root(root)
            self.run_block("\n".join(rest), root, home)
            installed = subprocess.run([os.path.join(home, ".local", "bin", "raytrace"), "--version"],
                                       capture_output=True, text=True)
            self.assertEqual(installed.returncode, 0, installed.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
