#ifndef grainshear_solver_residual_stress_h
#define grainshear_solver_residual_stress_h

#include <deal.II/base/parameter_handler.h>

#include <grainshear/materials/cohesive_triangular.h>
#include <grainshear/materials/elastic_stiffness.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/dof_tables.h>

#include <functional>
#include <vector>

namespace GrainShear
{
  namespace Solver
  {
    /**
     * Subsection "Solver/Residual stress": the cooling pre-step of the
     * specimen (doc/residual_stress.md). The grains are stress free at the
     * stress-free temperature T_sf (where creep stops relaxing them after
     * sintering) and cooled to the initial temperature T0; their anisotropic
     * thermal contraction (Materials/Ceramic/Thermal expansion a, c) leaves
     * each grain with the eigenstrain ε* = (α − ᾱ I)(T0 − T_sf) relative to
     * the aggregate (Materials::LawTable::set_residual_cooling()), and the
     * quasi-static equilibrium of the specimen with that eigenstrain and
     * intact grain boundaries is the initial state of the impact run.
     */
    struct ResidualStressParameters
    {
      bool   enabled                 = false;
      double stress_free_temperature = 1473.; ///< T_sf (K)
      /// Stiffness of a tied (extrinsic) grain-boundary point in the
      /// static problem, × E/l (E the grain-boundary Young's modulus, l
      /// the facet length).
      double       tie_stiffness_factor = 1e2;
      double       tolerance = 1e-10; ///< CG: ‖r‖ ≤ tolerance ‖f‖
      unsigned int max_iterations = 2000;
      /// Rounds of releasing the grain boundaries whose traction reaches
      /// their strength and solving again.
      unsigned int release_rounds = 10;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /**
     * The grain-boundary springs of the static problem: one per Lobatto
     * point of each facet of Physics::CohesiveForce::facet_records() (the
     * facets this rank computes), T = k_n u_n n + k_t u_t t on the jump u
     * (side 1 − side 0) with weight l/2.
     */
    struct GrainBoundarySprings
    {
      const std::vector<Physics::CohesiveForce::FacetRecord> *facets = nullptr;
      /// Per facet: the intact stiffnesses (Pa/m) and the strength T_max (Pa).
      std::vector<Materials::CohesiveTriangular::Stiffness> stiffness;
      std::vector<double>                                   max_traction;
      /// The effective traction of (T_n, T_t) that the strength bounds.
      std::function<double(double, double)> effective_traction;
    };

    /// What the pre-step found (global figures).
    struct ResidualStressReport
    {
      /// CG iterations of each round's solve.
      std::vector<unsigned int> iterations;
      /// Facets whose effective traction reached T_max in the first round
      /// (with every boundary intact), and in all rounds together.
      unsigned int n_overloaded_intact = 0;
      unsigned int n_released          = 0;
      unsigned int n_facets            = 0;
      /// Body-averaged stress (Pa): σxx, σyy, σxy, σzz, and the rms and
      /// the maximum over cells of the cell-averaged von Mises stress.
      std::array<double, 4> mean_stress{};
      double                rms_von_mises = 0.;
      double                max_von_mises = 0.;
      /// ‖f‖ of the eigenstress forces (N/m), for relative residuals.
      double load_norm = 0.;
      /// Facet ids released (this rank's facets).
      std::vector<std::uint64_t> released_facets;
    };

    /**
     * Solve the small-strain quasi-static equilibrium K u = ∫ Bᵀ s* dV of
     * the cells flagged in @p in_body (per owned cell, DofTables order),
     * with per-cell plane-strain stiffness @p stiffness and eigenstress
     * @p eigenstress (s* = 𝒞 : ε*), the grain-boundary @p springs (may be
     * null) and u = 0 at the DoFs of the other cells and at @p fixed_dofs
     * (global indices, the same on every rank: what removes the rigid
     * modes). CG preconditioned by Trilinos ML (smoothed aggregation with
     * the translations as near null space), in parallel.
     *
     * Rounds: after a solve, every facet with a point whose effective
     * traction reaches its T_max is released (no tension, no shear; a
     * released point keeps its normal stiffness while its jump closes), and
     * the system is solved again, until no new facet is released or
     * @p parameters.release_rounds are done.
     *
     * @p u (DofTables layout, ghosted) receives the solution.
     */
    ResidualStressReport
    solve_residual_stress(
      const Physics::DofTables                             &dofs,
      const std::vector<Materials::PlaneStrainStiffness>   &stiffness,
      const std::vector<Materials::PlaneStrainEigenstress> &eigenstress,
      const std::vector<bool>                              &in_body,
      const std::vector<dealii::types::global_dof_index>   &fixed_dofs,
      const GrainBoundarySprings                           *springs,
      const ResidualStressParameters                       &parameters,
      Physics::VectorType                                  &u);

    /**
     * The two DoFs (x, y) of one node of the cells flagged in @p in_body
     * (the one with the smallest global x DoF that is not a periodic
     * slave), the same on every rank: fixing them removes the translations
     * of a body that periodicity keeps from rotating. Collective.
     */
    std::vector<dealii::types::global_dof_index>
    translation_pin(const Physics::DofTables &dofs,
                    const std::vector<bool>  &in_body);
  } // namespace Solver
} // namespace GrainShear

#endif
