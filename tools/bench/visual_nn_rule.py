"""visual_nn's rule in numpy, for the tools of tools/bench: the photos of a wivi dataset as
8 x 8 block means per channel by area averaging (what `AreaResampler` does, so that the
figures are the report's to the centimetre), and the nearest photo ring by summed squared
differences to the survey photo of the nearest heading
(`localizer/src/methods/visual_nn.rs`). Needs numpy and Pillow."""

import json
import math
import os
import sys

import numpy as np
from PIL import Image

BLOCKS = 8
FAR_M = 5.0


def area_weights(side, blocks):
    """(blocks, side): the share of each pixel in each block, rows summing to 1."""
    w = np.zeros((blocks, side))
    size = side / blocks
    for b in range(blocks):
        for p in range(side):
            w[b, p] = max(0.0, min(p + 1, (b + 1) * size) - max(p, b * size)) / size
    return w


def read(d):
    """Positions (survey: the cells' designed positions; queries: the recorded poses),
    photo headings and block thumbnails (records, photos, blocks, blocks, 3) of dataset d."""
    manifest = json.load(open(os.path.join(d, "manifest.json")))
    records = json.load(open(os.path.join(d, "records.json")))
    side = manifest["image"]["width"]
    w = area_weights(side, BLOCKS)
    cells = manifest.get("cells") or []
    pos, yaw, thumbs = [], [], []
    for r in records:
        if r["image_file"] is None:
            sys.exit(f"{d}/records.json: record {r['id']} has no photos")
        a = np.asarray(Image.open(os.path.join(d, r["image_file"])).convert("RGB"), dtype=np.float64) / 255
        n = len(r["photo_yaw_rad"])
        photos = a.reshape(side, n, side, 3).transpose(1, 0, 2, 3)
        thumbs.append(np.einsum("ip,spqc,jq->sijc", w, photos, w))
        if manifest["kind"] == "survey" and r.get("cell") is not None:
            c = cells[r["cell"]]
            pos.append((c["x_m"], c["y_m"]))
        else:
            pos.append((r["pose"]["x_m"], r["pose"]["y_m"]))
        yaw.append(np.asarray(r["photo_yaw_rad"]))
    return np.asarray(pos), yaw, thumbs


def match(survey, queries, normalize="none", photos=None):
    """visual_nn's estimate for every query: the position of the nearest photo ring (with
    `normalize == "median"`, each query photo's distances divided by their median over the
    survey points before they are summed; `photos`, the indices of the query photos to use,
    all when None)."""
    sp, sy, st = survey
    out = []
    for qy, qt in zip(queries[1], queries[2]):
        use = range(len(qy)) if photos is None else photos
        per = np.zeros((len(use), len(sp)))
        for i, (y, t) in enumerate(zip(sy, st)):
            for n, k in enumerate(use):
                h = qy[k]
                j = int(np.argmin(np.abs((y - h + math.pi) % (2 * math.pi) - math.pi)))
                per[n, i] = float(((qt[k] - t[j]) ** 2).sum())
        if normalize == "median":
            per /= np.median(per, axis=1, keepdims=True)
        out.append(sp[int(np.argmin(per.sum(axis=0)))])
    return np.asarray(out)


def stretch(p, designed):
    """The index of the designed look-alike stretch (x0, x1, y: x from x0 to x1 m along y,
    within 1.6 m) that position p lies in, or None."""
    for i, (x0, x1, y) in enumerate(designed):
        if abs(p[1] - y) < 1.6 and x0 <= p[0] <= x1:
            return i
    return None
