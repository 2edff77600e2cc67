#!/usr/bin/env python3
"""Plots benchmark results like the paper's Figs. 5, 7, 8 and 9.

Usage: plot_bench.py DIR   (reads DIR/runs.csv, writes DIR/<env>_{success,time,moves}.{png,pdf})

Each figure is written as the CLI writes its reports: to a temporary sibling, then renamed over a
regular file, a symbolic link (the link itself) or a new path; a FIFO, a device or a directory
there is refused, never replaced.

Per environment and method (and MCR strategy) against the number of objects k:
  success  the success ratio with its 95 % Wilson score interval;
  time     the median time of the solved runs (a cell without one is left out), with the time
           limit as a dashed line (the largest one if cells differ; none for inf or 0);
  moves    the mean object moves of the solved runs.
An environment with a single k (the beer challenge) is drawn as one bar per method instead.
Every method keeps its colour, marker and line style in every figure; its " [exact]" variant
has the same marker, hollow, on another line style. Titles give the runs per cell n and the limit.
"""
import csv
import math
import os
import re
import statistics
import sys
import tempfile
import zlib
from collections import OrderedDict, defaultdict

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
except ImportError as missing:
    sys.stderr.write(f"plot_bench.py: {missing} (install python3-matplotlib)\n")
    sys.exit(3)

Z_95 = 1.959963984540054  # standard normal quantile of 0.975

# (colour, marker, line style) per method, so a method looks the same in every figure.
METHOD_STYLES = {
    "mrs": ("C0", "o", "-"),
    "fmrs": ("C1", "s", "--"),
    "prm-mrs": ("C2", "^", "-."),
    "prm-fmrs": ("C3", "v", ":"),
    "birrt-pp": ("C4", "D", (0, (5, 1))),
    "birrt-mrs": ("C5", "P", (0, (3, 1, 1, 1, 1, 1))),
    "birrt-fmrs": ("C6", "X", (0, (8, 2, 1, 2))),
}
EXACT_SUFFIX = " [exact]"
EXACT_LINESTYLE = (0, (1, 3))  # loosely dotted: used by no method above
FALLBACK_COLORS = ["C7", "C8", "C9"]
FALLBACK_MARKERS = ["*", "h", "<", ">", "p", "d"]
FALLBACK_LINESTYLES = [(0, (4, 2, 1, 2, 1, 2)), (0, (6, 3)), (0, (2, 2))]


def save_figure(fig, path, extension):
    """Saves fig to path through a temporary sibling renamed over it: a reader never sees half a
    figure. A symbolic link there is replaced, never written through: the folder was named, not
    a link someone put in it."""
    if not os.path.islink(path) and os.path.exists(path) and not os.path.isfile(path):
        raise OSError(f"{path}: not a regular file (a FIFO, a device or a directory); "
                      "refusing to replace it")
    directory, name = os.path.split(path)
    # A new file of an unpredictable name, made here (O_EXCL): a name known in advance could be
    # a link planted to have savefig write through it.
    handle, temporary = tempfile.mkstemp(prefix=f".{name}.tmp-", dir=directory or ".")
    umask = os.umask(0)
    os.umask(umask)
    os.fchmod(handle, 0o666 & ~umask)  # mkstemp makes it 0600; a figure is read by others
    try:
        with os.fdopen(handle, "wb") as out:
            fig.savefig(out, format=extension, dpi=120, bbox_inches="tight")
        os.replace(temporary, path)
    except BaseException:
        if os.path.lexists(temporary):
            os.unlink(temporary)
        raise


def wilson_interval(successes, n, z=Z_95):
    """The Wilson score interval (low, high) of a binomial proportion successes / n."""
    if n <= 0 or not 0 <= successes <= n:
        raise ValueError(f"wilson_interval({successes}, {n})")
    p = successes / n
    denominator = 1 + z * z / n
    center = (p + z * z / (2 * n)) / denominator
    half_width = z / denominator * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # At 0/n and n/n a bound equals p exactly; rounding may push it a hair past p.
    return min(max(0.0, center - half_width), p), max(min(1.0, center + half_width), p)


