#!/usr/bin/env python3
"""Plots benchmark results like the paper's Figs. 5, 7, 8 and 9.

Usage: plot_bench.py DIR   (reads DIR/runs.csv, writes DIR/<env>_{success,time,moves}.png)

Per environment and method (and MCR mode) against the number of objects k: success ratio, mean
time over all runs (failures counted at the time they stopped, the paper's convention), and mean
object moves over solved runs.
"""
import csv
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    out_dir = sys.argv[1]
    path = os.path.join(out_dir, "runs.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.stderr.write(f"{path}: {e.strerror}\n")
        return 2
    cells = defaultdict(list)
    methods = OrderedDict()
    envs = OrderedDict()
    for r in rows:
        # As the summary tables name a method: " [exact]" when its MCR queries were exact.
        method = r["method"] + (" [exact]" if r.get("mcr") == "exact" else "")
        cells[(r["env"], method, int(r["objects"]))].append(r)
        methods[method] = None
        envs[r["env"]] = None
    for env in envs:
        series = {}
        for m in methods:
            ks = sorted(k for (e, mm, k) in cells if e == env and mm == m)
            if not ks:
                continue
            succ, mean_t, moves = [], [], []
            for k in ks:
                runs = cells[(env, m, k)]
                solved = [r for r in runs if r["solved"] == "1"]
                succ.append(len(solved) / len(runs))
                mean_t.append(sum(float(r["time"]) for r in runs) / len(runs))
                moves.append(sum(int(r["moves"]) for r in solved) / len(solved) if solved else float("nan"))
            series[m] = (ks, succ, mean_t, moves)
        for key, idx, ylabel, log in (("success", 1, "success ratio", False),
                                      ("time", 2, "mean time (s), failures at their stop time", True),
                                      ("moves", 3, "mean object moves (solved runs)", False)):
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for m, s in series.items():
                ax.plot(s[0], s[idx], marker="o", label=m)
            ax.set_xlabel("objects k")
            ax.set_ylabel(ylabel)
            if log:
                ax.set_yscale("log")
            if key == "success":
                ax.set_ylim(-0.05, 1.05)
            ax.set_title(f"{env}: {ylabel}")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(os.path.join(out_dir, f"{env}_{key}.png"), dpi=110)
            plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
