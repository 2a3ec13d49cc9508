#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <grainshear/physics/lumped_mass.h>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      // Add ρ JxW(node) · value(cell, component) into the resolved DoFs.
      template <typename Value>
      void
      add_lumped(const DofTables           &dofs,
                 const std::vector<double> &density_of_cell,
                 const Value               &value,
                 VectorType                &v)
      {
        // Gauss-Lobatto points coincide with the Q1 nodes.
        const QGaussLobatto<2> quadrature(2);
        FEValues<2>            fe_values(dofs.fe,
                              quadrature,
                              update_JxW_values | update_quadrature_points);
        v = 0.;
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
                const double m = density_of_cell[c] * fe_values.JxW(q);
                for (unsigned int d = 0; d < dofs.n_components; ++d)
                  v.local_element(dofs.index(c, node, d)) += m * value(c, d);
              }
          }
        // Hanging nodes pass their share to their masters (Cᵀ M C by rows).
        dofs.condense(v);
        v.compress(VectorOperation::add);
      }
    } // namespace

    void
    assemble_lumped_mass(const DofTables           &dofs,
                         const std::vector<double> &density_of_cell,
                         VectorType                &mass)
    {
      dofs.initialize_vector(mass);
      add_lumped(
        dofs,
        density_of_cell,
        [](unsigned int, unsigned int) { return 1.; },
        mass);
    }

    void
    initial_velocity(
      const DofTables                                 &dofs,
      const std::vector<double>                       &density_of_cell,
      const std::function<Tensor<1, 2>(unsigned int)> &velocity_of_cell,
      const VectorType                                &mass,
      VectorType                                      &velocity)
    {
      dofs.initialize_vector(velocity);
      add_lumped(
        dofs,
        density_of_cell,
        [&](unsigned int c, unsigned int d) { return velocity_of_cell(c)[d]; },
        velocity);
      for (unsigned int i = 0; i < velocity.locally_owned_size(); ++i)
        velocity.local_element(i) =
          mass.local_element(i) > 0 ?
            velocity.local_element(i) / mass.local_element(i) :
            0.;
    }
  } // namespace Physics
} // namespace GrainShear
