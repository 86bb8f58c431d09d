#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots of a taylor_bar run: the deformed bar coloured by plastic strain with its outer
profile and the initial outline (profile.png), L(t) (length.png), energies (energies.png).
Usage: plot.py OUT_DIR  (Debian's /usr/bin/python3 has matplotlib)."""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: [float(r[k]) for r in body] for k, h in enumerate(head)}


def main(out):
    out = Path(out)
    s = json.loads((out / "summary.json").read_text())
    p = s["parameters"]
    L0, R0 = p["length_m"] * 1e3, 0.5 * p["diameter_m"] * 1e3
    parts = read_csv(out / "particles_end.csv")
    prof = read_csv(out / "profile.csv")
    fig, ax = plt.subplots(figsize=(5.0, 7.0))
    sp = p["spacing_m"] * 1e3
    ax.set_xlim(0, max(1.1 * max(prof["outer_radius_m"]) * 1e3, 1.05 * R0))
    ax.set_ylim(-0.02 * L0, 1.05 * L0)
    ax.set_aspect("equal")
    fig.canvas.draw()
    # Marker side of one spacing in points (from the axes' data-to-display scale), so the
    # lattice closes without white gaps.
    x0, _ = ax.transData.transform((0, 0))
    x1, _ = ax.transData.transform((sp, 0))
    side = (x1 - x0) * 72.0 / fig.dpi
    sc = ax.scatter([r * 1e3 for r in parts["r_m"]], [z * 1e3 for z in parts["z_m"]],
                    c=parts["plastic_strain"], s=max(side * side, 0.5), marker="s",
                    cmap="viridis", linewidths=0)
    fig.colorbar(sc, ax=ax, label="equivalent plastic strain")
    ax.plot([r * 1e3 for r in prof["outer_radius_m"]], [z * 1e3 for z in prof["z_m"]], "r-",
            lw=1.2, label="outer profile (+ s/2)")
    ax.plot([0, R0, R0, 0], [0, 0, L0, L0], "k--", lw=0.8, label="initial bar")
    ref = s.get("reference")
    if ref:
        ax.axhline(ref["final_length_m"] * 1e3, color="grey", lw=0.6, ls=":")
        ax.plot([0.5 * ref["face_diameter_m"] * 1e3], [0], "kv", label="reference face radius")
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_aspect("equal")
    ax.set_title(f"{p['material']}, {p['velocity_m_per_s']:g} m/s, {p['formulation']}\n"
                 f"L = {s['final_length_m']*1e3:.2f} mm, D_face = {s['face_diameter_m']*1e3:.2f} mm"
                 f" at {p['end_time_s']*1e6:g} us")
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "profile.png", dpi=150)
    plt.close(fig)

    lh = read_csv(out / "length.csv")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([t * 1e6 for t in lh["time_s"]], [v * 1e3 for v in lh["length_m"]], "b-")
    if ref:
        ax.axhline(ref["final_length_m"] * 1e3, color="grey", ls=":", label="reference")
        ax.legend()
    ax.set_xlabel("t [us]")
    ax.set_ylabel("length [mm]")
    fig.tight_layout()
    fig.savefig(out / "length.png", dpi=150)
    plt.close(fig)

    en = read_csv(out / "energies.csv")
    t = [x * 1e6 for x in en["time_s"]]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for key, label in [("kinetic_J", "kinetic"), ("internal_J", "internal"),
                       ("plastic_work_J", "plastic work"), ("artificial_heat_J", "artificial heat"),
                       ("wall_penalty_J", "wall penalty")]:
        ax.plot(t, en[key], label=label)
    ax.set_xlabel("t [us]")
    ax.set_ylabel("energy [J]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "energies.png", dpi=150)
    plt.close(fig)
    print(f"wrote {out}/profile.png, length.png, energies.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/taylor_bar")
