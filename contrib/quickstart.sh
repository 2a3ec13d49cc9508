#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build (Release) and run the
# default example on 2 MPI ranks; writes output/default/histories.csv,
# fields and output/default/histories.png.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/environment.sh"
bash "$GRAINSHEAR_SOURCE/contrib/install_dependencies.sh"
grainshear_build
cd "$GRAINSHEAR_SOURCE"
mpirun -np 2 "$GRAINSHEAR_BUILD/grainshear" --overwrite prm/default.prm
python=$(bash contrib/python_with_matplotlib.sh) ||
  { echo "quickstart: no python3 with matplotlib found"; exit 1; }
"$python" contrib/plot_histories.py output/default/histories.csv output/default/histories.png
