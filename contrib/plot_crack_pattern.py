#!/usr/bin/env python3
"""Draw GrainShear's crack pattern: the grain-boundary facets of the last
cohesive-NNNNN.vtu of a run directory, coloured by state and damage.

Usage: plot_crack_pattern.py RUN_DIRECTORY_OR_VTU [OUTPUT.png] [--warp FACTOR]

Reads the ASCII VTU that Physics::CohesiveForce::write_crack_pattern()
writes (one line element per facet, reference coordinates; cell data
damage = D/G_IC, status 0 intact / 1 softening / 2 failed; point vector
"displacement" of the facet mid-surface). Every facet is drawn, so the
grains are outlined by the intact boundaries (thin grey); softening facets
are coloured by damage, failed ones drawn thick in red. --warp draws the
facets at X + FACTOR u (default 0: reference configuration).

Needs the standard library and matplotlib. If the python3 running it has no
matplotlib, it re-runs itself with Debian's /usr/bin/python3 (as
contrib/python_with_matplotlib.sh finds it).
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainshear_plotting import pyplot  # noqa: E402


def last_vtu(path):
    if os.path.isdir(path):
        files = sorted(glob.glob(os.path.join(path, "cohesive-*.vtu")))
        if not files:
            sys.exit(f"plot_crack_pattern: no cohesive-*.vtu in {path} "
                     "(a polycrystal run with Output/Field format != none)")
        return files[-1]
    return path


def read_vtu(path):
    """Points, line connectivity and the point/cell data arrays by name."""
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    if piece is None:
        sys.exit(f"plot_crack_pattern: {path} is not an UnstructuredGrid VTU")

    def values(array):
        if array.get("format", "ascii") != "ascii":
            sys.exit(f"plot_crack_pattern: {path}: only ASCII DataArrays are read")
        return [float(x) for x in (array.text or "").split()]

    pts = values(piece.find("Points/DataArray"))
    points = [(pts[i], pts[i + 1]) for i in range(0, len(pts), 3)]
    cells = {a.get("Name"): values(a) for a in piece.find("Cells")}
    conn = [int(x) for x in cells["connectivity"]]
    offsets = [int(x) for x in cells["offsets"]]
    lines, start = [], 0
    for end in offsets:
        if end - start != 2:
            sys.exit(f"plot_crack_pattern: {path}: a cell is not a line")
        lines.append((conn[start], conn[start + 1]))
        start = end
    def arrays(name):
        node = piece.find(name)
        return {} if node is None else {a.get("Name"): values(a) for a in node}

    point_data = arrays("PointData")
    cell_data = arrays("CellData")
    return points, lines, point_data, cell_data


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    args, warp = [], 0.0
    i = 1
    while i < len(argv):
        if argv[i] == "--warp" and i + 1 < len(argv):
            warp = float(argv[i + 1])
            i += 2
        else:
            args.append(argv[i])
            i += 1
    vtu = last_vtu(args[0])
    output = args[1] if len(args) > 1 else "crack_pattern.png"
    points, lines, point_data, cell_data = read_vtu(vtu)
    status = [int(s) for s in cell_data["status"]]
    damage = cell_data["damage"]
    disp = point_data.get("displacement")
    if warp and disp:
        points = [(x + warp * disp[3 * k], y + warp * disp[3 * k + 1])
                  for k, (x, y) in enumerate(points)]

    plt = pyplot("plot_crack_pattern", argv)
    from matplotlib.collections import LineCollection
    um = 1e6
    seg = [[(points[a][0] * um, points[a][1] * um),
            (points[b][0] * um, points[b][1] * um)] for a, b in lines]
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    groups = {s: [k for k, v in enumerate(status) if v == s] for s in (0, 1, 2)}
    ax.add_collection(LineCollection([seg[k] for k in groups[0]],
                                     colors="0.6", linewidths=0.6))
    soft = LineCollection([seg[k] for k in groups[1]], cmap="viridis",
                          linewidths=1.6)
    soft.set_array([damage[k] for k in groups[1]])
    soft.set_clim(0.0, 1.0)
    ax.add_collection(soft)
    ax.add_collection(LineCollection([seg[k] for k in groups[2]],
                                     colors="red", linewidths=2.2))
    xs = [p[0] * um for p in points]
    ys = [p[1] * um for p in points]
    ax.set_xlim(min(xs), max(xs))
    ax.set_ylim(min(ys), max(ys))
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    n = len(status)
    length = [((seg[k][1][0] - seg[k][0][0]) ** 2 +
               (seg[k][1][1] - seg[k][0][1]) ** 2) ** 0.5 for k in range(n)]
    total = sum(length)
    frac = {s: sum(length[k] for k in groups[s]) / total for s in (1, 2)}
    ax.set_title(f"{os.path.basename(vtu)}: {n} facets; softening "
                 f"{len(groups[1])} ({100 * frac[1]:.1f} %), failed "
                 f"{len(groups[2])} ({100 * frac[2]:.1f} %) of the length",
                 fontsize=9)
    fig.colorbar(soft, ax=ax, shrink=0.7,
                 label="damage D/G_IC of softening facets (failed: red)")
    fig.tight_layout()
    fig.savefig(output, dpi=130)
    print(f"plot_crack_pattern: {vtu} -> {output}: {n} facets, "
          f"{len(groups[1])} softening, {len(groups[2])} failed "
          f"({100 * frac[2]:.2f} % of {total:.1f} µm failed)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
