#!/usr/bin/env bash
# Weak scaling of the communication volume: a polycrystal friction-cell-like
# stack whose width grows with the number of ranks (20 um per rank; 20 um
# specimen of 2 um grains, h = 0.5 um, between 10 um steel layers, contact
# with lambda = 10 um roughness on both interfaces) on 1, 2, 4, 8 ranks
# (oversubscribed on a small machine: only the setup is run, the figures are
# counts, not times). Prints per rank the bytes one step moves through the
# ghost exchanges of the displacement vector (received + sent, 8 bytes per
# ghost and per import entry of the partitioner, times the exchanges of a
# step: u, v, f, the contact and tie corrections as the time loop does
# them), the same for the cell neighbourhood alone (what the couplings'
# extra ghosts add is the difference; the grain boundaries' extras alone are
# shown too, the contact's are the rest), and the bytes each rank receives in
# the couplings' setup exchanges (gathers / some_to_some of the collects).
# Build first (contrib/quickstart.sh). Usage: benchmark_exchange.sh [RANKS...]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/environment.sh"
cmake --build "$GRAINSHEAR_BUILD" --target grainshear -j "$GRAINSHEAR_JOBS" >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
ranks=("${@:-1 2 4 8}")
# End time (us): it bounds the sliding the contact band allows for (twice
# the impact speed times it); END_TIME=1 makes the band the whole surfaces,
# the redundancy route every rank had before the band.
end_time="${END_TIME:-0.02}"
# MESH=structured: the same stack with a structured specimen (no grain
# boundaries), whose partition gives each rank an x-compact part of the
# surfaces; the polycrystal's grains are separate components of the coarse
# mesh, which p4est's tree order (deal.II's reorder_hierarchical) takes class
# by class, so some ranks' parts of a surface are spread over the width
# (doc/benchmarks.md, "Communication volume").
mesh="${MESH:-polycrystal}"
rough() {
  printf '  subsection %s\n   set Model = generated\n   set Mean peak spacing = 10\n   set Seed = %s\n  end\n' "$1" "$2"
}
printf '| ranks | width (um) | cells | bytes/step per rank, max (mean) | cell neighbourhood only | with the grain-boundary extras only | setup bytes received per rank, max (mean) |\n'
printf '| ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n'
for n in ${ranks[@]}; do
  width=$((20 * n))
  cat > "$work/bench$n.prm" <<PRM
subsection Geometry
 subsection Stack
  set Width = $width
  set Specimen height = 20
  set Anvil layer height = 10
  set Element size = 0.5
  set Target interface = contact
  set Flyer interface = contact
  set Specimen mesh = $mesh
 end
 subsection Polycrystal
  set Mean grain size = 2
  set Element size = 0.5
 end
 subsection Roughness
$(rough "Target top" 1)
$(rough "Specimen bottom" 2)
$(rough "Specimen top" 3)
$(rough "Flyer bottom" 4)
 end
end
subsection Materials
 subsection Steel
  set Model = elastic
 end
end
subsection Solver
 subsection Time stepping
  set End time = $end_time
  set Maximum number of steps = 1
 end
end
subsection Output
 set Directory = $work/out$n
 set Field format = none
 set Progress interval = 0
end
PRM
  mpirun -np "$n" "$GRAINSHEAR_BUILD/grainshear" --overwrite "$work/bench$n.prm" > "$work/log$n"
  cells=$(sed -n 's/^Mesh: \([0-9]*\) cells.*/\1/p' "$work/log$n")
  sed -n 's/^Ghost exchange: .*received: *//p' "$work/log$n" | tr ' ' '\n' | awk -F/ \
    -v n="$n" -v w="$width" -v cells="$cells" '
    NF == 4 { k++; a += $1; b += $2; g += $3; c += $4;
              if ($1 > ma) ma = $1; if ($2 > mb) mb = $2; if ($3 > mg) mg = $3; if ($4 > mc) mc = $4 }
    END { printf "| %d | %d | %d | %d (%d) | %d (%d) | %d (%d) | %d (%d) |\n",
                 n, w, cells, ma, a / k, mb, b / k, mg, g / k, mc, c / k }'
done
