#ifndef grainshear_solver_mesh_refinement_h
#define grainshear_solver_mesh_refinement_h

#include <deal.II/base/parameter_handler.h>

namespace GrainShear
{
  namespace Solver
  {
    /**
     * Subsection "Solver/Mesh refinement": adaptive refinement and
     * coarsening of the steel anvils driven by the plastic work rate
     * (Sec. 2.2.1). The paper's element quality (Eq. 7)
     *   Q = Q_shape · Q_size,  Q_size = exp[−η² log²(h_k / h*)],  η = 0.7,
     * with this code's Q_shape = 16 A / P² of a quadrilateral and its size
     * h_k = P / 4 (the mean edge length), both in the current
     * configuration, measures how far a cell is from its target size h*.
     * The target size follows the plastic work rate Ẇ^p = σ̄ ε̇^p of the
     * cell (the mean over its points):
     *   h* = h_0 · min(1, (Ẇ_ref / Ẇ^p)^{1/2}),
     * h_0 the size of the cell's ancestor in the initial mesh: a cell that
     * flows 4 Ẇ_ref wants half its initial size, 16 Ẇ_ref a quarter. Every
     * `Interval` steps a steel cell is refined if h_k > tol · h* (and it has
     * been refined fewer than `Maximum levels` times), and four siblings
     * are coarsened if for each 2 h_k < tol · h* (never below the initial
     * mesh) and their
     * displacements lie on the parent's bilinear interpolant to within
     * `Coarsening strain tolerance` × its size; p4est keeps the 2:1
     * balance. Refining halves h_k, so neither test undoes the other at the
     * next check. The ceramic is elastic (Ẇ^p = 0) and keeps its mesh, and
     * so do its grain boundaries and their strengths.
     */
    struct MeshRefinementParameters
    {
      bool         enabled    = false;
      unsigned int interval   = 100; ///< steps between adaptations
      unsigned int max_levels = 2;   ///< refinement levels above the initial mesh
      double reference_work_rate = 0.1; ///< Ẇ_ref (GPa/µs = 1e15 W/m^3)
      double size_tolerance      = 1.5; ///< tol
      /// Largest difference of the displacements at the nodes coarsening
      /// removes from the parent's bilinear interpolant, over its size.
      double coarsening_strain_tolerance = 1e-4;
      /// Load-balancing weight of a steel cell that flows, relative to an
      /// elastic cell (1): doc/adaptivity.md, "Load balance".
      double plastic_cell_weight = 4.;
      /// Width (µm) of the layer of steel along each contact surface that
      /// is refined to max_levels before the first step and never coarsened
      /// (0: none; measured from the nominal interface plane).
      double surface_layer_um = 0.;

      void
      declare(dealii::ParameterHandler &prm);

      /// h* (m) of a cell with plastic work rate @p work_rate (W/m^3) whose
      /// initial ancestor had size @p initial_size (m).
      double
      target_size(const double work_rate, const double initial_size) const;
    };

    /// What adaptation does to a cell.
    enum class RefinementDecision
    {
      keep,
      refine,
      coarsen
    };

    /**
     * The decision for a steel cell of current size @p size, target size
     * @p target and refinement level @p level (0: initial mesh), with the
     * tolerance and level bound of @p prm (coarsening also needs the
     * siblings to agree, which p4est checks).
     */
    RefinementDecision
    refinement_decision(const MeshRefinementParameters &prm,
                        const double                    size,
                        const double                    target,
                        const unsigned int              level);

    /// Q_size = exp[−η² log²(h / h*)] (Eq. 7).
    double
    size_quality(const double size, const double target, const double eta = 0.7);
  } // namespace Solver
} // namespace GrainShear

#endif
