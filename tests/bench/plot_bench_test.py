#!/usr/bin/env python3
"""scripts/plot_bench.py draws every figure, and its Wilson interval is right.

Writes a synthetic runs.csv (env "planar" with k = 2, 4, 6 and two methods, fmrs solving nothing
at k = 6; env "beer" with the single k = 6, drawn as bars), plots it, and checks that each
environment has its success, time and moves figures as non-empty PNG and PDF files. Checks
wilson_interval against values worked out by hand, that the seven methods are told apart, and
that an environment name that is a path ("../victim") is refused with nothing written, and
that a FIFO where a figure goes is refused (exit 2), left as it was, with no temporary file left.
Runs under an interpreter with matplotlib: this one, else Debian's /usr/bin/python3 (the one
`rearrange bench` plots with); exits 77 (ctest: skipped) when neither has it.
Usage: plot_bench_test.py
"""
import csv
import importlib.util
import os
import stat
import subprocess
import sys
import tempfile

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "plot_bench.py")
DEBIAN_PYTHON = "/usr/bin/python3"
RUNS_PER_CELL = 4
COLUMNS = ["env", "objects", "method", "mcr", "run", "seed", "solved", "time", "time_limit",
           "moves"]


def has_matplotlib(python):
    return subprocess.run([python, "-c", "import matplotlib"], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def synthetic_rows():
    rows = []
    for env, ks in (("planar", [2, 4, 6]), ("beer", [6])):
        for k in ks:
            for method, mcr in (("mrs", ""), ("fmrs", "greedy")):
                for run in range(RUNS_PER_CELL):
                    solved = not (env == "planar" and method == "fmrs" and k == 6) and run != 3
                    rows.append({"env": env, "objects": k, "method": method, "mcr": mcr,
                                 "run": run, "seed": 100 + run, "solved": int(solved),
                                 "time": 0.01 * k * (run + 1) if solved else 2.0,
                                 "time_limit": "2.000", "moves": k + run % 2 if solved else 0})
    return rows


def check_wilson(wilson_interval):
    # Closed forms with z = 1.959963984540054, q = z^2 / n, n = 10:
    #   0 of 10:  (0, q / (1 + q))             = (0, 0.2775328)
    #   10 of 10: (1 / (1 + q), 1)             = (0.7224672, 1)
    #   5 of 10:  1/2 -+ z / (1 + q) * sqrt(1/40 + z^2 / 400) = (0.2365931, 0.7634069)
    expected = {(0, 10): (0.0, 0.2775328), (10, 10): (0.7224672, 1.0),
                (5, 10): (0.2365931, 0.7634069)}
    for (successes, n), (low, high) in expected.items():
        got = wilson_interval(successes, n)
        assert abs(got[0] - low) < 1e-6 and abs(got[1] - high) < 1e-6, \
            f"wilson_interval({successes}, {n}) = {got}, expected ({low}, {high})"
    # Error bars need low <= p <= high exactly, also where rounding is close (0 of n, n of n).
    for n in range(1, 101):
        for successes in range(n + 1):
            low, high = wilson_interval(successes, n)
            assert 0 <= low <= successes / n <= high <= 1, \
                f"wilson_interval({successes}, {n}) = {(low, high)} does not hold {successes}/{n}"
    for bad in ((1, 0), (11, 10), (-1, 10)):
        try:
            wilson_interval(*bad)
        except ValueError:
            continue
        raise AssertionError(f"wilson_interval{bad} did not raise ValueError")


def check_styles(method_style):
    methods = ["mrs", "fmrs", "prm-mrs", "prm-fmrs", "birrt-pp", "birrt-mrs", "birrt-fmrs"]
    markers = {method_style(m)[1] for m in methods}
    linestyles = {str(method_style(m)[2]) for m in methods}
    assert len(markers) == len(methods) and len(linestyles) == len(methods), \
        "methods share a marker or a line style"
    for m in methods:
        exact = method_style(m + " [exact]")
        assert exact[1] == method_style(m)[1], f"{m} [exact] has another marker"
        assert str(exact[2]) not in linestyles, f"{m} [exact] reuses a method's line style"
    assert method_style("new-method") == method_style("new-method"), "fallback not deterministic"


def main():
    if not has_matplotlib(sys.executable):
        if sys.executable != DEBIAN_PYTHON and os.path.exists(DEBIAN_PYTHON) \
                and has_matplotlib(DEBIAN_PYTHON):
            os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, os.path.abspath(__file__), *sys.argv[1:]])
        print("matplotlib not installed (Debian package python3-matplotlib): skipped")
        return 77
    spec = importlib.util.spec_from_file_location("plot_bench", SCRIPT)
    plot_bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot_bench)
    check_wilson(plot_bench.wilson_interval)
    check_styles(plot_bench.method_style)

    with tempfile.TemporaryDirectory() as out:
        with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(synthetic_rows())
        subprocess.run([sys.executable, SCRIPT, out], check=True)
        for env in ("planar", "beer"):
            for figure in ("success", "time", "moves"):
                for extension in ("png", "pdf"):
                    path = os.path.join(out, f"{env}_{figure}.{extension}")
                    assert os.path.isfile(path) and os.path.getsize(path) > 0, \
                        f"{path} missing or empty"

        missing = tempfile.mkdtemp(dir=out)
        result = subprocess.run([sys.executable, SCRIPT, missing], stderr=subprocess.PIPE,
                                text=True)
        assert result.returncode == 2 and "runs.csv" in result.stderr, \
            f"missing runs.csv: exit {result.returncode}, stderr {result.stderr!r}"

        # Figures are named after the environment: one that is a path is refused, not written.
        forged = os.path.join(out, "forged", "inside")
        os.makedirs(forged)
        rows = [dict(r, env="../victim") for r in synthetic_rows()]
        with open(os.path.join(forged, "runs.csv"), "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(rows)
        result = subprocess.run([sys.executable, SCRIPT, forged], stderr=subprocess.PIPE,
                                text=True)
        assert result.returncode == 2 and "'../victim'" in result.stderr, \
            f"env '../victim': exit {result.returncode}, stderr {result.stderr!r}"
        written = os.listdir(os.path.dirname(forged))
        assert written == ["inside"], f"env '../victim' wrote {written}"

        # Before: a symbolic link where a figure goes was written through, replacing its target.
        victim = os.path.join(out, "victim.txt")
        with open(victim, "w") as f:
            f.write("precious")
        link = os.path.join(out, "planar_moves.png")
        os.unlink(link)
        os.symlink(victim, link)
        subprocess.run([sys.executable, SCRIPT, out], check=True)
        assert not os.path.islink(link) and os.path.getsize(link) > 0, "the link was kept"
        with open(victim) as f:
            assert f.read() == "precious", "the link's target was replaced"

        # Before: the temporary sibling had a name known in advance (".NAME.tmp-PID-0"), and
        # savefig wrote through a link planted there for the next process ids.
        planted = os.path.join(out, "planted.txt")
        with open(planted, "w") as f:
            f.write("precious")
        first = os.getpid()
        for pid in range(first, first + 2000):
            os.symlink(planted, os.path.join(out, f".planar_moves.png.tmp-{pid}-0"))
        subprocess.run([sys.executable, SCRIPT, out], check=True)
        with open(planted, "rb") as f:
            assert f.read() == b"precious", "a planted temporary name was written through"
        assert not os.path.islink(link), "the figure is a link"
        for pid in range(first, first + 2000):
            os.unlink(os.path.join(out, f".planar_moves.png.tmp-{pid}-0"))

        # Before: savefig opened the FIFO and blocked or failed half-way; figures went straight
        # to their final names.
        fifo = os.path.join(out, "planar_time.pdf")
        os.unlink(fifo)
        os.mkfifo(fifo)
        result = subprocess.run([sys.executable, SCRIPT, out], stderr=subprocess.PIPE, text=True,
                                timeout=60)
        assert result.returncode == 2 and "planar_time.pdf: not a regular file" in result.stderr, \
            f"a FIFO figure: exit {result.returncode}, stderr {result.stderr!r}"
        assert stat.S_ISFIFO(os.lstat(fifo).st_mode), "the FIFO was replaced"
        temporaries = [name for name in os.listdir(out) if ".tmp-" in name]
        assert not temporaries, f"temporaries left: {temporaries}"
    print("plot_bench: 12 figures, Wilson intervals and method styles checked")
    return 0


if __name__ == "__main__":
    sys.exit(main())
