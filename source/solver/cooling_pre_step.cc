// The cooling pre-step of a run (Solver/Residual stress,
// doc/residual_stress.md): the specimen's residual thermal stresses as the
// initial state.
#include <grainshear/geometry/stack.h>
#include <grainshear/materials/cohesive_extrinsic.h>
#include <grainshear/solver/time_loop.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    void
    TimeLoop::cool_specimen()
    {
      TimerOutput::Scope scope(timer, "Setup - residual stress (cooling)");
      const unsigned int n = dofs.active_cells.size();
      std::vector<Materials::PlaneStrainStiffness>   stiffness(n);
      std::vector<Materials::PlaneStrainEigenstress> eigenstress(n);
      std::vector<bool>                              in_specimen(n);
      for (unsigned int c = 0; c < n; ++c)
        {
          in_specimen[c] =
            dofs.active_cells[c]->material_id() == Geometry::Body::specimen;
          stiffness[c] = laws.small_strain_stiffness(law_of_cell[c]);
          if (in_specimen[c])
            eigenstress[c] = laws.eigenstress(law_of_cell[c]);
        }

      // Intact grain boundaries: intrinsic ones with their own initial
      // stiffness, tied (extrinsic) ones as stiff springs.
      GrainBoundarySprings springs;
      const auto           extrinsic =
        with_cohesive ?
                    std::make_shared<Materials::CohesiveExtrinsic>(
                      Materials::CohesiveTriangular(run_parameters.cohesive)) :
                    nullptr;
      if (with_cohesive)
        {
          springs.facets         = &cohesive.facet_records();
          const auto &facet_laws = cohesive.facet_laws();
          for (unsigned int k = 0; k < facet_laws.size(); ++k)
            {
              springs.max_traction.push_back(facet_laws[k].max_traction);
              if (with_ties)
                {
                  const double k_tie =
                    run_parameters.residual_stress.tie_stiffness_factor *
                    run_parameters.cohesive.youngs_modulus /
                    (*springs.facets)[k].length;
                  springs.stiffness.push_back({k_tie, k_tie});
                }
              else
                springs.stiffness.push_back(
                  cohesive.law().initial_stiffness(facet_laws[k]));
            }
          springs.effective_traction = [extrinsic](const double t_n,
                                                   const double t_t) {
            return extrinsic->effective_traction(t_n, t_t);
          };
        }
      residual_stress =
        solve_residual_stress(dofs,
                              stiffness,
                              eigenstress,
                              in_specimen,
                              translation_pin(dofs, in_specimen),
                              with_cohesive ? &springs : nullptr,
                              run_parameters.residual_stress,
                              u);

      // What cracked in cooling starts the run failed (each rank marks
      // the points it computes).
      if (with_cohesive)
        {
          std::vector<std::uint64_t> released;
          for (const auto &part :
               Utilities::MPI::all_gather(comm,
                                          residual_stress.released_facets))
            released.insert(released.end(), part.begin(), part.end());
          std::sort(released.begin(), released.end());
          cohesive.mark_failed(released, u);
          if (with_ties)
            ties.mark_failed(released);
        }
    }

    std::vector<std::pair<std::string, double>>
    TimeLoop::residual_stress_figures() const
    {
      if (!run_parameters.residual_stress.enabled)
        return {};
      const auto &r = residual_stress;
      // A mean that equilibrium makes zero prints as zero, not as noise.
      const auto mean = [&](const unsigned int a) {
        const double x = r.mean_stress[a];
        return std::abs(x) < 1e-9 * r.rms_von_mises ? 0. : 1e-6 * x;
      };
      std::vector<std::pair<std::string, double>> figures = {
        {"residual stress: cooling (K)",
         run_parameters.heat.initial_temperature -
           run_parameters.residual_stress.stress_free_temperature},
        {"residual stress: solves", r.iterations.size()},
        {"residual stress: CG iterations, first solve", r.iterations.front()},
        {"residual stress: grain-boundary facets", r.n_facets},
        {"residual stress: facets overloaded when all intact",
         r.n_overloaded_intact},
        {"residual stress: facets released in cooling", r.n_released},
        {"residual stress: mean sigma_xx (MPa)", mean(0)},
        {"residual stress: mean sigma_yy (MPa)", mean(1)},
        {"residual stress: mean sigma_zz (MPa)", mean(3)},
        {"residual stress: rms von Mises (MPa)", 1e-6 * r.rms_von_mises},
        {"residual stress: max von Mises of a cell (MPa)",
         1e-6 * r.max_von_mises}};
      if (!history_rows.empty())
        {
          // At rest, the residual state must stay at rest: the kinetic
          // energy it gains measures how far from equilibrium it starts.
          double max_kinetic = 0;
          for (const auto &row : history_rows)
            max_kinetic = std::max(max_kinetic, row.kinetic_energy);
          figures.emplace_back("residual stress: stored energy, first (J/m)",
                               history_rows.front().stored_energy);
          figures.emplace_back(
            "residual stress: max E_kin / first stored energy",
            max_kinetic / history_rows.front().stored_energy);
        }
      return figures;
    }
  } // namespace Solver
} // namespace GrainShear
