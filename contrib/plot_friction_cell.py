#!/usr/bin/env python3
"""Plot the Sec. 3 friction cell (contrib/friction_cell.sh): bonded vs rough
frictionless contact, as the paper's Fig. 5b (free-surface velocities) and
Fig. 8 (contact area, effective friction coefficient).

Usage: plot_friction_cell.py BONDED.csv CONTACT.csv [OUTPUT.png]

Prints a summary (window means of the free-surface velocities, contact
area, mu_eff) with the standard library alone; the figure needs matplotlib.
If the python3 running this has no matplotlib, the script re-runs itself
under /usr/bin/python3 (Debian's, python3-matplotlib), as
contrib/python_with_matplotlib.sh would pick.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainshear_plotting import is_fallback_run, pyplot, read_histories, window_mean  # noqa: E402


def read(path):
    h = read_histories(path)
    if h is None:
        sys.exit(f"plot_friction_cell: {path} has no data rows")
    return h


def summary(name, h):
    t_end = h["time_us"][-1]
    windows = [(0.1, 0.3), (0.3, 0.6), (0.6, 1.0)]
    print(f"{name}: t_end = {t_end:.3f} us, rows = {len(h['time_us'])}")
    for t0, t1 in windows:
        if t0 >= t_end:
            break
        t1 = min(t1, t_end)
        print(f"  [{t0:.2f}, {t1:.2f}] us: "
              f"u_fs = {window_mean(h, 'normal_free_surface_velocity_m_per_s', t0, t1):7.2f} m/s, "
              f"v_fs = {window_mean(h, 'transverse_free_surface_velocity_m_per_s', t0, t1):6.2f} m/s, "
              f"contact area = {window_mean(h, 'contact_area_percent_target', t0, t1):5.1f} %, "
              f"mu_eff = {window_mean(h, 'effective_friction_target', t0, t1):.3f}, "
              f"sigma_n = {window_mean(h, 'interface_normal_traction_GPa', t0, t1):.2f} GPa, "
              f"tau = {window_mean(h, 'interface_shear_traction_GPa', t0, t1):.3f} GPa")
    vmax = max(h["transverse_free_surface_velocity_m_per_s"])
    print(f"  peak transverse free-surface velocity {vmax:.2f} m/s, "
          f"final sliding {h['sliding_um_target'][-1]:.2f} um, "
          f"max target temperature {max(h['max_temperature_target_K']):.0f} K")


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 and argv[1] in ("-h", "--help") else 2
    bonded, contact = read(argv[1]), read(argv[2])
    output = argv[3] if len(argv) > 3 else "friction_cell.png"
    if not is_fallback_run():
        summary("bonded, flat", bonded)
        summary("contact, rough (mesh B), mu = 0", contact)
    plt = pyplot("plot_friction_cell", argv)

    cases = [("bonded, flat", bonded, "tab:blue"),
             ("contact, rough B, $\\mu = 0$", contact, "tab:red")]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    (ax_v, ax_u), (ax_a, ax_m) = axes
    for label, h, color in cases:
        t = h["time_us"]
        ax_v.plot(t, h["transverse_free_surface_velocity_m_per_s"], color=color, label=label)
        ax_u.plot(t, h["normal_free_surface_velocity_m_per_s"], color=color, label=label)
    t = contact["time_us"]
    ax_a.plot(t, contact["contact_area_percent_target"], color="tab:red")
    ax_m.plot(t, contact["effective_friction_target"], color="tab:red",
              label="$\\mu_{eff} = |\\tau| / \\sigma_n$")
    ax_v.axhline(20, color="gray", ls="--", lw=0.8, label="paper, with contact (~20 m/s)")
    ax_v.axhline(45, color="gray", ls=":", lw=0.8, label="paper, bonded (~45 m/s)")
    ax_v.set_ylabel("transverse free-surface velocity (m/s)")
    ax_u.set_ylabel("normal free-surface velocity (m/s)")
    ax_a.set_ylabel("contact area (%)")
    ax_m.set_ylabel("effective friction coefficient")
    ax_a.set_ylim(0, 105)
    top = max(contact["effective_friction_target"][len(t) // 10:] or [1])
    ax_m.set_ylim(0, min(1.0, 1.2 * top) if top > 0 else 1)
    for ax in (ax_a, ax_m):
        ax.set_xlabel("time (µs)")
    for ax in axes.flat:
        ax.grid(True, lw=0.3)
    ax_v.legend(fontsize=8)
    ax_u.legend(fontsize=8)
    ax_m.legend(fontsize=8)
    fig.suptitle("Friction cell (Sec. 3): 50 µm alumina on 50 µm steel, "
                 "V0 = 148 m/s, α = 18°, L = 60 µm", fontsize=10)
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    print(f"plot_friction_cell: wrote {output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
