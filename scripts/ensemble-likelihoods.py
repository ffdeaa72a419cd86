#!/usr/bin/python3
"""What an ensemble of independently trained models would give, from their `wivi test` outputs.

Usage: scripts/ensemble-likelihoods.py RUNS_1 RUNS_2 [RUNS_3 ...]

Each RUNS_i is a directory holding one `wivi test --model M_i --data DAY --out RUNS_i/DAY`
output per query day (the same day names under every RUNS_i: `likelihoods.json` and
`estimates.json` of the same queries). For every day the script takes each model's
`p_w`, `p_v` and `p_wv` per query, averages them over the models (the arithmetic mean of
the likelihoods: Lakshminarayanan et al., "Simple and scalable predictive uncertainty
estimation using deep ensembles", NeurIPS 2017), and scores `visual` (argmax of p_v),
`first_layer` (argmax of p_wv) and `double_layer` (argmax of the element-wise median of
normalized p_w ⊙ p_v ⊙ p_wv, p_w and p_v: localizer/src/fusion) by RMSE against the truth.
It prints, per group of days (a day's name up to `-seed`), the mean RMSE of each model alone
and of the ensembles: f_v averaged (f_w and f_wv of the first model), f_v and f_wv averaged,
all three averaged. Before that it checks that its double layer picks the cell wivi's did
for every query of every model, and stops if not.

Needs numpy (Debian's /usr/bin/python3 has it: python3-numpy).
"""

import json
import math
import os
import statistics
import sys

import numpy as np


def load(runs, day):
    base = os.path.join(runs, day)
    out = []
    for name in ("likelihoods.json", "estimates.json"):
        path = os.path.join(base, name)
        try:
            with open(path) as f:
                out.append(json.load(f))
        except (OSError, ValueError) as e:
            sys.exit(f"{path}: cannot be read as a `wivi test` output ({e})")
    return tuple(out)


def double_layer(p_w, p_v, p_wv):
    m = p_w * p_v * p_wv
    m = m / m.sum(axis=1, keepdims=True)
    return np.median(np.stack([m, p_w, p_v]), axis=0)


def main(argv):
    runs = argv[1:]
    if len(runs) < 2:
        sys.exit(__doc__.split("\n\n")[1])
    for r in runs:
        if not os.path.isdir(r):
            sys.exit(f"{r}: is not a directory (one `wivi test` output per day is expected in it)")
    days = sorted(set.intersection(*(set(os.listdir(r)) for r in runs)))
    days = [d for d in days if all(os.path.isfile(os.path.join(r, d, "likelihoods.json")) for r in runs)]
    if not days:
        sys.exit("no day has a likelihoods.json under every one of " + ", ".join(runs))
    scores = {}
    for day in days:
        group = day.split("-seed")[0]
        outs = [load(r, day) for r in runs]
        lik0, est0 = outs[0]
        cells = np.array([[c["x_m"], c["y_m"]] for c in lik0["cells"]])
        truth = np.array([est0["truth"]["x_m"], est0["truth"]["y_m"]]).T

        def rmse(p):
            e = cells[p.argmax(axis=1)] - truth
            return math.sqrt((e ** 2).sum(axis=1).mean())

        vec = [
            {v: np.array([q[v] for q in lik["queries"]]) for v in ("p_w", "p_v", "p_wv")}
            for lik, _ in outs
        ]
        for i, ((_, est), p) in enumerate(zip(outs, vec)):
            final = double_layer(p["p_w"], p["p_v"], p["p_wv"])
            ours = final.argmax(axis=1)
            theirs = est.get("methods", {}).get("double_layer", {}).get("cell")
            if theirs is None:
                sys.exit(f"{runs[i]}/{day}/estimates.json: has no double_layer estimates "
                         "(run `wivi test` with --methods visual,first_layer,double_layer)")
            if list(ours) != theirs:
                sys.exit(f"{runs[i]}/{day}: this script's double layer differs from wivi's")
            name = os.path.basename(os.path.normpath(runs[i]))
            for method, q in (("visual", p["p_v"]), ("first_layer", p["p_wv"]),
                              ("double_layer", final)):
                scores.setdefault((group, name, method), []).append(rmse(q))
        mean = {v: sum(p[v] for p in vec) / len(vec) for v in ("p_w", "p_v", "p_wv")}
        first = vec[0]
        for name, method, q in (
            ("ensemble", "visual", mean["p_v"]),
            ("ensemble", "first_layer", mean["p_wv"]),
            ("ensemble f_v", "double_layer", double_layer(first["p_w"], mean["p_v"], first["p_wv"])),
            ("ensemble f_v, f_wv", "double_layer", double_layer(first["p_w"], mean["p_v"], mean["p_wv"])),
            ("ensemble all", "double_layer", double_layer(mean["p_w"], mean["p_v"], mean["p_wv"])),
        ):
            scores.setdefault((group, name, method), []).append(rmse(q))
    print(f"{len(days)} days, {len(runs)} models; mean RMSE in metres over the days of each group")
    for (group, name, method), v in sorted(scores.items()):
        print(f"{group:28s} {name:22s} {method:13s} {statistics.mean(v):6.2f} (n = {len(v)})")


if __name__ == "__main__":
    main(sys.argv)
