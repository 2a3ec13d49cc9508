#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <grainshear/physics/lumped_mass.h>

namespace GrainShear
{
  namespace Physics
  {
    std::vector<double>
    cell_lumped_masses(const DofTables           &dofs,
                       const std::vector<double> &density_of_cell)
    {
      // Gauss-Lobatto points coincide with the Q1 nodes.
      const QGaussLobatto<2> quadrature(2);
      FEValues<2>            fe_values(dofs.fe,
                            quadrature,
                            update_JxW_values | update_quadrature_points);
      std::vector<double> masses(4 * dofs.active_cells.size(), 0.);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          fe_values.reinit(dofs.active_cells[c]);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              // The node at Gauss-Lobatto point q (support point order).
              unsigned int node = 0;
              for (unsigned int a = 0; a < 4; ++a)
                if (dofs.active_cells[c]->vertex(a).distance(
                      fe_values.quadrature_point(q)) <
                    1e-10 * dofs.active_cells[c]->diameter())
                  node = a;
              masses[4 * c + node] += density_of_cell[c] * fe_values.JxW(q);
            }
        }
      return masses;
    }

    void
    assemble_lumped_mass(const DofTables           &dofs,
                         const std::vector<double> &density_of_cell,
                         VectorType                &mass)
    {
      dofs.initialize_vector(mass);
      const auto masses = cell_lumped_masses(dofs, density_of_cell);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int d = 0; d < dofs.n_components; ++d)
            mass.local_element(dofs.index(c, a, d)) += masses[4 * c + a];
      // Hanging nodes pass their share to their masters (Cᵀ M C by rows).
      dofs.condense(mass);
      mass.compress(VectorOperation::add);
    }

    void
    velocity_from_cell_momenta(const DofTables           &dofs,
                               const std::vector<double> &cell_momentum,
                               const VectorType          &mass,
                               VectorType                &velocity)
    {
      dofs.initialize_vector(velocity);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        for (unsigned int a = 0; a < 4; ++a)
          for (unsigned int d = 0; d < 2; ++d)
            velocity.local_element(dofs.index(c, a, d)) +=
              cell_momentum[8 * c + 2 * a + d];
      dofs.condense(velocity);
      velocity.compress(VectorOperation::add);
      for (unsigned int i = 0; i < velocity.locally_owned_size(); ++i)
        velocity.local_element(i) =
          mass.local_element(i) > 0 ?
            velocity.local_element(i) / mass.local_element(i) :
            0.;
      velocity.update_ghost_values();
      dofs.distribute_hanging(velocity);
    }

    void
    initial_velocity(
      const DofTables                                 &dofs,
      const std::vector<double>                       &density_of_cell,
      const std::function<Tensor<1, 2>(unsigned int)> &velocity_of_cell,
      const VectorType                                &mass,
      VectorType                                      &velocity)
    {
      const auto          masses = cell_lumped_masses(dofs, density_of_cell);
      std::vector<double> momentum(8 * dofs.active_cells.size());
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          const Tensor<1, 2> v = velocity_of_cell(c);
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int d = 0; d < 2; ++d)
              momentum[8 * c + 2 * a + d] = masses[4 * c + a] * v[d];
        }
      velocity_from_cell_momenta(dofs, momentum, mass, velocity);
    }
  } // namespace Physics
} // namespace GrainShear
