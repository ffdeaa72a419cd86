#!/usr/bin/python3
"""visual_nn from between the survey points: how often the pixel match sends a request more
than 5 m away, and which of a request's photos do it (issue 13's "requests off by more than
5 m", measured on the survey's own day instead of a test day).

Records two surveys of SCENARIO's survey day with `wivi survey` into OUT: `ring` (the
scenario's survey points, 100 photos each) and `mid` (4 photos, a quarter turn apart, at
points moved half a spacing along each survey area: every area's `margin_m` plus half its
`spacing_m`). Each `mid` point's photos are matched as `visual_nn` matches a request
(`visual_nn_rule.py`: 8 x 8 block means per channel, summed squared differences to the ring
photo of the nearest heading, the nearest ring in total) with all four photos, with the two
that face along the first survey heading and its opposite (along the corridors of the
default building), and with the two across. Needs Debian's python3 with numpy and Pillow
(python3-numpy, python3-pil); CI does not run it.

Usage: tools/bench/aliasing_midpoints.py SCENARIO OUT [--wivi PATH] [--designed X0:X1:Y ...]
       [--normalize none|median]

`--normalize median` divides each request photo's distances to the survey points by their
median over the survey points before summing over the photos, so that a photo whose
thumbnail differs from every survey point's by a lot (a wall a metre away, which changes
fast as the robot moves) weighs no more than one that tells places apart more gently (a view
along a corridor): a baseline that trusts some photos more, without naming which.

A `--designed` stretch (x from X0 to X1 m along y = Y, within 1.6 m) is a look-alike stretch
designed on purpose: a request in one matched to a point in the same one is not counted as
outside (default: the default building's, 27:52:20.5 and 44:54:9.5).
"""

import argparse
import os
import re
import subprocess
import sys
import tomllib

import numpy as np

from visual_nn_rule import FAR_M, match, read, stretch


def fail(msg):
    sys.exit(f"aliasing_midpoints: {msg}")


def copies(scenario, out):
    """Writes the two scenario copies (and the moved scene) into `out`; their paths."""
    with open(scenario, "rb") as f:
        sc = tomllib.load(f)
    scene = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(scenario)), sc["scene"]))
    text = open(scenario).read()
    scene_text = open(scene).read()
    areas = re.compile(r"\{([^{}]*spacing_m\s*=\s*([0-9.]+)[^{}]*)\}")
    moved, n = [], 0

    def shift(m):
        nonlocal n
        body, spacing = m.group(1), float(m.group(2))
        if not re.search(r"margin_m\s*=", body):
            body += f", margin_m = {0.5 + spacing / 2}"
        else:
            body = re.sub(
                r"margin_m\s*=\s*([0-9.]+)",
                lambda g: f"margin_m = {float(g.group(1)) + spacing / 2}",
                body,
            )
        n += 1
        return "{" + body + "}"

    start = scene_text.find("[survey]")
    if start < 0:
        fail(f"{scene}: no [survey] table to move the points of")
    moved = scene_text[:start] + areas.sub(shift, scene_text[start:])
    if n == 0:
        fail(f"{scene}: [survey].areas has no inline {{ room, spacing_m, margin_m }} table")
    mid_scene = os.path.join(out, "mid-scene.toml")
    open(mid_scene, "w").write(moved)
    paths = {}
    for kind, scene_path, photos in [("ring", scene, 100), ("mid", mid_scene, 4)]:
        t = re.sub(r'(?m)^scene\s*=.*$', f'scene = "{scene_path}"', text)
        t = re.sub(r"(?m)^scans_per_point\s*=.*$", "scans_per_point = 5", t)
        t = re.sub(r"(?m)^photos_per_point\s*=.*$", f"photos_per_point = {photos}", t)
        p = os.path.join(out, f"{kind}.toml")
        open(p, "w").write(t)
        paths[kind] = p
    return paths


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--wivi", default="target/release/wivi")
    ap.add_argument("--designed", nargs="*", default=["27:52:20.5", "44:54:9.5"])
    ap.add_argument("--normalize", choices=["none", "median"], default="none")
    a = ap.parse_args()
    designed = [tuple(float(v) for v in s.split(":")) for s in a.designed]
    os.makedirs(a.out, exist_ok=True)
    paths = copies(a.scenario, a.out)
    for kind, p in paths.items():
        d = os.path.join(a.out, kind)
        if not os.path.exists(os.path.join(d, "manifest.json")):
            subprocess.run([a.wivi, "survey", "--scenario", p, "--out", d, "--quiet"], check=True)
    ring = read(os.path.join(a.out, "ring"))
    mid = read(os.path.join(a.out, "mid"))
    mp = mid[0]
    for name, photos in [("all four photos", [0, 1, 2, 3]), ("along (0 and 180 deg)", [0, 2]), ("across (90 and 270 deg)", [1, 3])]:
        est = match(ring, mid, a.normalize, photos)
        far = [i for i in range(len(mp)) if np.hypot(*(est[i] - mp[i])) > FAR_M]
        outside = [
            f"({mp[i][0]:.1f}, {mp[i][1]:.1f}) -> ({est[i][0]:.1f}, {est[i][1]:.1f})"
            for i in far
            if stretch(mp[i], designed) is None or stretch(mp[i], designed) != stretch(est[i], designed)
        ]
        print(f"{name}: {len(mp)} requests, {len(far)} off by more than {FAR_M:g} m, {len(outside)} of them outside the designed stretches")
        if name.startswith("all"):
            for o in outside:
                print("   ", o)


if __name__ == "__main__":
    main()
