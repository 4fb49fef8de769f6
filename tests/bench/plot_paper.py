#!/usr/bin/python3
"""Plots of `mrmp bench paper` results, as in the CBS-MP paper's figures.

Usage: /usr/bin/python3 tests/bench/plot_paper.py OUT_DIR [TIME_LIMIT]

Reads OUT_DIR/runs.csv and writes OUT_DIR/plots/{time,success,cost,roadmap,all}.png:
planning time, success rate, cost and roadmap size against team size (for
Scenario IV, against roadmap samples). Medians over the successful seeds, with
bars from the smallest to the largest; success counts solved plans that the
validator passed, out of the runs made (with TIME_LIMIT, also within that many
seconds of wall time: for runs.csv files written before `late` was recorded). Needs Debian's python3-matplotlib
(/usr/bin/python3), not the pyenv python3.
"""

import csv
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAMES = {"cbs-mp": "CBS-MP", "decoupled-prm": "DecoupledPRM", "composite-prm": "CompositePRM"}
STYLE = {"cbs-mp": ("tab:blue", "o"), "decoupled-prm": ("tab:orange", "s"),
         "composite-prm": ("tab:green", "^")}
ROMAN = {1: "I", 2: "II", 3: "III", 4: "IV"}


def load(path, limit):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        late = r.get("late") == "1" or (limit is not None and r["wall_s"] != ""
                                        and float(r["wall_s"]) > limit)
        if late:
            r["success"] = "0"
    return rows


def series(rows, algorithm, field):
    """(sizes, medians, lows, highs) of `field` over successful runs."""
    sizes = sorted({int(r["size"]) for r in rows})
    xs, med, lo, hi = [], [], [], []
    for s in sizes:
        vals = [float(r[field]) for r in rows
                if r["algorithm"] == algorithm and int(r["size"]) == s and r["success"] == "1"
                and r[field] != ""]
        if vals:
            xs.append(s)
            m = statistics.median(vals)
            med.append(m)
            lo.append(m - min(vals))
            hi.append(max(vals) - m)
    return xs, med, lo, hi


def success(rows, algorithm):
    sizes = sorted({int(r["size"]) for r in rows})
    xs, rate = [], []
    for s in sizes:
        ran = [r for r in rows if r["algorithm"] == algorithm and int(r["size"]) == s
               and r["status"] != "skipped"]
        if ran:
            xs.append(s)
            rate.append(100.0 * sum(r["success"] == "1" for r in ran) / len(ran))
    return xs, rate


def draw(ax, rows, algorithms, metric, xlabel):
    for alg in algorithms:
        color, marker = STYLE.get(alg, ("black", "x"))
        label = NAMES.get(alg, alg)
        if metric == "success":
            xs, ys = success(rows, alg)
            ax.plot(xs, ys, marker=marker, color=color, label=label)
        else:
            field = {"time": "time_s", "cost": "cost", "roadmap": "roadmap_vertices_mean"}[metric]
            xs, ys, lo, hi = series(rows, alg, field)
            if xs:
                ax.errorbar(xs, ys, yerr=[lo, hi], marker=marker, color=color, label=label,
                            capsize=3)
    ax.set_xlabel(xlabel)
    ax.set_ylabel({"time": "planning time [s]", "success": "success rate [%]",
                   "cost": "cost (sum of arrival times) [s]",
                   "roadmap": "roadmap vertices per agent"}[metric])
    sizes = sorted({int(r["size"]) for r in rows})
    if len(sizes) > 1 and sizes[-1] / max(sizes[0], 1) >= 8:
        ax.set_xscale("log", base=2)
    ax.set_xticks(sizes)
    ax.set_xticklabels([str(s) for s in sizes])
    if metric == "time":
        ax.set_yscale("log")
    if metric == "success":
        ax.set_ylim(-5, 105)
    ax.grid(True, alpha=0.3)


def main():
    if len(sys.argv) not in (2, 3):
        sys.stderr.write(__doc__)
        return 2
    out = sys.argv[1]
    limit = float(sys.argv[2]) if len(sys.argv) == 3 else None
    rows = load(os.path.join(out, "runs.csv"), limit)
    if not rows:
        sys.stderr.write("plot_paper.py: no runs in %s\n" % out)
        return 1
    scenario = int(rows[0]["scenario"])
    algorithms = []
    for r in rows:
        if r["algorithm"] not in algorithms:
            algorithms.append(r["algorithm"])
    xlabel = "roadmap samples" if scenario == 4 else "robots"
    title = "Scenario %s" % ROMAN.get(scenario, str(scenario))
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    written = []
    metrics = ["time", "success", "cost", "roadmap"]
    for metric in metrics:
        fig, ax = plt.subplots(figsize=(5, 4))
        draw(ax, rows, algorithms, metric, xlabel)
        ax.set_title(title)
        ax.legend()
        fig.tight_layout()
        path = os.path.join(plots, metric + ".png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    fig, axes = plt.subplots(1, 4, figsize=(18, 4))
    for ax, metric in zip(axes, metrics):
        draw(ax, rows, algorithms, metric, xlabel)
    axes[0].legend()
    fig.suptitle(title + " (medians over successful seeds; bars: min to max)")
    fig.tight_layout()
    path = os.path.join(plots, "all.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
