// Adaptive refinement of the anvil against a uniformly fine anvil on the
// plastic plate impact the paper adapts for (Sec. 2.2.1): the small
// friction cell of tests/data/friction_cell_small.prm (rough frictionless
// contact of mesh B, the steel yields in the asperities at the interface;
// 1 um cells, two levels of 0.25 um), to 0.3 us on 2 ranks.
//
// Reference: the run with the whole anvil refined to 0.25 um at t = 0,
// whose rear velocity histories are stored in
// tests/data/friction_cell_small_uniform.csv (it takes 10 200 cells and
// about 150 s on 2 ranks; the command that writes it is in the case file).
// The comparison is made at a time resolution of 20 ns
// (Output::at_time_resolution): the samples carry ringing of periods up to
// about 20 ns whose phase changes with the mesh even between uniformly fine
// anvils (0.5 um against 0.25 um, transverse velocity: L1 0.28 of the
// samples, 0.10 at 10 ns, 0.071 at 20 ns, 0.059 at 30 ns, falling slowly
// beyond 20 ns; doc/adaptivity.md "The 1 % target"), so the samples' L1
// distance does not converge with h and cannot measure the adaptive mesh; at 20
// ns the paper's signal (its level and decay over hundreds of ns) is kept.
//
// Checks:
// - at_time_resolution against closed forms: a linear signal keeps its
//   values away from the ends, a sine whose period is the resolution
//   averages to 0;
// - the adaptive run (the plastic work rate, every 10 steps, with the
//   steel within Surface layer = 5 um of the contact refined from the
//   start, as the paper keeps "the layers near the contact surfaces"
//   small): its rear normal and transverse velocities within 1 % (L1 at
//   20 ns) of the uniform run, with at most 40 % of its cells on average;
// - the unrefined (coarse) run is far outside 1 % in the transverse
//   velocity, so the check above can fail;
// - where the cells are: the target's cells per level inside the layer and
//   below it at the end, and the share of the target's plastic power in
//   cells at the finest level (refinement where the plastic work rate is).
#include <deal.II/base/mpi.h>

#include <grainshear/geometry/stack.h>
#include <grainshear/output/history_comparison.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "simulation.h"
#include "tests.h"

namespace
{
  using namespace GrainShear;
  using Rows = std::vector<Output::HistoryRow>;

  constexpr double resolution = 20e-9; // s
  constexpr double layer_um   = 5.;    // Surface layer of the adaptive run
  constexpr double interface  = 20e-6; // the target's top (m)

  std::string
  case_text()
  {
    std::ifstream      file(std::string(GRAINSHEAR_SOURCE_DIR) +
                       "/tests/data/friction_cell_small.prm");
    std::ostringstream text;
    text << file.rdbuf();
    AssertThrow(!text.str().empty(),
                dealii::ExcMessage(
                  "cannot read tests/data/friction_cell_small.prm"));
    return text.str();
  }

  std::string
  parameters(const bool adaptive)
  {
    return case_text() + "subsection Solver\n subsection Mesh refinement\n" +
           "  set Adaptive = " + (adaptive ? "true" : "false") +
           "\n  set Surface layer = " + std::to_string(layer_um) +
           "\n end\nend\n" +
           GrainShearTests::quiet_output(adaptive ? "output_adaptive" :
                                                    "output_coarse",
                                         0.002);
  }

  struct Reference
  {
    std::vector<double> time, normal, transverse;
  };

  /// The uniform run's rear velocities (time_us, normal, transverse).
  Reference
  read_reference()
  {
    std::ifstream file(std::string(GRAINSHEAR_SOURCE_DIR) +
                       "/tests/data/friction_cell_small_uniform.csv");
    Reference     r;
    std::string   line;
    while (std::getline(file, line))
      {
        if (line.empty() || line[0] == '#' || line[0] == 't')
          continue;
        std::istringstream in(line);
        double             t, n, v;
        char               comma;
        in >> t >> comma >> n >> comma >> v;
        r.time.push_back(1e-6 * t);
        r.normal.push_back(n);
        r.transverse.push_back(v);
      }
    AssertThrow(r.time.size() > 100,
                dealii::ExcMessage(
                  "tests/data/friction_cell_small_uniform.csv: "
                  "too few rows"));
    return r;
  }

