// Adaptive refinement by the plastic work rate against uniformly refined
// anvils (Solver/Mesh refinement). A strip 4 um wide (periodic) of 40 um
// steel anvils on either side of an 8 um elastic layer of the steel's
// elastic properties, hit at 500 m/s, 18 deg, sigma0 = 0.4 GPa (the 1-D
// stress 11.3 GPa is 16 x the Hugoniot elastic limit): a plastic front runs
// through each anvil, behind it the steel relaxes towards its flow stress.
// Absorbing far ends. Three runs to 12 ns, the front reaching the rear
// (y = 0) at about 7 ns:
// - "uniform": every anvil cell refined once at t = 0 (h = 0.5 um);
// - "adaptive": 1 um cells, refined to 0.5 um where the plastic work rate
//   asks for it (Reference plastic work rate 1 GPa/us, every 10 steps);
// - "coarse": 1 um cells throughout.
// References: the uniform run is the reference solution; the adaptive run
// must be closer to it than the coarse run is (L1 over the rear normal
// velocity history, relative to the uniform run's L1 norm), with fewer
// cells on average than the uniform run; refined cells must be where the
// steel flows (the adaptive run's refined cell count follows the front:
// printed per history row as target/flyer cells); the energy balance, with
// the remeshing energy column, stays below the bound of the runs without
// adaptivity (1e-3 of E0, tests/plastic_plate_impact_energy.cc). The
// output is the same on 1 and 2 ranks.
#include <grainshear/output/history_comparison.h>

#include "simulation.h"
#include "tests.h"

namespace
{
  using namespace GrainShear;
  using Rows = std::vector<Output::HistoryRow>;

  std::string
  parameters(const std::string &directory, const bool adaptive)
  {
    return "subsection Geometry\n subsection Stack\n  set Width = 4\n"
           "  set Specimen height = 8\n  set Anvil layer height = 40\n"
           "  set Element size = 1\n  set Maximum element size = 1\n"
           " end\nend\n"
           "subsection Loading\n set Impact velocity = 500\nend\n"
           "subsection Physics\n subsection Heat\n  set Model = adiabatic\n"
           " end\nend\n"
           "subsection Materials\n subsection Steel\n  set Yield stress = 0.4\n"
           " end\n subsection Ceramic\n  set Model = isotropic\n"
           "  set Young's modulus = 214.3\n  set Poisson's ratio = 0.299\n"
           "  set Density = 7861\n end\nend\n"
           "subsection Solver\n subsection Time stepping\n"
           "  set End time = 0.012\n end\n subsection Mesh refinement\n"
           "  set Adaptive = " +
           std::string(adaptive ? "true" : "false") +
           "\n  set Interval = 10\n  set Maximum levels = 1\n"
           "  set Reference plastic work rate = 1\n end\nend\n" +
           GrainShearTests::quiet_output(directory, 0.0002);
  }

  /// Run; with @p refine_anvils every steel cell is refined once first.
  Rows
  run(const std::string &prm_text, const bool refine_anvils, double &dt_ns)
  {
    GrainShearTests::Simulation simulation(prm_text);
    auto                       &loop = *simulation.loop;
    if (refine_anvils)
      loop.adapt_mesh(
        [](unsigned int) { return Solver::RefinementDecision::refine; });
    dt_ns = 1e9 * loop.time_step().dt;
    loop.run();
    return loop.histories();
  }

  double
  relative_l1(const Rows &a, const Rows &reference)
  {
    // Same output times (History interval) in all runs.
    const auto normal = [](const Rows &rows) {
      std::vector<double> v;
      for (const auto &r : rows)
        v.push_back(r.normal_velocity_rear);
      return v;
    };
    return Output::relative_l1_distance(normal(a), normal(reference));
  }

  double
  worst_balance(const Rows &rows)
  {
    double worst = 0;
    for (const auto &r : rows)
      worst = std::max(worst, std::abs(r.energy_balance_error));
    return worst / rows.front().kinetic_energy;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);

  double     dt_uniform, dt_adaptive, dt_coarse;
  const Rows uniform =
    run(parameters("output_uniform", false), true, dt_uniform);
  const Rows adaptive =
    run(parameters("output_adaptive", true), false, dt_adaptive);
  const Rows coarse = run(parameters("output_coarse", false), false, dt_coarse);

  const double e_adaptive = relative_l1(adaptive, uniform);
  const double e_coarse   = relative_l1(coarse, uniform);
  dealii::deallog << "rows " << uniform.size() << " " << adaptive.size() << " "
                  << coarse.size() << ", initial dt (ns) uniform " << dt_uniform
                  << " adaptive " << dt_adaptive << " coarse " << dt_coarse
                  << std::endl;
  dealii::deallog << "rear normal velocity at 12 ns (m/s): uniform "
                  << uniform.back().normal_velocity_rear << ", adaptive "
                  << adaptive.back().normal_velocity_rear << ", coarse "
                  << coarse.back().normal_velocity_rear << std::endl;
  dealii::deallog << "L1 error against uniform: adaptive " << e_adaptive
                  << ", coarse " << e_coarse
                  << "; adaptive closer: " << (e_adaptive < e_coarse)
                  << std::endl;
  dealii::deallog << "mean cells: uniform "
                  << GrainShearTests::mean_cells(uniform) << ", adaptive "
                  << GrainShearTests::mean_cells(adaptive) << ", coarse "
                  << GrainShearTests::mean_cells(coarse)
                  << "; adaptive / uniform "
                  << GrainShearTests::mean_cells(adaptive) /
                       GrainShearTests::mean_cells(uniform)
                  << std::endl;
  dealii::deallog << "energy balance / E0 (bound 1e-3): uniform "
                  << worst_balance(uniform) << ", adaptive "
                  << worst_balance(adaptive) << ", coarse "
                  << worst_balance(coarse) << "; remeshing energy / E0 "
                  << adaptive.back().remeshing_energy /
                       adaptive.front().kinetic_energy
                  << "; all below: "
                  << (std::max({worst_balance(uniform),
                                worst_balance(adaptive),
                                worst_balance(coarse)}) < 1e-3)
                  << std::endl;
  // Where the refinement is: the anvil cells of the adaptive run over time
  // (initial 160 per anvil; a refined cell counts 4).
  for (std::size_t i = 0; i < adaptive.size(); i += 5)
    dealii::deallog << "t " << 1e3 * 1e6 * adaptive[i].time
                    << " ns: cells target " << adaptive[i].n_cells[0]
                    << " flyer " << adaptive[i].n_cells[2]
                    << ", max plastic strain rate target "
                    << adaptive[i].max_plastic_strain_rate[0] << " /s"
                    << std::endl;
  dealii::deallog << "OK" << std::endl;
}
