# Sourced by the quick-start scripts: build directory, parallelism and what
# Open MPI needs to run as root (containers, CI) and with more ranks than cores.
GRAINSHEAR_SOURCE="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
GRAINSHEAR_BUILD="${GRAINSHEAR_BUILD:-$GRAINSHEAR_SOURCE/build}"
GRAINSHEAR_JOBS="${GRAINSHEAR_JOBS:-$(nproc)}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Ranks that wait yield their core: ctest -j runs several MPI tests at once,
# and busy-waiting jobs that do not know of each other slow down tenfold.
export OMPI_MCA_mpi_yield_when_idle=1

grainshear_build() {
  cmake -S "$GRAINSHEAR_SOURCE" -B "$GRAINSHEAR_BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$GRAINSHEAR_BUILD" -j "$GRAINSHEAR_JOBS"
}
