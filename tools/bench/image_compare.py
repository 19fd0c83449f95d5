"""The benchmarks' own image comparison: 8-bit level differences and linear RMSE.

Kept apart from the project's accuracy tooling on purpose, so the benchmark
numbers do not depend on it. Needs Debian's python3-numpy and python3-pil
for 8-bit images and `oiiotool` for float ones.
"""

import subprocess

import numpy as np
from PIL import Image, ImageDraw

# "Differs" means by more than one 8-bit level in some channel: one level is
# what two correct renderers may disagree by through float rounding alone.
LEVEL_TOLERANCE = 1


def read_rgb8(path):
    """H x W x 3 uint8 array of an 8-bit image."""
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def level_difference(path_a, path_b):
    """Compare two 8-bit images of the same size.

    Returns {"fraction_over_tolerance": share of pixels where some channel differs
    by more than LEVEL_TOLERANCE, "max_level_diff": the largest channel difference}.
    """
    a, b = read_rgb8(path_a).astype(np.int16), read_rgb8(path_b).astype(np.int16)
    if a.shape != b.shape:
        raise ValueError(f"{path_a} is {a.shape[1]}x{a.shape[0]}, {path_b} is {b.shape[1]}x{b.shape[0]}")
    diff = np.abs(a - b).max(axis=2)
    return {"fraction_over_tolerance": float((diff > LEVEL_TOLERANCE).mean()),
            "max_level_diff": int(diff.max())}


def linear_rmse(path_a, path_b):
    """Root mean square difference over all pixels and channels of two float images (EXR).

    oiiotool --diff computes it in float; it prints no figures when the images
    are identical ("PASS"), which is an RMSE of 0.
    """
    result = subprocess.run(["oiiotool", path_a, path_b, "--diff"], capture_output=True, text=True)
    for line in result.stdout.splitlines():
        if line.strip().startswith("RMS error ="):
            return float(line.split("=", 1)[1])
    if "PASS" in result.stdout:
        return 0.0
    raise RuntimeError(f"oiiotool --diff {path_a} {path_b}: {result.stdout.strip()} {result.stderr.strip()}")


def side_by_side(left, right, output, labels=("ours", "POV-Ray 3.7"), scale=0.5):
    """Write the two images next to each other, each scaled and labelled, as one PNG."""
    images = []
    for path in (left, right):
        with Image.open(path) as image:
            width, height = image.size
            images.append(image.convert("RGB").resize((max(1, int(width * scale)), max(1, int(height * scale))),
                                                      Image.LANCZOS))
    gap = 8
    mosaic = Image.new("RGB", (sum(i.width for i in images) + gap, max(i.height for i in images)), "white")
    x = 0
    draw = ImageDraw.Draw(mosaic)
    for image, label in zip(images, labels):
        mosaic.paste(image, (x, 0))
        draw.rectangle((x, 0, x + 8 + 7 * len(label), 16), fill="black")
        draw.text((x + 4, 3), label, fill="white")
        x += image.width + gap
    mosaic.save(output, optimize=True)
