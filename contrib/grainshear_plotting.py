"""Shared by the plotting scripts of contrib/: reading histories.csv and
finding a matplotlib.

pyplot(name, argv): matplotlib.pyplot with the Agg backend. If the python3
running the script has no matplotlib (the one on PATH here is a separate
build that does not see Debian's packages), the script is run again, once,
under Debian's /usr/bin/python3 (python3-matplotlib) with the same
arguments plus `extra`; the environment variable GRAINSHEAR_PLOT_FALLBACK
marks that second run. Exits with a message naming the package if neither
has it.
"""
import csv
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def read_histories(path):
    """Columns of histories.csv as lists of floats (comment lines skipped:
    the first line, "# GrainShear ...", says which code and parameters
    made the file); None if the file has no data rows."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else None


def window_mean(h, key, t0, t1):
    """Mean of column key over the rows with t0 <= time_us <= t1 (NaN if none)."""
    values = [v for t, v in zip(h["time_us"], h[key]) if t0 <= t <= t1]
    return sum(values) / len(values) if values else float("nan")


def is_fallback_run():
    return os.environ.get("GRAINSHEAR_PLOT_FALLBACK") == "1"


def pyplot(name, argv, extra=()):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        if (os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)
                and os.access(SYSTEM_PYTHON, os.X_OK) and not is_fallback_run()):
            env = dict(os.environ, GRAINSHEAR_PLOT_FALLBACK="1")
            # Not this python's site-packages: Debian's finds its own.
            env.pop("PYTHONPATH", None)
            env.pop("PYTHONHOME", None)
            sys.stdout.flush()
            os.execve(SYSTEM_PYTHON,
                      [SYSTEM_PYTHON, os.path.abspath(argv[0])] + list(argv[1:]) +
                      list(extra), env)
        sys.exit(f"{name}: matplotlib is missing "
                 "(Debian: apt-get install python3-matplotlib)")
