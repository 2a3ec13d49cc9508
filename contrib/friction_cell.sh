#!/usr/bin/env bash
# Sec. 3 friction cell (prm/friction_cell.prm): runs the rough frictionless
# contact case and its bonded, flat variant on 2 MPI ranks into
# OUT/contact and OUT/bonded, then plots doc/friction_cell.png
# (contrib/plot_friction_cell.py). See doc/friction_cell.md.
#
# Usage: contrib/friction_cell.sh [END_TIME_US] [OUT]
#   END_TIME_US  simulated time (default: the file's 1 us)
#   OUT          output directory (default: output/friction_cell)
# Environment: GRAINSHEAR (the executable; default $GRAINSHEAR_BUILD/grainshear
# from contrib/environment.sh), NP (ranks, default 2), PNG (figure path).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source="$(dirname "$here")"
source "$here/environment.sh"
exe="${GRAINSHEAR:-$GRAINSHEAR_BUILD/grainshear}"
np="${NP:-2}"
end_time="${1:-}"
out="${2:-output/friction_cell}"
png="${PNG:-$source/doc/friction_cell.png}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# The two cases: the file itself, and the file with the interface bonded and
# both surfaces flat (later "set"s override earlier ones).
make_prm() { # case directory
  local name=$1 prm="$out/$1.prm"
  cp "$source/prm/friction_cell.prm" "$prm"
  {
    echo "subsection Output"
    echo "  set Directory = $out/$name"
    echo "end"
    if [ -n "$end_time" ]; then
      echo "subsection Solver"
      echo "  subsection Time stepping"
      echo "    set End time = $end_time"
      echo "  end"
      echo "end"
    fi
    if [ "$name" = bonded ]; then
      echo "subsection Geometry"
      echo "  subsection Stack"
      echo "    set Target interface = bonded"
      echo "  end"
      echo "  subsection Roughness"
      echo "    subsection Specimen bottom"
      echo "      set Model = none"
      echo "    end"
      echo "    subsection Target top"
      echo "      set Model = none"
      echo "    end"
      echo "  end"
      echo "end"
    fi
  } >>"$prm"
  echo "$prm"
}

for name in contact bonded; do
  prm=$(make_prm "$name")
  echo "friction_cell: $name -> $out/$name"
  start=$(date +%s)
  mpirun -np "$np" "$exe" --overwrite "$prm" | tee "$out/$name.log"
  echo "friction_cell: $name took $(( $(date +%s) - start )) s wall on $np ranks" | tee -a "$out/$name.log"
done

python3 "$here/plot_friction_cell.py" "$out/bonded/histories.csv" \
  "$out/contact/histories.csv" "$png"
