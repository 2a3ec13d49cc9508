// Adaptive refinement of the anvils (Solver/Mesh refinement, doc/adaptivity.md)
// against its two bounds on one case: the initial mesh throughout
// ("coarse"), and the anvils refined everywhere to Maximum levels at t = 0
// ("uniform", the reference). For each: mean and largest cell count,
// steps, wall time, the L1 distance of the free-surface velocity histories
// to the uniform run (relative to its L1 norm), of the samples and at a
// time resolution (Output::at_time_resolution), the energy balance and the
// remeshing energy; for the adaptive run also the wall time of one
// adaptation against one step, and the load imbalance (largest over mean
// rank load, a steel cell that flows weighing Plastic cell weight) just
// before each adaptation and just after it (repartitioned).
//
// Usage: benchmark_adaptivity FILE.prm [end time (us)] [histories.csv]
//                             [resolution (ns), default 10]
// With a third argument the rear free-surface velocities of the three runs
// are also written to that file, one row per history time ("-": none).
// FILE.prm's Solver/Mesh refinement sets the adaptive run (Adaptive is
// switched on and off here); its Output is replaced by a quiet one.
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <grainshear/geometry/stack.h>
#include <grainshear/output/history_comparison.h>
#include <grainshear/parameters/run_parameters.h>
#include <grainshear/solver/time_loop.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace
{
  using namespace GrainShear;
  using Rows  = std::vector<Output::HistoryRow>;
  using Clock = std::chrono::steady_clock;

  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  struct Result
  {
    Rows         rows;
    unsigned int steps         = 0;
    double       wall          = 0;
    double       step_wall     = 0; ///< per step, adaptations excluded
    double       adapt_wall    = 0; ///< per adaptation
    unsigned int n_adaptations = 0;
    double       imbalance_before = 0, imbalance_after = 0; ///< means
  };

  /// Largest rank load over the mean (collective).
  double
  imbalance(const Solver::TimeLoop &loop, const double plastic_weight)
  {
    const auto &cells = loop.dof_tables().active_cells;
    double      load  = 0;
    for (unsigned int c = 0; c < cells.size(); ++c)
      load += (cells[c]->material_id() != Geometry::Body::specimen &&
               loop.bulk_force().max_plastic_strain_rate(c) > 0) ?
                plastic_weight :
                1.;
    const auto all = dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, load);
    double     sum = 0, max = 0;
    for (const double l : all)
      {
        sum += l;
        max = std::max(max, l);
      }
    return max / (sum / all.size());
  }

  enum class Variant
  {
    coarse,
    adaptive,
    uniform
  };

  Result
  run(const std::string &text, const Variant variant, const double end_time_us)
  {
    dealii::ParameterHandler  prm;
    Parameters::RunParameters run;
    Parameters::read_parameter_string(
      text + "subsection Solver\n subsection Mesh refinement\n  set Adaptive = " +
        (variant == Variant::adaptive ? "true" : "false") +
        "\n end\n subsection Time stepping\n  set End time = " +
        std::to_string(end_time_us) +
        "\n end\nend\nsubsection Output\n set Directory = benchmark_adaptivity\n"
        " set Field format = none\n set Progress interval = 0\n"
        " set Print timings = false\n set Overwrite = true\nend\n",
      prm,
      run);
    std::ostringstream quiet;
    Solver::TimeLoop   loop(run, MPI_COMM_WORLD, quiet);
    loop.setup();
    if (variant == Variant::adaptive)
      loop.refine_surface_layer();
    if (variant == Variant::uniform)
      for (unsigned int l = 0; l < run.mesh_refinement.max_levels; ++l)
        loop.adapt_mesh(
          [](unsigned int) { return Solver::RefinementDecision::refine; });

    // The time loop's stepping without its outputs, so that the
    // adaptations can be timed on their own.
    Result       r;
    const double end          = 1e-6 * end_time_us;
    const double history_dt   = 1e-6 * run.output.history_interval_us;
    double       next_history = 0;
    const auto   start        = Clock::now();
    while (true)
      {
        if (loop.time() >= next_history - 1e-3 * loop.time_step().dt)
          {
            r.rows.push_back(loop.measure());
            next_history += history_dt;
          }
        if (loop.time() >= end - 1e-3 * loop.time_step().dt)
          break;
        loop.advance();
        ++r.steps;
        if (variant == Variant::adaptive &&
            loop.step_number() % run.mesh_refinement.interval == 0)
          {
            const double before =
              imbalance(loop, run.mesh_refinement.plastic_cell_weight);
            MPI_Barrier(MPI_COMM_WORLD);
            const auto t0 = Clock::now();
            if (loop.adapt_mesh())
              {
                MPI_Barrier(MPI_COMM_WORLD);
                r.adapt_wall += seconds_since(t0);
                ++r.n_adaptations;
                r.imbalance_before += before;
                r.imbalance_after +=
                  imbalance(loop, run.mesh_refinement.plastic_cell_weight);
              }
          }
      }
    r.wall = seconds_since(start);
    r.step_wall = (r.wall - r.adapt_wall) / r.steps;
    if (r.n_adaptations > 0)
      {
        r.adapt_wall /= r.n_adaptations;
        r.imbalance_before /= r.n_adaptations;
        r.imbalance_after /= r.n_adaptations;
      }
    return r;
  }

  /// The L1 distance of a rear velocity history from the reference's, at
  /// time resolution @p resolution (s; 0: the samples).
  double
  relative_l1(const Rows  &a,
              const Rows  &reference,
              const bool   transverse,
              const double resolution)
  {
    const std::size_t   n = std::min(a.size(), reference.size());
    std::vector<double> t(n), va(n), vr(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        t[i]  = reference[i].time;
        va[i] = transverse ? a[i].transverse_velocity_rear :
                             a[i].normal_velocity_rear;
        vr[i] = transverse ? reference[i].transverse_velocity_rear :
                             reference[i].normal_velocity_rear;
      }
    return Output::relative_l1_distance(
      Output::at_time_resolution(t, va, resolution),
      Output::at_time_resolution(t, vr, resolution));
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 2)
    {
      std::cerr << "Usage: benchmark_adaptivity FILE.prm [end time (us)] "
                   "[histories.csv]\n";
      return 1;
    }
  std::ifstream      in(argv[1]);
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty())
    {
      std::cerr << "benchmark_adaptivity: cannot read " << argv[1] << "\n";
      return 1;
    }
  double end_time_us = 0.05;
  if (argc > 2)
    end_time_us = std::stod(argv[2]);
  const double resolution_ns = (argc > 4) ? std::stod(argv[4]) : 10.;

  const Result uniform  = run(text.str(), Variant::uniform, end_time_us);
  const Result adaptive = run(text.str(), Variant::adaptive, end_time_us);
  const Result coarse   = run(text.str(), Variant::coarse, end_time_us);

  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    return 0;
  std::cout << "case " << argv[1] << " to " << end_time_us << " us on "
            << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
            << " rank(s)\n"
            << std::setprecision(4);
  std::cout << "L1 distance to the uniform run of the samples and at a time "
               "resolution of "
            << resolution_ns << " ns (normal, transverse)\n";
  std::cout << "variant   cells(mean) cells(max)  steps  wall(s)  ms/step  "
               "L1 normal  L1 transverse  L1 n (res.)  L1 t (res.)  "
               "balance/E0  remeshing/E0\n";
  for (const auto &[name, r] : {std::pair<const char *, const Result &>{"uniform", uniform},
                                {"adaptive", adaptive},
                                {"coarse", coarse}})
    {
      double sum = 0, max = 0, worst = 0;
      for (const auto &row : r.rows)
        {
          const double n = row.n_cells[0] + row.n_cells[1] + row.n_cells[2];
          sum += n;
          max   = std::max(max, n);
          worst = std::max(worst, std::abs(row.energy_balance_error));
        }
      const double E0 = r.rows.front().kinetic_energy;
      std::cout << std::left << std::setw(10) << name << std::right
                << std::setw(11) << sum / r.rows.size() << std::setw(11) << max
                << std::setw(7) << r.steps << std::setw(9) << r.wall
                << std::setw(9) << 1e3 * r.step_wall << std::setw(11)
                << relative_l1(r.rows, uniform.rows, false, 0.) << std::setw(15)
                << relative_l1(r.rows, uniform.rows, true, 0.) << std::setw(13)
                << relative_l1(r.rows, uniform.rows, false, 1e-9 * resolution_ns)
                << std::setw(13)
                << relative_l1(r.rows, uniform.rows, true, 1e-9 * resolution_ns)
                << std::setw(12)
                << worst / E0 << std::setw(14)
                << r.rows.back().remeshing_energy / E0 << "\n";
    }
  std::cout << "adaptive: " << adaptive.n_adaptations << " adaptations of "
            << 1e3 * adaptive.adapt_wall << " ms each = "
            << adaptive.adapt_wall / adaptive.step_wall
            << " steps; load imbalance (max/mean) before an adaptation "
            << adaptive.imbalance_before << ", after " << adaptive.imbalance_after
            << "\n";
  if (argc > 3 && std::string(argv[3]) != "-")
    {
      std::ofstream csv(argv[3]);
      csv << "time_us";
      for (const char *name : {"uniform", "adaptive", "coarse"})
        csv << "," << name << "_normal_m_per_s," << name
            << "_transverse_m_per_s";
      csv << "\n" << std::setprecision(8);
      const std::size_t n = std::min(
        {uniform.rows.size(), adaptive.rows.size(), coarse.rows.size()});
      for (std::size_t i = 0; i < n; ++i)
        {
          csv << 1e6 * uniform.rows[i].time;
          for (const Result *r : {&uniform, &adaptive, &coarse})
            csv << "," << r->rows[i].normal_velocity_rear << ","
                << r->rows[i].transverse_velocity_rear;
          csv << "\n";
        }
    }
  return 0;
}
