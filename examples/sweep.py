#!/usr/bin/env python3
"""A small sweep from Python: methods x object counts in one benchmark environment, each cell
run on the same instances, plotted as success ratio and median time of the solved runs.

    PYTHONPATH=build/python python3 examples/sweep.py                 # tabletop, k = 2, 4, 6
    PYTHONPATH=build/python python3 examples/sweep.py --env planar --objects 2,4,8,12

The first run in an arm environment builds its roadmap and labels (about a minute on 2 cores),
which the disk cache keeps for the next. Writes sweep.png (or --out) and prints one line per cell.
"""
import argparse
import statistics

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt

import rearrange


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="tabletop", choices=rearrange.environments())
    parser.add_argument("--methods", default="fmrs,birrt-pp,birrt-fmrs",
                        help="comma-separated, from: " + ", ".join(rearrange.methods()))
    parser.add_argument("--objects", default="2,4,6", help="comma-separated object counts")
    parser.add_argument("--runs", type=int, default=3, help="instances per object count")
    parser.add_argument("--time-limit", type=float, default=5.0, help="seconds per run")
    parser.add_argument("--out", default="sweep.png")
    args = parser.parse_args()
    methods = args.methods.split(",")
    counts = [int(k) for k in args.objects.split(",")]

    runs = rearrange.benchmark(args.env, methods=methods, objects=counts, runs=args.runs,
                               time_limit=args.time_limit, improve=0)

    figure, (success, seconds) = plt.subplots(1, 2, figsize=(10, 4))
    for method in methods:
        ratios, medians = [], []
        for k in counts:
            cell = [r for r in runs if r["method"] == method and r["objects"] == k]
            solved = [r["seconds"] for r in cell if r["solved"]]
            ratios.append(len(solved) / len(cell))
            medians.append(statistics.median(solved) if solved else float("nan"))
            print(f"{args.env} {method} k={k}: {len(solved)}/{len(cell)} solved"
                  + (f", median {medians[-1]:.3f} s" if solved else ""))
        success.plot(counts, ratios, marker="o", label=method)
        seconds.plot(counts, medians, marker="o", label=method)
    for axes in (success, seconds):
        axes.set_xticks(counts)
    success.set(xlabel="objects", ylabel="success ratio", ylim=(-0.05, 1.05),
                title=f"{args.env}: solved within {args.time_limit:g} s")
    seconds.set(xlabel="objects", ylabel="median seconds (solved runs)",
                title=f"{args.runs} instances per object count")
    success.legend()
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
