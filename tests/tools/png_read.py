"""Minimal PNG reader for test images: 8-bit RGB or RGBA, non-interlaced (PNG spec, ISO/IEC 15948).

Standard library only, so the tests need no imaging package.
"""

import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS_BY_COLOUR_TYPE = {2: 3, 6: 4}


def paeth(a, b, c):
    """Paeth predictor, PNG spec section 9.4."""
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_png_rgb8(path):
    """(width, height, rows) with rows[j][i] = (r, g, b) 0..255, row 0 at the top."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != PNG_SIGNATURE:
        raise ValueError(f"{path}: not a PNG file")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    width, height, bit_depth, colour_type, _, _, interlace = header
    if bit_depth != 8 or colour_type not in CHANNELS_BY_COLOUR_TYPE or interlace != 0:
        raise ValueError(f"{path}: only 8-bit non-interlaced RGB/RGBA is supported, got "
                         f"depth {bit_depth}, colour type {colour_type}, interlace {interlace}")
    channels = CHANNELS_BY_COLOUR_TYPE[colour_type]
    stride = width * channels
    raw = zlib.decompress(b"".join(idat))
    rows, previous = [], bytearray(stride)
    for j in range(height):
        start = j * (stride + 1)
        filter_type = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        for k in range(stride):
            left = line[k - channels] if k >= channels else 0
            up = previous[k]
            up_left = previous[k - channels] if k >= channels else 0
            predictor = (0, left, up, (left + up) // 2, paeth(left, up, up_left))[filter_type]
            line[k] = (line[k] + predictor) & 0xFF
        rows.append([tuple(line[i * channels:i * channels + 3]) for i in range(width)])
        previous = line
    return width, height, rows
