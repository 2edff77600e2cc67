#!/usr/bin/env python3
"""The OMPL logs of `rearrange bench` load into Planner Arena's database.

Runs a small planar benchmark (2 values of k, 2 methods, 3 runs each), loads its OMPL logs with
OMPL's ompl_benchmark_statistics into SQLite, and checks that there is one experiment per k with
the object count as its `objects` column, each holding the runs of both methods.
Exits 77 (ctest: skipped) when ompl_benchmark_statistics is not installed (Debian: ompl-demos).
Usage: ompl_statistics_test.py REARRANGE_CLI
"""
import glob
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

KS = [2, 3]
METHODS = ["mrs", "fmrs"]
RUNS = 3


def main():
    cli = sys.argv[1]
    script = shutil.which("ompl_benchmark_statistics")
    if script is None:
        print("ompl_benchmark_statistics not installed (Debian package ompl-demos): skipped")
        return 77
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "bench")
        subprocess.run([cli, "bench", "--env", "planar", "--objects", ",".join(map(str, KS)),
                        "--methods", ",".join(METHODS), "--runs", str(RUNS), "--work-limit",
                        "300", "--time-limit", "0", "--no-plots", "--out", out], check=True)
        logs = sorted(glob.glob(os.path.join(out, "*.log")))
        expected = [os.path.join(out, "planar-k%d.log" % k) for k in KS]
        assert logs == expected, "logs %s, expected %s" % (logs, expected)
        db = os.path.join(work, "bench.db")
        subprocess.run([script, *logs, "-d", db], check=True, stdout=subprocess.DEVNULL)

        c = sqlite3.connect(db).cursor()
        experiments = c.execute(
            "SELECT name, objects, environment, runcount FROM experiments ORDER BY objects"
        ).fetchall()
        assert experiments == [("rearrange_planar_k%d" % k, k, "planar", RUNS) for k in KS], \
            experiments
        for name, k, _, _ in experiments:
            counts = c.execute(
                "SELECT plannerConfigs.name, COUNT(*) FROM runs"
                " JOIN experiments ON runs.experimentid = experiments.id"
                " JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id"
                " WHERE experiments.name = ? GROUP BY plannerConfigs.name"
                " ORDER BY plannerConfigs.name", (name,)).fetchall()
            assert counts == sorted((m, RUNS) for m in METHODS), (name, counts)
        total = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        assert total == len(KS) * len(METHODS) * RUNS, total
        print("ompl_benchmark_statistics: %d experiments, %d runs" % (len(experiments), total))
    return 0


if __name__ == "__main__":
    sys.exit(main())
