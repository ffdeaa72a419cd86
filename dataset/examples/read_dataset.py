#!/usr/bin/env python3
"""Reads a wivi dataset directory with numpy and Pillow only (dataset/DATASET.md).

    python3 read_dataset.py DATASET_DIR

Prints the manifest's summary and one line per record: its pose, the shape of its RSSI
matrix, how many readings were heard, and checksums of its readings and photos.
"""
import json
import sys
from pathlib import Path

import numpy as np
from PIL import Image


def read_dataset(directory):
    """Returns (manifest, records); each record is a dict with the entry of records.json plus
    `rssi` (scans × K int16, dBm or the not-heard value) and `photos` (S × H × W × 3 uint8,
    or None for a WiFi-only dataset)."""
    d = Path(directory)
    manifest = json.loads((d / "manifest.json").read_text())  # written last: its presence
    if manifest["schema_version"] != 1:                       # marks the dataset complete
        raise ValueError(f"unknown schema version {manifest['schema_version']}")
    k = len(manifest["aps"])
    records = []
    for entry in json.loads((d / "records.json").read_text()):
        # RSSI: little-endian int16, row-major, one row per scan, one column per AP.
        rssi = np.fromfile(d / entry["rssi_file"], dtype="<i2")
        if rssi.size != entry["scans"] * k:
            raise ValueError(f"{entry['rssi_file']}: {rssi.size} values, expected {entry['scans']} × {k}")
        rssi = rssi.reshape(entry["scans"], k)
        photos = None
        if entry["image_file"] is not None:
            # Photos side by side in one RGB PNG: S·W wide, H high.
            strip = np.asarray(Image.open(d / entry["image_file"]).convert("RGB"))
            w, h = manifest["image"]["width"], manifest["image"]["height"]
            s = len(entry["photo_yaw_rad"])
            if strip.shape != (h, s * w, 3):
                raise ValueError(f"{entry['image_file']}: shape {strip.shape}, expected {(h, s * w, 3)}")
            photos = strip.reshape(h, s, w, 3).transpose(1, 0, 2, 3)  # S × H × W × 3
        records.append({**entry, "rssi": rssi, "photos": photos})
    return manifest, records


def main():
    manifest, records = read_dataset(sys.argv[1])
    not_heard = manifest["not_heard"]
    print(f"kind {manifest['kind']} K {len(manifest['aps'])} cells {len(manifest['cells'])} "
          f"records {len(records)} not_heard {not_heard}")
    for r in records:
        heard = r["rssi"] != not_heard
        # The paper's preprocessing starts like this: an AP not heard gets the floor, −100 dBm.
        s = np.where(heard, r["rssi"], -100).astype(np.float64)
        p = r["pose"]
        line = (f"record {r['id']} cell {r['cell']} pose {p['x_m']:.3f} {p['y_m']:.3f} "
                f"{p['yaw_rad']:.3f} {p['t_s']:.3f} rssi {r['rssi'].shape[0]}x{r['rssi'].shape[1]} "
                f"heard {int(heard.sum())} sum_heard {int(r['rssi'][heard].astype(np.int64).sum())} "
                f"mean_floored {s.mean():.4f}")
        if r["photos"] is not None:
            ph = r["photos"]
            sums = " ".join(str(int(ph[i].astype(np.int64).sum())) for i in range(ph.shape[0]))
            line += f" photos {ph.shape[0]}x{ph.shape[1]}x{ph.shape[2]} first_rgb {' '.join(map(str, ph[0, 0, 0]))} photo_sums {sums}"
        print(line)


if __name__ == "__main__":
    main()
