#!/usr/bin/env python3
"""The paper's parametric studies on the friction cell, one command each
(doc/paper.md): runs every variant of a study (and every seed of an
ensemble) with grainshear, prints a table of the quantities the figure rests
on and draws the figure's panels.

Usage: paper_study.py STUDY [options]

STUDY (Sec. 3 of the paper; the friction cell prm/friction_cell.prm, 50 um
alumina on 50 um steel, L = 60 um, V0 = 148 m/s, 18 degrees, mu = 0):
  fig5   bonded flat interface vs rough frictionless contact (mesh B)
  fig8   surface pairs A-E of Fig. 7 (prm/roughness_A.prm ... E.prm): lambda
         on the ceramic (A, B, C: 20, 15, 10 um) and on the steel (B, D, E:
         15, 20, 10 um)
  fig9   steel initial yield stress sigma_0 = 1 and 0.4 GPa (mesh B)
  fig11  steel hardening exponent beta = 1000, 50, 10, 5 (mesh B)
  fig5-polycrystal, fig12
         the same cell with a cracking polycrystal specimen (2 um grains,
         extrinsic grain boundaries, Weibull T_max of scale 5 GPa, or 0.1,
         1 and 10 GPa for Fig. 12): about 14 500 cells and a step of
         0.0087 ns, about 20 minutes per run to 1 us on 2 ranks while few
         facets fail, longer as the crack-face contact grows
         (doc/paper.md); --end-time gives a shorter look

Options:
  --end-time US   simulated time (default: the file's 1 us)
  --np N          MPI ranks per run (default 2)
  --jobs J        runs at the same time (default 1; independent seeds and
                  variants are independent jobs)
  --seeds N       roughness seeds per variant (default 1): seed k draws the
                  ceramic profile with 2k-1 and the steel's with 2k; the
                  figure shows the mean and the min-max band
  --adaptive L    refine the anvils adaptively by the plastic work rate,
                  up to L levels (Solver/Mesh refinement, doc/adaptivity.md;
                  default 0: the file's fixed mesh)
  --surface-layer UM
                  with --adaptive: the steel within UM um of the contact
                  at L levels from the start (default 5: with it a small
                  cell came within 1 % of uniformly refined anvils at
                  20 ns resolution, doc/adaptivity.md; 0: none)
  --out DIR       output directory (default output/paper)
  --png FILE      figure (default OUT/STUDY.png)
  --replot        only read the histories already in OUT and plot

Environment: GRAINSHEAR (the executable; default build/grainshear of this
source tree, or $GRAINSHEAR_BUILD/grainshear).

Prints per variant the window means of the transverse free-surface velocity
(0.1-0.3, 0.3-0.6, 0.6-1 us), the decay (the last window over the first), its
peak, the mean contact area and mu_eff =
|tau|/sigma_n after 0.1 us, and the wall time of each run; the same table
goes to OUT/STUDY.md. The runs and the table need only the standard
library; the figure needs matplotlib (if the python3 running this has none,
the script re-runs itself under Debian's /usr/bin/python3 for the plot).
"""
import concurrent.futures
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))
from grainshear_plotting import is_fallback_run, pyplot, read_histories, window_mean  # noqa: E402


def roughness(mesh):
    return f"include {SOURCE}/prm/roughness_{mesh}.prm\n"


def steel(**values):
    names = {"yield_stress": "Yield stress", "beta": "Hardening exponent"}
    lines = "".join(f"    set {names[k]} = {v}\n" for k, v in values.items())
    return ("subsection Materials\n  subsection Steel\n" + lines +
            "  end\nend\n")


def polycrystal(t_max=None):
    """A cracking polycrystal specimen (2 µm grains, 0.5 µm elements, the
    extrinsic grain boundaries: the bulk time step), Weibull T_max of scale
    t_max (GPa; Sec. 3.2.3 uses 0.1, 1, 10) or the default 5 GPa."""
    text = ("subsection Geometry\n  subsection Stack\n"
            "    set Specimen mesh = polycrystal\n  end\n"
            "  subsection Polycrystal\n    set Mean grain size = 2\n"
            "    set Element size = 0.5\n  end\nend\n"
            "subsection Materials\n  subsection Grain boundaries\n"
            "    set Activation = extrinsic\n")
    if t_max is not None:
        text += f"    set Maximum traction = {t_max}\n"
    return text + "  end\nend\n"


