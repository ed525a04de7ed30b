#!/usr/bin/env python3
"""Plots of an `irslam mc` sweep, drawn from its CSVs with matplotlib (Debian python3-matplotlib).

    python3 scripts/mc_plots.py OUT_DIR [PLOTS]   # OUT_DIR of irslam mc or irslam mc-merge

PLOTS: a comma-separated subset of anees,errors,ate (default: all; irslam mc draws them in two
processes at once when it has two threads or more).

irslam mc runs this itself (the program carries a copy); run it by hand to redraw the plots.
Writes into OUT_DIR:
  anees.png            ANEES(k) of pose, position and heading per estimator, with the
                       two-sided 95 % chi-square band of the sweep's N runs
  errors_<est>.png     the first seed's error with its ±3σ, and the RMS error over the N runs
                       against the filter's RMS σ (equal for a consistent filter)
  ate_boxplot.png      ATE (unaligned RMSE) per estimator and of dead reckoning, one point per run
Same CSVs and the same matplotlib ⇒ byte-identical PNGs.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"fej": "#1f5fbf", "ekf": "#d0452b", "none": "#e08a00"}
SAVE = {"dpi": 150, "metadata": {"Software": None}}


def number(text):
    return float(text) if text not in ("", "nan") else math.nan


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def by_estimator(rows):
    out = {}
    for r in rows:
        out.setdefault(r["estimator"], []).append(r)
    return out


def plot_anees(out_dir, summary, nees):
    parts = [("pose", "pose (3 DOF)"), ("position", "position (2 DOF)"), ("heading", "heading (1 DOF)")]
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    series = by_estimator(nees)
    for ax, (part, title) in zip(axes, parts):
        lower = upper = None
        finite = []
        for i, (est, rows) in enumerate(series.items()):
            t = [number(r["time_s"]) for r in rows]
            a = [number(r["anees_" + part]) for r in rows]
            finite += [v for v in a if math.isfinite(v)]
            ax.plot(t, a, lw=0.8, color=COLOURS.get(est), alpha=1.0 if i == 0 else 0.75, label=est)
            lower, upper = number(rows[0][part + "_band_lower"]), number(rows[0][part + "_band_upper"])
        ax.axhspan(lower, upper, color="0.6", alpha=0.3, lw=0,
                   label="95 %% band [%.2f, %.2f]" % (lower, upper))
        # The first steps after the exactly known start have nearly singular covariances and
        # NEES spikes: the scale follows the bulk (99.5 % of the steps), the rest is marked.
        finite.sort()
        if finite:
            bulk = finite[min(len(finite) - 1, int(0.995 * len(finite)))]
            if bulk > 10 * upper:
                ax.set_yscale("log")
            else:
                top = max(1.3 * upper, 1.1 * bulk)
                ax.set_ylim(0, top)
                if finite[-1] > top:
                    ax.annotate("max %.3g (off scale)" % finite[-1], xy=(0.01, 0.93),
                                xycoords="axes fraction", fontsize=7, color="0.3")
        ax.set_ylabel("ANEES " + title)
        ax.grid(True, lw=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("%s: ANEES(k) over %d runs (seeds %d-%d)" % (
        summary["world"], summary["runs"], summary["first_seed"], summary["first_seed"] + summary["runs"] - 1))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "anees.png"), **SAVE)
    plt.close(fig)


def plot_errors(out_dir, summary, errors):
    scale = {"x": (100.0, "x error (cm)"), "y": (100.0, "y error (cm)"), "theta": (180.0 / math.pi, "heading error (deg)")}
    units = {"x": "m", "y": "m", "theta": "rad"}
    for est, rows in by_estimator(errors).items():
        t = [number(r["time_s"]) for r in rows]
        fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
        for col, q in enumerate(["x", "y", "theta"]):
            k, label = scale[q]
            u = units[q]
            e = [k * number(r["first_err_%s_%s" % (q, u)]) for r in rows]
            s = [3 * k * number(r["first_sigma_%s_%s" % (q, u)]) for r in rows]
            ax = axes[0][col]
            ax.fill_between(t, [-v for v in s], s, color="0.75", lw=0, label="±3σ")
            ax.plot(t, e, lw=0.8, color=COLOURS.get(est), label="error")
            ax.set_ylabel(label)
            ax.grid(True, lw=0.3)
            ax.set_title("seed %d" % summary["errors_first_run_seed"], fontsize=9)
            ax.legend(loc="upper left", fontsize=7)
            ax = axes[1][col]
            ax.plot(t, [k * number(r["rmse_%s_%s" % (q, u)]) for r in rows], lw=0.8,
                    color=COLOURS.get(est), label="RMS error")
            ax.plot(t, [k * number(r["sigma_%s_%s" % (q, u)]) for r in rows], lw=0.8, ls="--",
                    color="k", label="RMS σ")
            ax.set_ylabel("RMS " + label)
            ax.set_title("%d runs" % summary["runs"], fontsize=9)
            ax.grid(True, lw=0.3)
            ax.legend(loc="upper left", fontsize=7)
            ax.set_xlabel("time (s)")
        fig.suptitle("%s, %s: estimate − truth" % (summary["world"], est))
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "errors_%s.png" % est), **SAVE)
        plt.close(fig)


def plot_ate(out_dir, summary, runs):
    groups = by_estimator(runs)
    labels, data = [], []
    for est, rows in groups.items():
        key = "slam.ate_rmse_m" if est != "none" else "odometry.ate_rmse_m"
        labels.append(est if est != "none" else "none (dead reckoning)")
        data.append([100.0 * number(r[key]) for r in rows])
    if "none" not in groups:
        first = next(iter(groups.values()))
        labels.append("dead reckoning")
        data.append([100.0 * number(r["odometry.ate_rmse_m"]) for r in first])
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(labels), 5))
    ax.boxplot(data, labels=labels, showfliers=False, widths=0.5)
    for i, values in enumerate(data):
        ax.plot([i + 1] * len(values), values, "o", ms=3, alpha=0.5, color="0.2")
    positive = [v for values in data for v in values if v > 0]
    if positive and max(positive) > 10 * min(positive):
        ax.set_yscale("log")
    ax.set_ylabel("ATE, unaligned RMSE (cm)")
    ax.grid(True, axis="y", lw=0.3)
    ax.set_title("%s: %d runs, %.0f s each" % (summary["world"], summary["runs"], summary["config"]["duration_s"]))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "ate_boxplot.png"), **SAVE)
    plt.close(fig)


PLOTS = {"anees": (plot_anees, "nees.csv"), "errors": (plot_errors, "errors.csv"),
         "ate": (plot_ate, "runs.csv")}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: mc_plots.py OUT_DIR [PLOTS]")
    out_dir = sys.argv[1]
    names = sys.argv[2].split(",") if len(sys.argv) == 3 else ["anees", "errors", "ate"]
    unknown = [n for n in names if n not in PLOTS]
    if unknown:
        sys.exit("mc_plots.py: unknown plot %s, expected some of anees,errors,ate" % unknown[0])
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    for name in names:
        plot, csv_name = PLOTS[name]
        plot(out_dir, summary, read_rows(os.path.join(out_dir, csv_name)))


if __name__ == "__main__":
    main()
