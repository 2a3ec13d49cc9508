// The polycrystal specimen runs of polycrystal_solver and
// polycrystal_extrinsic: no flyer, L = 8 um periodic, H = 20 um, 40 Voronoi
// grains of d = 2 um (seed 1, polycrystal element size 0.5 um) moving at V0
// onto an elastic steel target layer (H1 = 5 um) through a frictionless
// contact interface; isotropic ceramic, free specimen top, heat off.
#ifndef grainshear_tests_polycrystal_runs_h
#define grainshear_tests_polycrystal_runs_h

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "simulation.h"

namespace GrainShearTests
{
  /// Grain-boundary entries beyond those of polycrystal_run() (text of the
  /// subsection Materials/Grain boundaries).
  inline std::string
  polycrystal_run(const std::string &specimen_mesh,
                  const double       V0,
                  const double       T_max,
                  const double       k0,
                  const std::string &bottom,
                  const double       end_time_us,
                  const std::string &directory,
                  const std::string &grain_boundaries = "")
  {
    std::ostringstream s;
    s << "subsection Geometry\n subsection Stack\n  set Width = 8\n"
         "  set Specimen height = 20\n  set Anvil layer height = 5\n"
         "  set Element size = 0.5\n  set Maximum element size = 0.5\n"
         "  set Flyer = false\n  set Target interface = contact\n"
         "  set Specimen mesh = "
      << specimen_mesh
      << "\n end\n subsection Polycrystal\n  set Mean grain size = 2\n"
         "  set Element size = 0.5\n  set Seed = 1\n end\nend\n"
         "subsection Materials\n subsection Ceramic\n  set Model = isotropic\n"
         " end\n subsection Grain boundaries\n"
         "  set Strength distribution = fixed\n  set Maximum traction = "
      << T_max << "\n  set Fracture toughness = 1.7\n  set Initial stiffness = "
      << k0 << "\n" << grain_boundaries
      << " end\nend\n"
         "subsection Loading\n set Impact velocity = "
      << V0
      << "\n set Pressure-shear angle = 0\n set Top boundary = free\n"
         " set Bottom boundary = "
      << bottom
      << "\nend\nsubsection Physics\n subsection Heat\n  set Model = off\n"
         " end\nend\nsubsection Solver\n subsection Time stepping\n"
         "  set End time = "
      << end_time_us << "\n end\nend\n";
    return elastic_steel() + s.str() + quiet_output(directory, 1e-5);
  }
  /// @p x to @p digits significant digits (tiny values as 0), for outputs
  /// that must not see round-off.
  inline std::string
  rounded(const double x, const int digits = 3)
  {
    std::ostringstream s;
    s << std::setprecision(digits) << (std::abs(x) < 1e-30 ? 0. : x);
    return s.str();
  }

  /// Time (s) at which the rear velocity falls back through half its
  /// plateau (mean over 2-4 ns, returned in @p plateau).
  inline double
  release_arrival(const std::vector<GrainShear::Output::HistoryRow> &rows,
                  double                                            &plateau)
  {
    using Row = GrainShear::Output::HistoryRow;
    plateau   = window_mean(
      rows, [](const Row &r) { return r.normal_velocity_rear; }, 2e-9, 4e-9);
    return crossing_time(
      rows, [](const Row &r) { return -r.normal_velocity_rear; }, -0.5 * plateau);
  }
} // namespace GrainShearTests

#endif
