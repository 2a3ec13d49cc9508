// Helpers for the tests that run whole simulations in-process.
#ifndef grainshear_tests_simulation_h
#define grainshear_tests_simulation_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <grainshear/output/histories.h>
#include <grainshear/parameters/run_parameters.h>
#include <grainshear/solver/time_loop.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace GrainShearTests
{
  /// Elastic (isotropic Hencky) anvils, for the checks against elastic
  /// wave theory (the default steel is thermo-viscoplastic).
  inline std::string
  elastic_steel()
  {
    return "subsection Materials\n subsection Steel\n  set Model = elastic\n"
           " end\nend\n";
  }

  /// Elastic steel everywhere: anvils and a "specimen" of the steel's
  /// elastic properties (Table 2).
  inline std::string
  steel_specimen()
  {
    return elastic_steel() +
           "subsection Materials\n subsection Ceramic\n  set Model = isotropic\n"
           "  set Young's modulus = 214.3\n  set Poisson's ratio = 0.299\n"
           "  set Density = 7861\n end\nend\n";
  }

  /// Quiet output: no fields, no progress, no timings (deterministic logs).
  inline std::string
  quiet_output(const std::string &directory, const double history_interval_us)
  {
    return "subsection Output\n set Directory = " + directory +
           "\n set Field format = none\n set Progress interval = 0\n"
           " set Print timings = false\n set History interval = " +
           std::to_string(history_interval_us) + "\nend\n";
  }

  /// The mean over the history rows of the cells of all bodies (of an
  /// adaptive run, whose cell count changes).
  inline double
  mean_cells(const std::vector<GrainShear::Output::HistoryRow> &rows)
  {
    double sum = 0;
    for (const auto &r : rows)
      sum += r.n_cells[0] + r.n_cells[1] + r.n_cells[2];
    return sum / rows.size();
  }

  /// A simulation set up (TimeLoop::setup()) from parameter text, with
  /// the parameters it refers to kept alive beside it; silent.
  struct Simulation
  {
    explicit Simulation(const std::string &prm_text)
    {
      GrainShear::Parameters::read_parameter_string(prm_text, prm, run);
      loop = std::make_unique<GrainShear::Solver::TimeLoop>(run,
                                                            MPI_COMM_WORLD,
                                                            log);
      loop->setup();
    }
    dealii::ParameterHandler                      prm;
    GrainShear::Parameters::RunParameters         run;
    std::ofstream                                 log{"/dev/null"};
    std::unique_ptr<GrainShear::Solver::TimeLoop> loop;
  };

  /// Run a whole simulation from parameter text; returns its history rows.
  /// @p inspect, if given, sees the finished simulation (fields, tables).
  inline std::vector<GrainShear::Output::HistoryRow>
  run_simulation(
    const std::string                  &prm_text,
    GrainShear::Solver::StableTimeStep *dt = nullptr,
    const std::function<void(const GrainShear::Solver::TimeLoop &)> &inspect = {})
  {
    Simulation simulation(prm_text);
    auto      &loop = *simulation.loop;
    loop.run();
    if (dt)
      *dt = loop.time_step();
    if (inspect)
      inspect(loop);
    return loop.histories();
  }

  /// Mean of f(row) over the rows with time in [t0, t1] (s).
  inline double
  window_mean(
    const std::vector<GrainShear::Output::HistoryRow>                   &rows,
    const std::function<double(const GrainShear::Output::HistoryRow &)> &f,
    const double                                                         t0,
    const double                                                         t1)
  {
    double sum = 0;
    int    n   = 0;
    for (const auto &r : rows)
      if (r.time >= t0 && r.time <= t1)
        {
          sum += f(r);
          ++n;
        }
    return sum / n;
  }

  /// First time (s, linearly interpolated) at which f(row) reaches @p level.
  inline double
  crossing_time(
    const std::vector<GrainShear::Output::HistoryRow>                   &rows,
    const std::function<double(const GrainShear::Output::HistoryRow &)> &f,
    const double                                                         level)
  {
    for (unsigned int i = 1; i < rows.size(); ++i)
      if (f(rows[i]) >= level && f(rows[i - 1]) < level)
        return rows[i - 1].time + (rows[i].time - rows[i - 1].time) *
                                    (level - f(rows[i - 1])) /
                                    (f(rows[i]) - f(rows[i - 1]));
    return NAN;
  }
} // namespace GrainShearTests

#endif
