#!/usr/bin/env bash
# Cost of the couplings beyond the bulk: cohesive grain boundaries and
# contact on rough surfaces, per step, on 1 and 2 ranks (build first:
# contrib/quickstart.sh). Case: 40 x 40 um polycrystal (2 um grains, h =
# 0.25 um) between 10 um steel layers, both interfaces contact with mesh-B-like
# roughness (lambda = 10 um), elastic steel, 200 steps. Prints the wall time
# per step of each stage from the solver's timer table.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/environment.sh"
cmake --build "$GRAINSHEAR_BUILD" --target grainshear -j "$GRAINSHEAR_JOBS" >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rough() {
  printf '  subsection %s\n   set Model = generated\n   set Mean peak spacing = 10\n   set Seed = %s\n  end\n' "$1" "$2"
}
cat > "$work/bench.prm" <<PRM
subsection Geometry
 subsection Stack
  set Width = 40
  set Specimen height = 40
  set Anvil layer height = 10
  set Element size = 0.25
  set Target interface = contact
  set Flyer interface = contact
  set Specimen mesh = polycrystal
 end
 subsection Polycrystal
  set Mean grain size = 2
  set Element size = 0.25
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
 subsection Grain boundaries
  set Initial stiffness = 1000
 end
end
subsection Solver
 subsection Time stepping
  set End time = 1
  set Maximum number of steps = 200
 end
end
subsection Output
 set Directory = $work/out
 set Field format = none
 set Progress interval = 0
 set Print timings = true
end
PRM
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(date -u +%F)"
for n in 1 2; do
  mpirun -np "$n" "$GRAINSHEAR_BUILD/grainshear" --overwrite "$work/bench.prm" > "$work/log$n"
  cells=$(sed -n 's/^Mesh: \([0-9]*\) cells.*/\1/p' "$work/log$n")
  facets=$(sed -n 's/^Grain boundaries: \([0-9]*\) facets.*/\1/p' "$work/log$n")
  nodes=$(sed -n 's/^Contact: .* \([0-9]*\) surface nodes.*/\1/p' "$work/log$n")
  echo "ranks $n: $cells cells, $facets grain-boundary facets, $nodes contact surface nodes (the first collective after a stage, the contact ghost update, also absorbs the load imbalance of the stages before it)"
  # Timer rows: | Section | calls | wall time | % |; per step = wall / 200.
  awk -F'|' -v cells="$cells" -v facets="$facets" '
    /^\| (Bulk - internal forces|Grain boundaries|Contact - search|Solver - update)/ {
      gsub(/^ +| +$/, "", $2); gsub(/[ s]/, "", $4);
      printf "  %-36s %8.3f ms/step\n", $2, 1e3 * $4 / 200 }' "$work/log$n"
done
