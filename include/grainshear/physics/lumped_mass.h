#ifndef grainshear_physics_lumped_mass_h
#define grainshear_physics_lumped_mass_h

#include <deal.II/base/tensor.h>

#include <grainshear/physics/dof_tables.h>

#include <functional>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Row-sum (Gauss-Lobatto) lumped mass of FE_Q(1)^2: each node gets ρ JxW
     * of the Gauss-Lobatto point at that node, summed over cells and over
     * periodic images. @p density_of_cell is indexed by owned-cell number.
     * The result is compressed (owned entries valid); slaves get zero.
     */
    void
    assemble_lumped_mass(const DofTables           &dofs,
                         const std::vector<double> &density_of_cell,
                         VectorType                &mass);

    /// Each owned cell's share of the lumped mass at its 4 nodes (deal.II
    /// vertex order): ρ JxW of the Gauss-Lobatto point at the node.
    std::vector<double>
    cell_lumped_masses(const DofTables           &dofs,
                       const std::vector<double> &density_of_cell);

    /**
     * Nodal velocities from nodal momenta given per owned cell
     * (@p cell_momentum: 8 per cell, [node][component]): Σ_cells p_a,
     * condensed onto the masters of hanging nodes, over the nodal @p mass
     * (which must be assembled the same way). Momentum is conserved
     * exactly; @p velocity comes back with its ghosts and hanging nodes
     * current.
     */
    void
    velocity_from_cell_momenta(const DofTables           &dofs,
                               const std::vector<double> &cell_momentum,
                               const VectorType          &mass,
                               VectorType                &velocity);

    /**
     * Nodal velocities from a velocity per body: the lumped momentum
     * Σ_cells m_a^cell v_body divided by the nodal mass. A node shared by
     * bodies moving differently (a bonded interface) gets the mass-weighted
     * mean, which conserves the total momentum exactly.
     */
    void
    initial_velocity(
      const DofTables                                 &dofs,
      const std::vector<double>                       &density_of_cell,
      const std::function<Tensor<1, 2>(unsigned int)> &velocity_of_cell,
      const VectorType                                &mass,
      VectorType                                      &velocity);
  } // namespace Physics
} // namespace GrainShear

#endif
