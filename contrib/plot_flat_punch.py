#!/usr/bin/env python3
"""Plot flat_punch.csv of contrib/flat_punch_study: punch pressure p/k against
indentation δ/a for each mesh and kinematics, with Prandtl's 2 + π.

Usage: plot_flat_punch.py flat_punch.csv [OUTPUT.png]
"""
import csv
import math
import sys


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = {}
    with open(argv[1], newline="") as f:
        for r in csv.DictReader(f):
            key = (int(r["a_over_h"]), r["kinematics"])
            curves.setdefault(key, []).append(
                (float(r["indentation_over_a"]), float(r["pressure_over_k"])))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    meshes = sorted({n for n, _ in curves})
    shades = {n: 0.25 + 0.75 * i / max(1, len(meshes) - 1)
              for i, n in enumerate(meshes)}
    for (n, kinematics), points in sorted(curves.items()):
        color = (plt.cm.Reds if kinematics == "full" else plt.cm.Blues)(shades[n])
        ax.plot([p[0] for p in points], [p[1] for p in points],
                "--" if kinematics == "full" else "-", color=color,
                label=f"{kinematics}, a/h = {n}")
    ax.axhline(2 + math.pi, color="k", lw=0.8, ls=":", label="Prandtl 2 + π")
    ax.set_xlabel("indentation δ / a")
    ax.set_ylabel("mean punch pressure p / k")
    ax.set_ylim(0, None)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    fig.tight_layout()
    output = argv[2] if len(argv) > 2 else argv[1].rsplit(".", 1)[0] + ".png"
    fig.savefig(output, dpi=120)
    print(f"plot_flat_punch: wrote {output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
