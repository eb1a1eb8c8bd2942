#!/usr/bin/env python3
"""A headless-Chromium screenshot is a real page: a PNG of the expected size with more
than 20 sampled colours (a blank or failed render has one or two). No dependencies
beyond the standard library (the PNG row filters are undone here).
Usage: screenshot_check.py SHOT.png WIDTH HEIGHT"""
import struct, sys, zlib
want_w, want_h = int(sys.argv[2]), int(sys.argv[3])
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, width, height, ctype = 8, b"", 0, 0, 0
while pos < len(data):
    length, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + length]
    if kind == b"IHDR":
        width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
        assert depth == 8, f"bit depth {depth}"
    elif kind == b"IDAT":
        idat += body
    pos += 12 + length
channels = {2: 3, 6: 4, 0: 1, 4: 2}[ctype]
raw = zlib.decompress(idat)
stride = width * channels
colours = set()
prev = bytearray(stride)
for y in range(height):                      # undo the PNG row filters
    f = raw[y * (stride + 1)]
    row = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = row[i - channels] if i >= channels else 0
        b = prev[i]
        c = prev[i - channels] if i >= channels else 0
        if f == 1: row[i] = (row[i] + a) & 255
        elif f == 2: row[i] = (row[i] + b) & 255
        elif f == 3: row[i] = (row[i] + ((a + b) >> 1)) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            row[i] = (row[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    if y % 7 == 0:
        for x in range(0, stride, channels * 3):
            colours.add(bytes(row[x:x + 3]))
    prev = row
print(f"screenshot {width}x{height}, {len(colours)} sampled colours")
assert width == want_w and height == want_h, f"size {width}x{height}"
assert len(colours) > 20, f"only {len(colours)} colours: blank page?"