def method_style(method):
    """(colour, marker, line style, marker fill) of a method name, the same on every call."""
    exact = method.endswith(EXACT_SUFFIX)
    base = method[: -len(EXACT_SUFFIX)] if exact else method
    if base in METHOD_STYLES:
        color, marker, linestyle = METHOD_STYLES[base]
    else:
        # crc32, not hash(): Python salts string hashes per process.
        h = zlib.crc32(base.encode())
        color = FALLBACK_COLORS[h % len(FALLBACK_COLORS)]
        marker = FALLBACK_MARKERS[h % len(FALLBACK_MARKERS)]
        linestyle = FALLBACK_LINESTYLES[h % len(FALLBACK_LINESTYLES)]
    return color, marker, EXACT_LINESTYLE if exact else linestyle, "none" if exact else color


def parse_limit(text):
    """Seconds of a time_limit cell; inf for no limit (inf, 0 or empty)."""
    try:
        seconds = float(text)
    except (TypeError, ValueError):
        return math.inf
    return seconds if 0 < seconds < math.inf else math.inf


def format_range(values, unit=""):
    low, high = min(values), max(values)
    return f"{low:g}{unit}" if low == high else f"{low:g}-{high:g}{unit}"


def label_seconds(ax):
    """Plain numbers on a log time axis, with ticks at 2 and 5 too when it spans few decades."""
    low, high = ax.get_ylim()
    if math.log10(high / low) < 2:  # otherwise one or two powers of ten would be all it shows
        ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda seconds, _: f"{seconds:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())


class Cell:
    """The runs of one (environment, method, k)."""

    def __init__(self, runs):
        solved = [r for r in runs if r["solved"] == "1"]
        self.n = len(runs)
        self.success = len(solved) / self.n
        self.success_low, self.success_high = wilson_interval(len(solved), self.n)
        self.median_time = statistics.median(float(r["time"]) for r in solved) if solved \
            else math.nan
        self.mean_moves = statistics.mean(int(r["moves"]) for r in solved) if solved else math.nan
        self.limit = parse_limit(runs[0].get("time_limit"))