  /// L1 distance at the resolution, over the reference's times.
  double
  distance(const Rows &rows, const Reference &ref, const bool transverse)
  {
    const std::size_t   n = std::min(rows.size(), ref.time.size());
    std::vector<double> t(ref.time.begin(), ref.time.begin() + n), a(n),
      b(transverse ? ref.transverse : ref.normal);
    b.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        // Rows are written at the first step past each 2 ns: the runs'
        // steps (0.01-0.04 ns) set how far apart their times are.
        AssertThrow(std::abs(rows[i].time - t[i]) < 0.1e-9,
                    dealii::ExcMessage("history times differ from the "
                                       "reference's"));
        a[i] = transverse ? rows[i].transverse_velocity_rear :
                            rows[i].normal_velocity_rear;
      }
    return Output::relative_l1_distance(
      Output::at_time_resolution(t, a, resolution),
      Output::at_time_resolution(t, b, resolution));
  }

  void
  check_time_resolution()
  {
    // Uneven samples over 0 ... 100 ns.
    std::vector<double> t, linear, sine;
    for (double s = 0; s <= 100e-9; s += (t.size() % 3 == 0 ? 1.3e-9 : 0.7e-9))
      {
        t.push_back(s);
        linear.push_back(3. + 2e9 * s);
        sine.push_back(std::sin(2. * M_PI * s / resolution));
      }
    const auto lin   = Output::at_time_resolution(t, linear, resolution);
    const auto sin   = Output::at_time_resolution(t, sine, resolution);
    double     e_lin = 0, e_sin = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] > 0.5 * resolution && t[i] < t.back() - 0.5 * resolution)
        {
          e_lin = std::max(e_lin, std::abs(lin[i] - linear[i]));
          e_sin = std::max(e_sin, std::abs(sin[i]));
        }
    // The trapezoidal rule on a sine sampled 8-14 times per period: the
    // average of the interpolant is within a few % of the amplitude of 0.
    dealii::deallog << "time resolution: linear signal kept (to 1e-12): "
                    << (e_lin < 1e-12) << ", sine of one period averaged to "
                    << e_sin << " (below 0.05: " << (e_sin < 0.05) << ")"
                    << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(3);
  check_time_resolution();

  const Reference reference = read_reference();

  // The adaptive run, kept to look at its mesh at the end.
  GrainShearTests::Simulation adaptive_simulation(parameters(true));
  auto                       &loop = *adaptive_simulation.loop;
  loop.run();
  const Rows adaptive = loop.histories();
  const Rows coarse   = GrainShearTests::run_simulation(parameters(false));

  // The uniform run: the coarse mesh with each anvil cell refined
  // Maximum levels times (4 children per level).
  const auto  &c0 = coarse.front().n_cells;
  const double children =
    std::pow(4., adaptive_simulation.run.mesh_refinement.max_levels);
  const double uniform_cells  = c0[1] + children * (c0[0] + c0[2]);
  const double cells_adaptive = GrainShearTests::mean_cells(adaptive);
  dealii::deallog << "cells: uniform " << uniform_cells << ", adaptive (mean) "
                  << cells_adaptive << ", coarse "
                  << GrainShearTests::mean_cells(coarse)
                  << "; adaptive / uniform " << cells_adaptive / uniform_cells
                  << ", at most 0.4: "
                  << (cells_adaptive / uniform_cells <= 0.4) << std::endl;

  const double an = distance(adaptive, reference, false),
               at = distance(adaptive, reference, true),
               cn = distance(coarse, reference, false),
               ct = distance(coarse, reference, true);
  dealii::deallog << "L1 at 20 ns to the uniform run, normal / transverse: "
                  << "adaptive " << an << " / " << at << ", coarse " << cn
                  << " / " << ct << std::endl;
  dealii::deallog << "adaptive within 1 %: " << (an < 0.01 && at < 0.01)
                  << ", coarse outside it (transverse): " << (ct > 0.01)
                  << std::endl;
  dealii::deallog << "rear transverse velocity at 0.3 us (m/s): uniform "
                  << reference.transverse.back() << ", adaptive "
                  << adaptive.back().transverse_velocity_rear << ", coarse "
                  << coarse.back().transverse_velocity_rear << std::endl;

  // Where the refinement is at the end (target cells by level, inside the
  // surface layer and below it; the plastic power by level).
  double      count[2][3] = {}, power[3] = {};
  const auto &cells = loop.dof_tables().active_cells;
  for (unsigned int c = 0; c < cells.size(); ++c)
    if (cells[c]->material_id() == Geometry::Body::target)
      {
        const unsigned int level = cells[c]->level();
        const bool inside = interface - cells[c]->center()[1] < 1e-6 * layer_um;
        count[inside ? 0 : 1][level] += 1;
        power[level] +=
          loop.bulk_force().cell_plastic_work_rate(c) * cells[c]->measure();
      }
  {
    double local[9];
    std::copy(&count[0][0], &count[0][0] + 6, local);
    std::copy(power, power + 3, local + 6);
    double global[9];
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local, 9),
                                MPI_COMM_WORLD,
                                dealii::ArrayView<double>(global, 9));
    std::copy(global, global + 6, &count[0][0]);
    std::copy(global + 6, global + 9, power);
  }
  dealii::deallog << "target cells at 0.3 us by level 0/1/2: in the layer "
                  << count[0][0] << "/" << count[0][1] << "/" << count[0][2]
                  << ", below it " << count[1][0] << "/" << count[1][1] << "/"
                  << count[1][2] << std::endl;
  const double total = power[0] + power[1] + power[2];
  dealii::deallog << "plastic power of the target (W/m): " << total
                  << ", share in level-2 cells " << power[2] / total
                  << std::endl;
  dealii::deallog << "energy balance / E0: "
                  << adaptive.back().energy_balance_error /
                       adaptive.front().kinetic_energy
                  << ", remeshing energy / E0 "
                  << adaptive.back().remeshing_energy /
                       adaptive.front().kinetic_energy
                  << std::endl;
  dealii::deallog << "OK" << std::endl;
}