BONDED = ("subsection Geometry\n  subsection Stack\n"
          "    set Target interface = bonded\n  end\n"
          "  subsection Roughness\n"
          "    subsection Specimen bottom\n      set Model = none\n    end\n"
          "    subsection Target top\n      set Model = none\n    end\n"
          "  end\nend\n")

# Per study: title, the variants (label, parameter text appended to the
# friction cell), whether the variants are rough (seeded), the panels.
STUDIES = {
    "fig5": ("Fig. 5: bonded vs rough frictionless contact",
             [("bonded, flat", BONDED, False),
              ("contact, rough B, $\\mu$ = 0", roughness("B"), True)],
             ["v", "u", "area", "mu"]),
    "fig5-polycrystal": ("Fig. 5a: rough contact on a cracking polycrystal",
                         [("contact, rough B, polycrystal",
                           roughness("B") + polycrystal(), True)],
                         ["v", "area", "cracks"]),
    "fig12": ("Fig. 12: grain-boundary strength (mesh B, polycrystal)",
              [(f"$T_{{max}}$ = {t} GPa", roughness("B") + polycrystal(t), True)
               for t in (0.1, 1, 10)],
              ["v", "area", "cracks"]),
    "fig8": ("Fig. 8: surface roughness (Fig. 7 meshes A-E)",
             [(f"mesh {m} (ceramic {lc}, steel {ls} µm)", roughness(m), True)
              for m, lc, ls in [("A", 20, 15), ("B", 15, 15), ("C", 10, 15),
                                ("D", 15, 20), ("E", 15, 10)]],
             ["v", "area", "mu"]),
    "fig9": ("Fig. 9: steel initial yield stress (mesh B)",
             [(f"$\\sigma_0$ = {s} GPa", roughness("B") + steel(yield_stress=s),
               True) for s in (1, 0.4)],
             ["v", "u", "area", "mu"]),
    "fig11": ("Fig. 11: steel hardening exponent (mesh B)",
              [(f"$\\beta$ = {b}", roughness("B") + steel(beta=b), True)
               for b in (1000, 50, 10, 5)],
              ["v", "area", "mu"]),
}

PANELS = {
    "v": ("transverse_free_surface_velocity_m_per_s",
          "transverse free-surface velocity (m/s)"),
    "u": ("normal_free_surface_velocity_m_per_s",
          "normal free-surface velocity (m/s)"),
    "area": ("contact_area_percent_target", "effective contact area (%)"),
    "mu": ("effective_friction_target",
           "effective friction coefficient $\\mu_{eff} = |\\tau|/\\sigma_n$"),
    "cracks": ("cracked_fraction_failed",
               "failed grain-boundary length fraction"),
}


def slug(label):
    keep = "".join(c if c.isalnum() else "_" for c in label.split("(")[0])
    return "_".join(p for p in keep.split("_") if p) or "case"


def seed_text(k):
    # Later "set"s override the included profile's seeds.
    return ("subsection Geometry\n  subsection Roughness\n"
            f"    subsection Specimen bottom\n      set Seed = {2 * k - 1}\n"
            "    end\n"
            f"    subsection Target top\n      set Seed = {2 * k}\n    end\n"
            "  end\nend\n")


def executable():
    if os.environ.get("GRAINSHEAR"):
        return os.environ["GRAINSHEAR"]
    build = os.environ.get("GRAINSHEAR_BUILD", os.path.join(SOURCE, "build"))
    return os.path.join(build, "grainshear")


