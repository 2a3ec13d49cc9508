#ifndef grainshear_output_run_summary_h
#define grainshear_output_run_summary_h

#include <grainshear/output/histories.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace GrainShear
{
  namespace Output
  {
    /// What the time loop knows of a run besides its history rows.
    struct RunFacts
    {
      double initial_time_step = 0; ///< Δt of the reference mesh (s)
      double final_time_step   = 0; ///< Δt at the end (s)
      /// Why the run stopped early (the stop's diagnostic), empty if it
      /// reached its end time or step limit.
      std::string stop_reason;
      /// Further "name = value" lines of parts of the run that only some
      /// runs have (the cooling pre-step), written as given, last.
      std::vector<std::pair<std::string, double>> more;
      /// Whether the mesh may adapt (Solver/Mesh refinement): the cell
      /// counts are then written even if the first history row already
      /// has the final mesh (a surface layer refined before the first step).
      bool adaptive_mesh = false;
    };

    /**
     * The run summary (Output/Summary file): the figures of merit of a run,
     * one "name = value" per line, 4 significant digits, computed from the
     * history rows. Energies are given relative to E0, the total energy of
     * the first row (kinetic + stored + cohesive, minus the half-kick
     * term), in percent. The "never above" figures are maxima over the
     * rows: max contact work ≤ 0 says frictionless contact never created
     * energy; max (E_kin + E_stored − E0 − W_boundary) ≤ 0 that no
     * mechanism did. Meant for parameter sweeps and for the test suite,
     * which compares it with numdiff.
     */
    void
    write_run_summary(std::ostream                  &out,
                      const std::vector<HistoryRow> &rows,
                      const RunFacts                &facts);
  } // namespace Output
} // namespace GrainShear

#endif
