"""The benchmarks' own image comparison: 8-bit level differences and linear RMSE.

Kept apart from the project's accuracy tooling on purpose, so the benchmark
numbers do not depend on it. Needs Debian's python3-numpy and python3-pil;
linear images are read through `oiiotool` (converted to PFM, which is a
header plus raw floats).
"""

import os
import subprocess
import tempfile

import numpy as np
from PIL import Image, ImageDraw

# "Differs" means by more than one 8-bit level in some channel: one level is
# what two correct renderers may disagree by through float rounding alone.
LEVEL_TOLERANCE = 1


def read_rgb8(path):
    """H x W x 3 uint8 array of an 8-bit image."""
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def read_linear_rgb(path):
    """H x W x 3 float32 array of a float image (EXR), row 0 at the top."""
    with tempfile.TemporaryDirectory(prefix="bench_pfm_") as tmp:
        pfm = os.path.join(tmp, "image.pfm")
        subprocess.run(["oiiotool", path, "--ch", "R,G,B", "-d", "float", "-o", pfm], check=True,
                       capture_output=True)
        with open(pfm, "rb") as f:
            kind = f.readline().strip()
            width, height = (int(v) for v in f.readline().split())
            scale = float(f.readline())
            data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    if kind != b"PF":
        raise ValueError(f"{path}: oiiotool did not write an RGB PFM")
    # PFM stores rows bottom to top.
    return data.reshape(height, width, 3)[::-1].astype(np.float32)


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
    """Root mean square difference over all pixels and channels of two linear images."""
    a, b = read_linear_rgb(path_a).astype(np.float64), read_linear_rgb(path_b).astype(np.float64)
    if a.shape != b.shape:
        raise ValueError(f"{path_a} and {path_b} differ in size")
    return float(np.sqrt(np.mean((a - b) ** 2)))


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
