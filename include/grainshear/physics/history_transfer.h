#ifndef grainshear_physics_history_transfer_h
#define grainshear_physics_history_transfer_h

#include <array>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * How a cell's quadrature-point history (BulkForce::cell_record(): per
     * point of QGauss<2>(2) the law's history doubles, then ε^p, ε̇^p and
     * Ẇ^p per point) follows a mesh change. Gauss point q = qx + 2 qy and
     * child i = ix + 2 iy are both numbered x first, so point q of a cell
     * lies in the quarter that becomes child q.
     *
     * - Refinement: every point of child i copies the parent's point i, the
     *   one whose quarter it lies in. On a parallelogram each child has a
     *   quarter of the area, so ∫ ε^p dV (and every integral of a point
     *   value) is kept exactly.
     * - Coarsening: the parent's point q takes child q's point q, the
     *   nearest of the sixteen (at a distance of 0.106 of the parent's side
     *   per direction). Points are copied whole, never averaged: F^p keeps
     *   det F^p = 1 and the state stays one the law produced; no value
     *   larger than an existing one is created.
     */
    namespace HistoryTransfer
    {
      constexpr unsigned int n_points = 4; ///< per cell (QGauss<2>(2))
      constexpr unsigned int n_fields = 3; ///< ε^p, ε̇^p, Ẇ^p per point

      /// The records of the four children of a cell with record @p parent.
      std::vector<std::vector<double>>
      refine(const std::vector<double> &parent);

      /// The record of the parent of four children with @p children
      /// records (child order).
      std::vector<double>
      coarsen(const std::vector<std::vector<double>> &children);
      /**
       * Nodal momenta on coarsening. @p children holds, per child, the
       * momenta m_a v_a its lumped mass gives its 4 nodes (8 values:
       * [node][component], deal.II vertex order); the parent's record is
       * the same for its 4 vertices, each child node's momentum shared
       * among them with the parent's bilinear shape functions at that node
       * (a corner: all to one vertex; an edge midpoint: half to each end;
       * the centre: a quarter to each). This is the transpose of
       * interpolation, so the total momentum is kept exactly, and the new
       * velocities, momentum over the new lumped mass, are mass-weighted
       * means of the old ones, which never raise the kinetic energy
       * (interpolating, i.e. keeping the corner velocities, would).
       */
      std::vector<double>
      coarsen_momenta(const std::vector<std::vector<double>> &children);
    } // namespace HistoryTransfer
  }   // namespace Physics
} // namespace GrainShear

#endif
