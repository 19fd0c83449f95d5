"""Writing benchmark results: CSV for machines, markdown tables for the README, and the stamp of what measured them."""

import csv
import datetime
import hashlib
import os
import re
import subprocess

from raytrace_cli import REPO

# The folders whose files decide what the kernel computes and how fast: the GLSL
# and the host code that packs the scene for it. The one place that names them
# (tests/docs/check_docs.py compares the pages' digests through kernel_digest).
KERNEL_SOURCES = ["shaders", "host/pack"]
# How a page carries its stamp; check_docs.py reads the digest back with STAMP_DIGEST.
STAMP_PREFIX = "Stamp:"
STAMP_DIGEST = re.compile(r"kernel digest `([0-9a-f]+)`")


def write_csv(path, rows, columns):
    """rows: list of dicts; columns: the keys to write, in order."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)


def markdown_table(header, rows):
    """header: column titles; rows: lists of already formatted cells."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_text(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def noisy_machine_note(rounds, warmup):
    return (f"Medians of {rounds} A/B-interleaved rounds after {warmup} warm-up round(s); "
            "[min..max] in brackets. Absolute times depend on the machine and its load; the ratios "
            "measured in one run are what to compare.")


def kernel_digest(repo=REPO):
    """The first 12 hex digits of a SHA-256 over every file under KERNEL_SOURCES: its path, then its bytes."""
    digest = hashlib.sha256()
    for folder in KERNEL_SOURCES:
        for root, dirs, files in os.walk(os.path.join(repo, folder)):
            dirs.sort()
            for name in sorted(files):
                path = os.path.join(root, name)
                digest.update(os.path.relpath(path, repo).encode() + b"\0")
                with open(path, "rb") as f:
                    digest.update(f.read())
                digest.update(b"\0")
    return digest.hexdigest()[:12]


def commit(repo=REPO):
    """HEAD's short hash, '+changes' when the kernel's folders differ from it; 'unknown' outside git."""
    def git(*args):
        return subprocess.run(["git", "-C", repo, *args], capture_output=True, text=True)
    head = git("rev-parse", "--short", "HEAD")
    if head.returncode != 0:
        return "unknown"
    changed = git("status", "--porcelain", "--", *KERNEL_SOURCES).stdout.strip()
    return head.stdout.strip() + ("+changes" if changed else "")


def cpu_model():
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            models = re.findall(r"^model name\s*:\s*(.+)$", f.read(), flags=re.M)
    except OSError:
        models = []
    return f"{models[0] if models else 'unknown CPU'}, {os.cpu_count()} CPUs"


def stamp(raytrace, rounds, built=None, when=None):
    """The line every docs/bench page opens with: what measured it.

    raytrace: a raytrace_cli.Raytrace (its device and driver are its own
    report); rounds: the timed rounds per point; built: for pages that build
    old revisions, the revisions they built.
    """
    device, driver = raytrace.device_and_driver()
    when = when or datetime.datetime.now(datetime.timezone.utc)
    parts = [f"commit `{commit()}`",
             f"kernel digest `{kernel_digest()}` (" + ", ".join(f + "/" for f in KERNEL_SOURCES) + ")",
             f"device {device}", f"driver {driver}", f"CPU {cpu_model()}", when.strftime("%Y-%m-%d %H:%M UTC"),
             f"{rounds} round{'s' if rounds != 1 else ''}"]
    if built:
        parts.append("built " + ", ".join(built))
    return f"{STAMP_PREFIX} " + " · ".join(parts) + "\n"


def page_digest(text):
    """The kernel digest a page's stamp names, or None for a page without one."""
    for line in text.splitlines():
        if line.startswith(STAMP_PREFIX):
            match = STAMP_DIGEST.search(line)
            return match.group(1) if match else None
    return None


def write_page(path, text, raytrace, rounds, built=None):
    """Write a docs/bench page with its stamp under its first heading (on top when it has none)."""
    first, newline, rest = text.partition("\n")
    if first.startswith("#"):
        text = first + "\n\n" + stamp(raytrace, rounds, built) + "\n" + rest.lstrip("\n")
    else:
        text = stamp(raytrace, rounds, built) + "\n" + text
    write_text(path, text)
