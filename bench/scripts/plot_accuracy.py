#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Error against wall time with the Pareto front, from bench/accuracy_vs_time output.

Usage: /usr/bin/python3 plot_accuracy.py DIR   (reads DIR/accuracy_vs_time.csv and
DIR/accuracy_vs_time_labels.txt; writes DIR/accuracy_vs_time.png and prints the front; with
DIR/spall_convergence.csv also DIR/spall_convergence.png, the JH-1 spall test's pullback and
spall-plane errors against the finest run, over wall time)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto(points):
    """Indices of the points no other point beats in both wall time and error."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "accuracy_vs_time.csv")) as fh:
        rows = list(csv.DictReader(fh))
    with open(os.path.join(d, "accuracy_vs_time_labels.txt")) as fh:
        labels = [line.strip() for line in fh][1:]
    dims = sorted({int(float(r["dim"])) for r in rows})
    fig, axes = plt.subplots(1, len(dims), figsize=(6.5 * len(dims), 4.8), squeeze=False)
    for ax, dim in zip(axes[0], dims):
        idx = [i for i, r in enumerate(rows) if int(float(r["dim"])) == dim]
        pts = [(float(rows[i]["wall_s"]), float(rows[i]["l1_error"])) for i in idx]
        styles = {}
        for i, (w, e) in zip(idx, pts):
            lab = labels[i]
            if lab not in styles:
                styles[lab] = f"C{len(styles) % 10}"
            ax.scatter(w, e, s=14, color=styles[lab], alpha=0.7,
                       label=lab if lab not in ax.get_legend_handles_labels()[1] else None)
        front = [idx[k] for k in pareto(pts)]
        fw = [float(rows[i]["wall_s"]) for i in front]
        fe = [float(rows[i]["l1_error"]) for i in front]
        ax.plot(fw, fe, "k-", lw=1.2, label="Pareto front")
        print(f"{dim}D Pareto front (wall s, L1, spacing mm, h/s, alpha=beta or kappa, policies):")
        for i in front:
            r = rows[i]
            print(f"  {float(r['wall_s']):8.3f}  {float(r['l1_error']):.4f}  "
                  f"{float(r['spacing_m']) * 1e3:.4g}  {float(r['h_ratio']):.2f}  "
                  f"{float(r['dissipation_strength']):.2f}  {labels[i]}")
        for target in (0.02, 0.05):
            ax.axhline(target, color="0.6", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time [s] (1 thread)")
        ax.set_ylabel("L1 error of the free-surface velocity")
        ax.set_title(f"{dim}D elastic flyer plate")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(d, "accuracy_vs_time.png")
    fig.savefig(png, dpi=110)
    print("wrote", png)
    spall = os.path.join(d, "spall_convergence.csv")
    if os.path.exists(spall):
        plot_spall(spall, os.path.join(d, "spall_convergence.png"))


def plot_spall(path, png):
    """Self-convergence of the spall test: errors against the finest level (left out: it is
    the reference), over wall time, one line per dimension."""
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.3))
    for dim in sorted({int(float(r["dim"])) for r in rows}):
        sub = [r for r in rows if int(float(r["dim"])) == dim][:-1]
        w = [float(r["wall_s"]) for r in sub]
        for ax, key, scale, unit in ((axes[0], "pullback_error_m_per_s", 1.0, "m/s"),
                                     (axes[1], "position_error_m", 1e3, "mm")):
            e = [max(float(r[key]) * scale, 1e-4) for r in sub]
            ax.loglog(w, e, "o-", label=f"{dim}D")
            for wi, ei, r in zip(w, e, sub):
                ax.annotate(f"{float(r['spacing_m']) * 1e3:.3g} mm", (wi, ei), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
            ax.set_ylabel(f"|error| against the finest run [{unit}]")
    axes[0].set_title("JH-1 spall: pullback velocity")
    axes[1].set_title("JH-1 spall: spall-plane position")
    for ax in axes:
        ax.set_xlabel("wall time [s] (1 thread)")
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print("wrote", png)


if __name__ == "__main__":
    main()
