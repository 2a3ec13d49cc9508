// The quadrature-point history across mesh changes (TimeLoop::adapt_mesh(),
// physics/history_transfer.h). A plastic plate impact (V0 = 500 m/s,
// sigma0 = 0.4 GPa, rectangular cells) is run to 10 ns; then, with no time
// passing, every steel cell is refined twice and coarsened twice, twice
// over. References (exact, from the transfer rules):
// - refinement copies the parent's point i to the four points of child i:
//   on rectangles each child has a quarter of the area, so the integral of
//   the plastic strain, int eps^p dV = sum_c sum_q eps^p_q |c| / 4, is kept
//   to round-off (bound 1e-12 relative);
// - coarsening copies a child's point, never averages: max eps^p never
//   grows, and every point's det F^p = 1 (checked to 1e-12) as the
//   isochoric flow rule makes it; coarsening what was refined without
//   motion takes back the very points the refinement copied, so int eps^p
//   dV returns to its value before (1e-12);
// - velocities are interpolated on refinement and averaged by momentum on
//   coarsening (physics/history_transfer.h), which never raises the
//   kinetic energy: the remeshing energy column (printed relative to E_0)
//   only decreases, and the energy balance error, which leaves it out,
//   stays what it was after the impact.
// The printed values are the same on 1 and 2 ranks (repartitioning after
// each change).
#include <grainshear/materials/j2_thermoviscoplastic.h>
#include <grainshear/physics/history_transfer.h>
#include <grainshear/physics/state_records.h>

#include <cstring>

#include "simulation.h"
#include "tests.h"

namespace
{
  using namespace GrainShear;

  struct PlasticSummary
  {
    double       integral  = 0; ///< int eps^p dV (m^2)
    double       max       = 0; ///< max eps^p
    double       det_error = 0; ///< max |det F^p - 1|
    unsigned int n_cells   = 0;
  };

  PlasticSummary
  plastic_summary(const Solver::TimeLoop &loop)
  {
    using State = Materials::J2Thermoviscoplastic::State;
    constexpr unsigned int n_state =
      Physics::StateRecords::n_doubles<State>();
    PlasticSummary         s;
    const auto            &dofs = loop.dof_tables();
    for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
      {
        const auto record = loop.bulk_force().cell_record(c);
        if (record.size() !=
            Physics::HistoryTransfer::n_points *
              (n_state + Physics::HistoryTransfer::n_fields))
          continue; // an elastic cell: no history
        for (unsigned int q = 0; q < 4; ++q)
          {
            State state;
            std::memcpy(&state, record.data() + q * n_state, sizeof(State));
            s.integral +=
              state.plastic_strain * dofs.active_cells[c]->measure() / 4.;
            s.max = std::max(s.max, state.plastic_strain);
            const double det =
              (state.Fp[0][0] * state.Fp[1][1] - state.Fp[0][1] * state.Fp[1][0]) *
              state.Fp_zz;
            s.det_error = std::max(s.det_error, std::abs(det - 1.));
          }
      }
    const MPI_Comm comm = MPI_COMM_WORLD;
    s.integral          = dealii::Utilities::MPI::sum(s.integral, comm);
    s.max               = dealii::Utilities::MPI::max(s.max, comm);
    s.det_error         = dealii::Utilities::MPI::max(s.det_error, comm);
    s.n_cells           = loop.n_cells();
    return s;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(6);

  const std::string prm_text =
    "subsection Geometry\n subsection Stack\n  set Width = 8\n"
    "  set Specimen height = 16\n  set Anvil layer height = 8\n"
    "  set Element size = 1\n  set Maximum element size = 1\n"
    " end\nend\n"
    "subsection Loading\n set Impact velocity = 500\n"
    " set Top boundary = free\n set Bottom boundary = free\nend\n"
    "subsection Physics\n subsection Heat\n  set Model = adiabatic\n end\nend\n"
    "subsection Materials\n subsection Steel\n  set Yield stress = 0.4\n end\n"
    " subsection Ceramic\n  set Model = isotropic\n  set Young's modulus = 214.3\n"
    "  set Poisson's ratio = 0.299\n  set Density = 7861\n end\nend\n"
    "subsection Solver\n subsection Time stepping\n  set End time = 0.01\n"
    " end\n subsection Mesh refinement\n  set Maximum levels = 2\n end\nend\n" +
    GrainShearTests::quiet_output("output_transfer", 0.01);
  GrainShearTests::Simulation simulation(prm_text);
  auto                       &loop = *simulation.loop;
  loop.run();

  using Solver::RefinementDecision;
  const auto all = [&](const RefinementDecision d) {
    return [d](unsigned int) { return d; };
  };
  const double E0    = loop.histories().front().kinetic_energy;
  const auto   start = plastic_summary(loop);
  const double balance_start = loop.measure().energy_balance_error / E0;
  dealii::deallog << "after the impact: " << start.n_cells << " cells, int eps^p dV "
                  << start.integral * 1e12 << " um^2, max eps^p " << start.max
                  << ", |det Fp - 1| < 1e-12: " << (start.det_error < 1e-12)
                  << ", energy balance / E0 " << std::setprecision(3)
                  << balance_start << std::setprecision(6) << std::endl;
  PlasticSummary before = start;
  for (unsigned int cycle = 0; cycle < 2; ++cycle)
    for (const auto d : {RefinementDecision::refine,
                         RefinementDecision::refine,
                         RefinementDecision::coarsen,
                         RefinementDecision::coarsen})
      {
        const bool changed = loop.adapt_mesh(all(d));
        const auto now     = plastic_summary(loop);
        const auto row     = loop.measure();
        const double change = (now.integral - before.integral) / start.integral;
        dealii::deallog
          << (d == RefinementDecision::refine ? "refine " : "coarsen")
          << ": changed " << changed << ", " << now.n_cells << " cells";
        if (d == RefinementDecision::refine)
          dealii::deallog << ", int eps^p dV kept to 1e-12: "
                          << (std::abs(change) < 1e-12);
        else // back to the points the refinements copied
          dealii::deallog << ", int eps^p dV back to the start to 1e-12: "
                          << (std::abs((now.integral - start.integral) /
                                       start.integral) < 1e-12);
        dealii::deallog << ", max eps^p " << now.max << " (never above "
                        << start.max << ": " << (now.max <= start.max)
                        << "), |det Fp - 1| < 1e-12: " << (now.det_error < 1e-12)
                        << ", remeshing energy / E0 " << std::setprecision(3)
                        << row.remeshing_energy / E0 << ", balance / E0 "
                        << row.energy_balance_error / E0 << std::setprecision(6)
                        << std::endl;
        before = now;
      }
  dealii::deallog << "OK" << std::endl;
}
