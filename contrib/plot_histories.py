#!/usr/bin/env python3
"""Plot GrainShear's histories.csv: rear free-surface velocities, interface
tractions and the energy budget, one PNG.

Usage: plot_histories.py HISTORIES.csv [OUTPUT.png] [--label NAME HISTORIES2.csv ...]

Extra (label, file) pairs are overlaid (e.g. bonded vs sliding). Needs only
the standard library and matplotlib (Debian: python3-matplotlib).
"""
import csv
import sys


def read(path):
    # The first line, "# GrainShear ...", says which code and parameters
    # made the file; comment lines are skipped.
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    if not rows:
        sys.exit(f"plot_histories: {path} has no data rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_histories: matplotlib is missing (Debian: apt-get install python3-matplotlib)")

    inputs = [("", argv[1])]
    output = argv[1].rsplit(".", 1)[0] + ".png"
    rest = argv[2:]
    if rest and not rest[0].startswith("--"):
        output, rest = rest[0], rest[1:]
    while rest:
        if rest[0] != "--label" or len(rest) < 3:
            sys.exit("plot_histories: expected --label NAME FILE")
        inputs.append((rest[1], rest[2]))
        rest = rest[3:]

    fig, axes = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    for label, path in inputs:
        h = read(path)
        t = h["time_us"]
        suffix = f" ({label})" if label else ""
        axes[0].plot(t, h["normal_free_surface_velocity_m_per_s"], label="normal" + suffix)
        axes[0].plot(t, h["transverse_free_surface_velocity_m_per_s"], label="transverse" + suffix)
        axes[1].plot(t, h["interface_normal_traction_GPa"], label="normal" + suffix)
        axes[1].plot(t, h["interface_shear_traction_GPa"], label="shear" + suffix)
        for key, name in (("kinetic_energy_J_per_m", "kinetic"),
                          ("stored_energy_J_per_m", "stored"),
                          ("boundary_work_J_per_m", "boundary work"),
                          ("energy_balance_error_J_per_m", "balance error")):
            axes[2].plot(t, h[key], label=name + suffix)
    axes[0].set_ylabel("free-surface velocity (m/s)")
    axes[1].set_ylabel("specimen-target traction (GPa)")
    axes[2].set_ylabel("energy (J/m)")
    axes[2].set_xlabel("time (µs)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(output, dpi=120)
    print(f"plot_histories: wrote {output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