def write_prm(directory, text, end_time, adaptive_levels=0, surface_layer=0.):
    os.makedirs(directory, exist_ok=True)
    prm = os.path.join(directory, "run.prm")
    with open(os.path.join(SOURCE, "prm", "friction_cell.prm")) as f:
        base = f.read()
    extra = text
    if end_time:
        extra += ("subsection Solver\n  subsection Time stepping\n"
                  f"    set End time = {end_time}\n  end\nend\n")
    if adaptive_levels > 0:
        extra += ("subsection Solver\n  subsection Mesh refinement\n"
                  "    set Adaptive = true\n"
                  f"    set Maximum levels = {adaptive_levels}\n"
                  f"    set Surface layer = {surface_layer}\n  end\nend\n")
    extra += ("subsection Output\n"
              f"  set Directory = {os.path.join(directory, 'output')}\n"
              "  set Progress interval = 0\n  set Print timings = false\n"
              "end\n")
    with open(prm, "w") as f:
        f.write(base + "\n# paper_study.py\n" + extra)
    return prm


def run_one(job):
    directory, prm, np = job
    log = os.path.join(directory, "run.log")
    start = time.time()
    command = ["mpirun", "-np", str(np), executable(), "--overwrite", prm]
    with open(log, "w") as out:
        code = subprocess.call(command, stdout=out, stderr=subprocess.STDOUT)
    return directory, code, time.time() - start


def figures(h):
    """The figures of merit of one run (NaN past its end)."""
    v = "transverse_free_surface_velocity_m_per_s"
    t_end = h["time_us"][-1]
    result = {}
    for t0, t1 in [(0.1, 0.3), (0.3, 0.6), (0.6, 1.0)]:
        result[f"v {t0}-{t1}"] = (window_mean(h, v, t0, t1) if t_end >= t1 - 1e-9
                                  else float("nan"))
    first = result["v 0.1-0.3"]
    result["decay"] = result["v 0.6-1.0"] / first if first else float("nan")
    result["v peak"] = max(h[v])
    result["t peak"] = h["time_us"][h[v].index(result["v peak"])]
    result["u 0.1-end"] = window_mean(h, "normal_free_surface_velocity_m_per_s",
                                      0.1, t_end)
    result["area"] = window_mean(h, "contact_area_percent_target", 0.1, t_end)
    result["mu"] = window_mean(h, "effective_friction_target", 0.1, t_end)
    result["plastic work"] = h["plastic_work_J_per_m"][-1]
    result["T max"] = max(h["max_temperature_target_K"])
    result["cracks"] = h["cracked_fraction_failed"][-1]
    return result


COLUMNS = [("v 0.1-0.3", "v_fs 0.1-0.3 µs (m/s)", "{:.1f}"),
           ("v 0.3-0.6", "0.3-0.6", "{:.1f}"),
           ("v 0.6-1.0", "0.6-1", "{:.1f}"),
           ("decay", "ratio 0.6-1 / 0.1-0.3", "{:.2f}"),
           ("v peak", "peak v_fs (m/s)", "{:.1f}"),
           ("t peak", "at (µs)", "{:.2f}"),
           ("u 0.1-end", "u_fs after 0.1 (m/s)", "{:.1f}"),
           ("area", "contact area after 0.1 (%)", "{:.1f}"),
           ("mu", "μ_eff after 0.1", "{:.3f}"),
           ("plastic work", "W_p end (J/m)", "{:.4f}"),
           ("T max", "max T steel (K)", "{:.0f}"),
           ("cracks", "failed GB fraction end", "{:.3f}")]


def table(study, variants, results, seeds, walls):
    lines = [f"{STUDIES[study][0]}; {seeds} seed(s) per variant, "
             "mean (min-max over seeds)", "",
             "| variant | " + " | ".join(c[1] for c in COLUMNS) + " | wall (s) |",
             "|---" * (len(COLUMNS) + 2) + "|"]
    for label, runs in zip(variants, results):
        cells = []
        for key, _, fmt in COLUMNS:
            values = [figures(h)[key] for h in runs]
            mean = sum(values) / len(values)
            cell = fmt.format(mean)
            if len(values) > 1:
                cell += " (" + fmt.format(min(values)) + "-" + fmt.format(max(values)) + ")"
            cells.append(cell)
        wall = walls.get(label)
        lines.append(f"| {label} | " + " | ".join(cells) +
                     (f" | {wall:.0f} |" if wall is not None else " | - |"))
    return "\n".join(lines) + "\n"