class EnvironmentPlots:
    """The three figures of one environment."""

    def __init__(self, env, cells):
        self.env = env
        self.cells = cells  # {(method, k): Cell}, methods in first-seen order
        self.methods = list(OrderedDict.fromkeys(m for m, _ in cells))
        self.ks = sorted({k for _, k in cells})
        finite = sorted({c.limit for c in cells.values()} - {math.inf})
        mixed = len({c.limit for c in cells.values()}) > 1
        self.limit = finite[-1] if finite else None
        if self.limit is None:
            self.limit_text = "no time limit"
            self.limit_label = None
        else:
            self.limit_text = f"time limit {format_range(finite, ' s')}"
            if any(c.limit == math.inf for c in cells.values()):
                self.limit_text += " (some cells none)"
            self.limit_label = f"time limit {self.limit:g} s" + \
                (" (largest; cells differ)" if mixed else "")
        self.n_text = "n = " + format_range([c.n for c in cells.values()])

    def title(self, what):
        k = f" (k = {self.ks[0]})" if len(self.ks) == 1 else ""
        return f"{self.env}{k}: {what}\n{self.n_text} runs per cell, {self.limit_text}"

    def draw_all(self, out_dir):
        for key, what, ylabel in (
                ("success", "success ratio, 95 % Wilson intervals", "success ratio"),
                ("time", "median time of solved runs", "median time of solved runs (s)"),
                ("moves", "mean object moves of solved runs", "mean object moves (solved runs)")):
            fig, ax = plt.subplots(figsize=(7.4, 4.4))
            if len(self.ks) == 1:
                self.draw_bars(ax, key)
            else:
                self.draw_lines(ax, key)
                ax.set_xlabel("objects k")
                ax.set_xticks(self.ks)
            if key == "success":
                ax.set_ylim(-0.05, 1.05)
            if key == "time":
                ax.set_yscale("log")
                if self.limit is not None:
                    ax.axhline(self.limit, color="0.3", linestyle="--", linewidth=1.2,
                               label=self.limit_label)
                label_seconds(ax)
            ax.set_ylabel(ylabel)
            ax.set_title(self.title(what), fontsize=10)
            ax.grid(True, alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                          borderaxespad=0.0)
            fig.tight_layout()
            try:
                for extension in ("png", "pdf"):
                    save_figure(fig, os.path.join(out_dir, f"{self.env}_{key}.{extension}"),
                                extension)
            finally:
                plt.close(fig)

    def draw_lines(self, ax, key):
        # Methods often tie (all at success 1, say): a small sideways shift per method keeps each
        # one's markers and error bars visible.
        spacing = min(b - a for a, b in zip(self.ks, self.ks[1:]))
        step = spacing * min(0.1, 0.3 / max(len(self.methods) - 1, 1))
        for i, m in enumerate(self.methods):
            ks = [k for k in self.ks if (m, k) in self.cells]
            cells = [self.cells[(m, k)] for k in ks]
            x = [k + (i - (len(self.methods) - 1) / 2) * step for k in ks]
            color, marker, linestyle, fill = method_style(m)
            style = dict(color=color, marker=marker, linestyle=linestyle, markerfacecolor=fill,
                         markersize=6, linewidth=1.5, label=m)
            if key == "success":
                y = [c.success for c in cells]
                yerr = [[c.success - c.success_low for c in cells],
                        [c.success_high - c.success for c in cells]]
                ax.errorbar(x, y, yerr=yerr, capsize=3, elinewidth=1, **style)
            else:
                # NaN (no solved run) leaves a gap rather than joining its neighbours.
                y = [c.median_time if key == "time" else c.mean_moves for c in cells]
                ax.plot(x, y, **style)

    def draw_bars(self, ax, key):
        k = self.ks[0]
        positions = range(len(self.methods))
        for i, m in zip(positions, self.methods):
            c = self.cells[(m, k)]
            color, _, _, fill = method_style(m)
            value = {"success": c.success, "time": c.median_time, "moves": c.mean_moves}[key]
            yerr = [[c.success - c.success_low], [c.success_high - c.success]] \
                if key == "success" else None
            if math.isnan(value):
                ax.annotate("none solved", (i, 0), xycoords=("data", "axes fraction"),
                            xytext=(0, 4), textcoords="offset points", ha="center",
                            fontsize=8, rotation=90, va="bottom")
                continue
            # An exact variant's bar is hatched, as its markers are hollow in the line plots.
            ax.bar(i, value, width=0.7, color=color if fill != "none" else "white",
                   edgecolor=color, hatch=None if fill != "none" else "//", yerr=yerr, capsize=4)
        ax.set_xticks(list(positions))
        ax.set_xticklabels(self.methods, rotation=20, ha="right")
        ax.set_xlim(-0.6, len(self.methods) - 0.4)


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
    runs = defaultdict(list)
    for r in rows:
        # Figures are named after the environment: a name from the file is a label, never a path.
        if not re.fullmatch(r"[A-Za-z0-9_-]+", r["env"]):
            sys.stderr.write(f"{path}: env {r['env']!r} is not an environment name\n")
            return 2
        # As the summary tables name a method: " [exact]" when its MCR queries were exact.
        method = r["method"] + (EXACT_SUFFIX if r.get("mcr") == "exact" else "")
        runs[(r["env"], method, int(r["objects"]))].append(r)
    cells_by_env = OrderedDict()
    for (env, method, k), cell_runs in runs.items():
        cells_by_env.setdefault(env, {})[(method, k)] = Cell(cell_runs)
    try:
        for env, cells in cells_by_env.items():
            EnvironmentPlots(env, cells).draw_all(out_dir)
    except OSError as e:
        sys.stderr.write(f"plot_bench.py: {e}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
