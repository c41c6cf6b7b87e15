#!/usr/bin/env python3
"""Writes the seed corpora of the image fuzz targets (fuzz/README.md) from a rendered scene.

Usage: /usr/bin/python3 fuzz/make_image_seeds.py RENDER_DIR
where RENDER_DIR holds left.png and right.png from `stereoguide sim render --scene
scenes/default_stairs.yaml --out RENDER_DIR` (a stair and a red ball). Seeds are small (the
fuzzers mutate bytes, and a megapixel decode per run would leave them a few runs a second): the
pair scaled to 160x120 and 96x72, as PNG and JPEG, each input `4-byte little-endian length of the
left image, left bytes, right bytes`."""
import pathlib
import struct
import sys

import cv2

render = pathlib.Path(sys.argv[1])
here = pathlib.Path(__file__).resolve().parent
left = cv2.imread(str(render / "left.png"))
right = cv2.imread(str(render / "right.png"))
for target in ("fuzz_stairs_image", "fuzz_ball_frames"):
    out = here / "corpus" / target
    out.mkdir(parents=True, exist_ok=True)
    for width, height in ((160, 120), (96, 72)):
        pair = [cv2.resize(img, (width, height), interpolation=cv2.INTER_AREA) for img in (left, right)]
        for ext, params in ((".png", [cv2.IMWRITE_PNG_COMPRESSION, 9]), (".jpg", [cv2.IMWRITE_JPEG_QUALITY, 80])):
            l, r = (cv2.imencode(ext, img, params)[1].tobytes() for img in pair)
            name = f"seed-default-scene-{width}x{height}{ext.replace('.', '-')}"
            (out / name).write_bytes(struct.pack("<I", len(l)) + l + r)