def plot(study, variants, results, png):
    plt = pyplot("paper_study", sys.argv, ["--replot"])
    panels = STUDIES[study][2]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6),
                             squeeze=False)
    for ax, panel in zip(axes[0], panels):
        key, ylabel = PANELS[panel]
        for (label, runs), color in zip(zip(variants, results),
                                        plt.rcParams["axes.prop_cycle"].by_key()["color"]):
            n = min(len(h["time_us"]) for h in runs)
            t = runs[0]["time_us"][:n]
            values = [[h[key][i] for h in runs] for i in range(n)]
            mean = [sum(v) / len(v) for v in values]
            ax.plot(t, mean, color=color, lw=1.2, label=label)
            if len(runs) > 1:
                ax.fill_between(t, [min(v) for v in values],
                                [max(v) for v in values], color=color, alpha=0.2)
        ax.set_xlabel("time (µs)")
        ax.set_ylabel(ylabel)
        ax.grid(True, lw=0.3)
        if panel == "area":
            ax.set_ylim(0, 105)
        if panel == "mu":
            ax.set_ylim(bottom=0)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(STUDIES[study][0] + " — friction cell, V0 = 148 m/s, α = 18°",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"paper_study: wrote {png}")


def main(argv):
    args = argv[1:]
    if not args or args[0] in ("-h", "--help") or args[0] not in STUDIES:
        print(__doc__)
        return 0 if args and args[0] in ("-h", "--help") else 2
    study = args[0]
    options = {"--end-time": "", "--np": "2", "--jobs": "1", "--seeds": "1",
               "--adaptive": "0", "--surface-layer": "5",
               "--out": "output/paper", "--png": ""}
    replot = "--replot" in args
    rest = [a for a in args[1:] if a != "--replot"]
    while rest:
        if rest[0] not in options or len(rest) < 2:
            print(f"paper_study: unknown or incomplete option {rest[0]}")
            return 2
        options[rest[0]] = rest[1]
        rest = rest[2:]
    seeds = int(options["--seeds"])
    out = os.path.abspath(os.path.join(options["--out"], study))
    png = options["--png"] or out + ".png"
    title, cases, _ = STUDIES[study]

    # The runs: variant x seed (a flat case has no roughness to seed).
    jobs, layout = [], []
    for label, text, seeded in cases:
        directories = []
        for k in range(1, (seeds if seeded else 1) + 1):
            directory = os.path.join(out, slug(label), f"seed-{k}")
            prm = write_prm(directory, text + (seed_text(k) if seeded else ""),
                            options["--end-time"], int(options["--adaptive"]),
                            float(options["--surface-layer"]))
            jobs.append((directory, prm, int(options["--np"])))
            directories.append(directory)
        layout.append((label, directories))

    walls = {}
    if not replot:
        start = time.time()
        print(f"paper_study: {title}: {len(jobs)} run(s) of {options['--np']} "
              f"rank(s), {options['--jobs']} at a time, into {out}")
        failed = []
        with concurrent.futures.ThreadPoolExecutor(int(options["--jobs"])) as pool:
            for directory, code, wall in pool.map(run_one, jobs):
                print(f"paper_study: {os.path.relpath(directory, out)}: exit "
                      f"{code}, {wall:.0f} s wall", flush=True)
                if code != 0:
                    failed.append(directory)
                for label, directories in layout:
                    if directory in directories:
                        walls[label] = walls.get(label, 0.) + wall
        print(f"paper_study: {study} took {time.time() - start:.0f} s wall")
        if failed:
            print("paper_study: failed runs (see their run.log): " + ", ".join(failed))
            return 1

    results = []
    for label, directories in layout:
        runs = [read_histories(os.path.join(d, "output", "histories.csv")) for d in directories]
        if any(r is None for r in runs):
            print(f"paper_study: {label}: no histories (run it first)")
            return 1
        results.append(runs)
    labels = [label for label, _ in layout]
    text = table(study, labels, results, seeds, walls)
    if not is_fallback_run():
        print(text)
        with open(out + ".md", "w") as f:
            f.write(text)
    plot(study, labels, results, png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
