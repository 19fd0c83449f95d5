"""Reads facts about a float image through oiiotool (OpenImageIO's CLI), so the
CLI tests check the renderer's output with a reader that is not the renderer's."""

import os
import re
import subprocess
import tempfile


def _oiiotool(*args):
    done = subprocess.run(["oiiotool", *args], capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        raise RuntimeError(f"oiiotool {' '.join(args)} failed: {done.stderr.strip()}")
    return done.stdout


def _per_channel(text, label):
    match = re.search(rf"Stats {label}: ([^\n(]*)", text)
    if not match:
        raise RuntimeError(f"oiiotool --printstats printed no '{label}' line:\n{text}")
    return [float(v) for v in match.group(1).split()]


def stats(path):
    """Size and per-channel NaN/Inf counts of the image at path."""
    text = _oiiotool(path, "--printstats")
    size = re.search(r"(\d+)\s*x\s*(\d+),\s*(\d+) channel", text)
    return {
        "width": int(size.group(1)),
        "height": int(size.group(2)),
        "channels": int(size.group(3)),
        "nan": [int(v) for v in _per_channel(text, "NanCount")],
        "inf": [int(v) for v in _per_channel(text, "InfCount")],
        "min": _per_channel(text, "Min"),
        "max": _per_channel(text, "Max"),
    }


def pixel(path, x, y):
    """The channel values of pixel (x, y), top row first, at full float precision."""
    with tempfile.TemporaryDirectory() as scratch:
        one = os.path.join(scratch, "pixel.exr")
        _oiiotool(path, "--cut", f"1x1+{x}+{y}", "-o", one)
        text = _oiiotool("--dumpdata", one)
    match = re.search(r"Pixel \(0, 0\):([^\n]*)", text)
    return [float(v) for v in match.group(1).split()]


def pixel_sha1(path):
    """SHA-1 of the pixel values only, so files that differ in metadata (the
    EXR DateTime) still compare equal when their pixels are bit-identical."""
    text = _oiiotool("--info", "-v", "--hash", path)
    return re.search(r"SHA-1: ([0-9A-F]+)", text).group(1)
