#!/usr/bin/python3
"""visual_nn with a denser survey: how the pixel match's far requests (issue 13, "requests off
by more than 5 m") change when the survey points stand closer together, on the test datasets
of a finished `wivi run`.

Takes RUN, the output directory of `wivi run` (its `survey/` and `test/DAY/` datasets, and the
scenario and scene copies the survey kept), writes into OUT a copy of the scene whose
`[survey]` areas named by `--rooms` have their `spacing_m` multiplied by `--scale`, surveys
the survey day again with it (`wivi survey`, the scenario's own settings, so that the
photos are taken at the moments a run's survey would take them, the people walking where
they would be), and matches every test request of RUN with `visual_nn`'s rule
(`visual_nn_rule.py`, whose figures for the run's own survey are the report's to the
centimetre: checked against RUN/results/DAY/metrics.json and printed beside it) against the
run's own survey and against the denser one. A far request is one more than 5 m off; one is
counted as outside the designed look-alike stretches unless it and its estimate lie in the
same one (`--designed`, as in `aliasing_midpoints.py`), and as taken from outside them when
the request itself lies in none. Needs Debian's python3 with numpy and Pillow; CI does not
run it.

Usage: tools/bench/visual_nn_spacing.py RUN OUT [--scale 0.5] [--rooms "Corridor A,..."]
       [--wivi PATH] [--designed X0:X1:Y ...] [--normalize none|median]

`--normalize median` matches as `aliasing_midpoints.py --normalize median` does (each query
photo's distances divided by their median over the survey points): not what `visual_nn`
does, so the check against the report holds only without it.
"""

import argparse
import json
import os
import re
import subprocess
import sys

import numpy as np

from visual_nn_rule import FAR_M, match, read, stretch


def fail(msg):
    sys.exit(f"visual_nn_spacing: {msg}")


def denser_scene(run, out, scale, rooms):
    survey = os.path.join(run, "survey")
    text = open(os.path.join(survey, "scene.toml")).read()
    start = text.find("[survey]")
    if start < 0:
        fail(f"{survey}/scene.toml: no [survey] table")
    n = 0

    def denser(m):
        nonlocal n
        body = m.group(0)
        room = re.search(r'room\s*=\s*"([^"]*)"', body)
        if rooms and (room is None or room.group(1) not in rooms):
            return body
        n += 1
        return re.sub(r"spacing_m\s*=\s*([0-9.]+)", lambda g: f"spacing_m = {float(g.group(1)) * scale:g}", body)

    dense = text[:start] + re.sub(r"\{[^{}]*spacing_m[^{}]*\}", denser, text[start:])
    if n == 0:
        fail(f"{survey}/scene.toml: no [survey] area with spacing_m matches --rooms")
    scene = os.path.join(out, "scene.toml")
    open(scene, "w").write(dense)
    sc = open(os.path.join(survey, "scenario.toml")).read()
    sc = re.sub(r"(?m)^scene\s*=.*$", 'scene = "scene.toml"', sc)
    path = os.path.join(out, "scenario.toml")
    open(path, "w").write(sc)
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--scale", type=float, default=0.5)
    ap.add_argument("--rooms", default="Corridor A,Corridor B,Corridor C")
    ap.add_argument("--wivi", default="target/release/wivi")
    ap.add_argument("--designed", nargs="*", default=["27:52:20.5", "44:54:9.5"])
    ap.add_argument("--normalize", choices=["none", "median"], default="none")
    a = ap.parse_args()
    if not (a.scale > 0):
        fail(f"--scale must be a positive number, is {a.scale}")
    for need in ["survey/manifest.json", "survey/scene.toml", "survey/scenario.toml", "test", "results"]:
        if not os.path.exists(os.path.join(a.run, need)):
            fail(f"{a.run}: no {need}; RUN must be the output directory of a finished `wivi run`")
    rooms = [r.strip() for r in a.rooms.split(",") if r.strip()]
    designed = [tuple(float(v) for v in s.split(":")) for s in a.designed]
    os.makedirs(a.out, exist_ok=True)
    scenario = denser_scene(a.run, a.out, a.scale, rooms)
    dense_dir = os.path.join(a.out, "survey")
    if not os.path.exists(os.path.join(dense_dir, "manifest.json")):
        subprocess.run([a.wivi, "survey", "--scenario", scenario, "--out", dense_dir, "--quiet"], check=True)

    surveys = {"the run's survey": read(os.path.join(a.run, "survey")), f"spacing x {a.scale:g}": read(dense_dir)}
    report = {"run": a.run, "scale": a.scale, "rooms": rooms, "normalize": a.normalize, "days": {}}
    test_root = os.path.join(a.run, "test")
    for day in sorted(os.listdir(test_root)):
        queries = read(os.path.join(test_root, day))
        metrics = json.load(open(os.path.join(a.run, "results", day, "metrics.json")))
        reported = metrics.get("methods", {}).get("visual_nn")
        report["days"][day] = {}
        for name, survey in surveys.items():
            est = match(survey, queries, a.normalize)
            err = np.hypot(*(est - queries[0]).T)
            far = [i for i in range(len(err)) if err[i] > FAR_M]
            at = [stretch(p, designed) for p in queries[0]]
            outside = [i for i in far if at[i] is None or at[i] != stretch(est[i], designed)]
            row = {
                "survey_points": len(survey[0]),
                "rmse_m": round(float(np.sqrt((err**2).mean())), 3),
                "within_2m": round(float((err <= 2.0).mean()), 4),
                "far": len(far),
                "far_outside_designed": len(outside),
                "far_truth_outside_designed": sum(1 for i in far if at[i] is None),
                "outside": [
                    {"truth": [round(float(v), 2) for v in queries[0][i]], "estimate": [round(float(v), 2) for v in est[i]]}
                    for i in outside
                ],
            }
            report["days"][day][name] = row
            check = ""
            if name == "the run's survey" and reported is not None and a.normalize == "none":
                check = f" (report: {reported['rmse_m']:.2f} m)"
            print(
                f"{day}, {name} ({row['survey_points']} points): visual_nn RMSE {row['rmse_m']:.2f} m{check}, "
                f"{100 * row['within_2m']:.0f} % within 2 m, {row['far']} of {len(err)} off by more than "
                f"{FAR_M:g} m, {row['far_outside_designed']} of them outside the designed stretches "
                f"({row['far_truth_outside_designed']} taken from outside them)"
            )
    path = os.path.join(a.out, "visual_nn_spacing.json")
    with open(path + ".tmp", "w") as f:
        json.dump(report, f, indent=1)
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main()
