#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <grainshear/physics/heat_conduction.h>
#include <grainshear/physics/lumped_mass.h>

#include <cctype>
#include <cmath>
#include <string>
#include <limits>

namespace GrainShear
{
  namespace Physics
  {
    void
    HeatParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Physics");
      prm.enter_subsection("Heat");
      prm.add_parameter("Model",
                        model,
                        "conduction: k ∇²T + δ Ẇ^p = ρ c dT/dt in every body "
                        "(Sec. 2.2, Table 3 data), insulated outer boundaries; "
                        "adiabatic: plastic heating without conduction; off: "
                        "isothermal at the initial temperature.",
                        Patterns::Selection("conduction|adiabatic|off"));
      prm.add_parameter("Initial temperature",
                        initial_temperature,
                        "Temperature of every body at t = 0 (K).",
                        Patterns::Double(0.));
      prm.add_parameter(
        "Grain boundary conductance",
        grain_boundary_conductance,
        "Heat transfer across an intact grain boundary of the polycrystal "
        "(Sec. 2.2 gives the bulk conduction only): perfect (the default: "
        "the temperature is continuous across an intact facet, as in a "
        "conforming mesh; coincident nodes are given their capacity-"
        "weighted mean temperature after each step, which conserves the "
        "heat content exactly and costs no time step), or a conductance h "
        "in W/(m^2 K), flux h (T_other - T) per unit length at the facet's "
        "nodal points, explicit with the bulk conduction (its stable-step "
        "bound joins the conduction's); 0 insulates every grain boundary. "
        "A failed facet (damage D/G_IC = 1) conducts nothing either way. "
        "Only with Model = conduction.",
        Patterns::Anything());
      prm.add_parameter(
        "Contact conductance",
        contact_conductance,
        "Thermal contact conductance h of the contact interfaces, in "
        "W/(m^2 K): flux h (T_other - T) per unit reference length where "
        "the contact kernel acts in the step (node-to-segment: each slave "
        "node conducts half over its tributary length to the master "
        "segment's shape-function mean, a master node that is no slave "
        "conducts its half through its slaves; what leaves one side enters "
        "the other). Its "
        "explicit stable-step bound 2 h (l_a + l_max)/C_a joins the "
        "conduction's. Default 0: no heat crosses a contact, as in the "
        "paper; measured steel contacts are 1e4-1e6 W/(m^2 K), so that the "
        "conductance length k/h (38 um at 1e6) far exceeds the diffusion "
        "length of a microsecond run (about 3 um in steel), and a "
        "realistic h changes little. Only with Model = conduction.",
        Patterns::Double(0.));
      prm.add_parameter(
        "Thermal expansion",
        thermal_expansion,
        "Thermal strains alpha (T - T0) in the laws, T0 the Initial "
        "temperature: the grains' anisotropic alpha (Materials/Ceramic/"
        "Thermal expansion a, c), the steel's (Materials/Steel/Thermal "
        "expansion). The work the heating does through them is booked in "
        "the energy balance (histories: thermal_expansion_work_J_per_m). "
        "The paper's laws have no thermal strain: false by default "
        "(doc/residual_stress.md).",
        Patterns::Bool());
      prm.leave_subsection();
      prm.leave_subsection();
    }

    double
    HeatParameters::grain_boundary_conductance_value() const
    {
      if (grain_boundary_conductance == "perfect")
        return -1.;
      std::size_t end   = 0;
      double      value = -1.;
      try
        {
          value = std::stod(grain_boundary_conductance, &end);
        }
      catch (...)
        {
          end = 0;
        }
      while (end < grain_boundary_conductance.size() &&
             std::isspace(grain_boundary_conductance[end]))
        ++end;
      AssertThrow(end == grain_boundary_conductance.size() && end > 0 &&
                    std::isfinite(value) && value >= 0.,
                  ExcMessage("Physics/Heat/Grain boundary conductance = \"" +
                             grain_boundary_conductance +
                             "\": give perfect or a conductance >= 0 in "
                             "W/(m^2 K)."));
      return value;
    }

    void
    HeatConduction::reinit(const DofTables           &temperature_dofs,
                           const std::vector<double> &density_heat_capacity,
                           const std::vector<double> &conductivity)
    {
      dofs = &temperature_dofs;
      assemble_lumped_mass(temperature_dofs, density_heat_capacity, capacity);
      temperature_dofs.initialize_vector(inverse_capacity);
      temperature_dofs.initialize_vector(flux);
      for (unsigned int i = 0; i < capacity.locally_owned_size(); ++i)
        inverse_capacity.local_element(i) =
          capacity.local_element(i) > 0 ? 1. / capacity.local_element(i) : 0.;

      // Conductance matrices with 2x2 Gauss points (exact for Q1 on
      // parallelograms), and the Gershgorin row sums for the stable step.
      const unsigned int n_cells = temperature_dofs.active_cells.size();
      const QGauss<2>    quadrature(2);
      FEValues<2>        fe_values(temperature_dofs.fe,
                            quadrature,
                            update_gradients | update_JxW_values);
      conductance.assign(16 * std::size_t(n_cells), 0.);
      VectorType row_sum;
      temperature_dofs.initialize_vector(row_sum);
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          fe_values.reinit(temperature_dofs.active_cells[c]);
          double *K = &conductance[16 * std::size_t(c)];
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            for (unsigned int a = 0; a < 4; ++a)
              for (unsigned int b = 0; b < 4; ++b)
                K[4 * a + b] += conductivity[c] *
                                (fe_values.shape_grad(a, q) *
                                 fe_values.shape_grad(b, q)) *
                                fe_values.JxW(q);
          for (unsigned int a = 0; a < 4; ++a)
            for (unsigned int b = 0; b < 4; ++b)
              row_sum.local_element(temperature_dofs.index(c, a)) +=
                std::abs(K[4 * a + b]);
        }
      temperature_dofs.condense(row_sum);
      row_sum.compress(VectorOperation::add);
      double lambda_max = 0;
      for (unsigned int i = 0; i < row_sum.locally_owned_size(); ++i)
        lambda_max = std::max(lambda_max,
                              row_sum.local_element(i) *
                                inverse_capacity.local_element(i));
      lambda_max = Utilities::MPI::max(lambda_max,
                                       temperature_dofs.dof_handler.get_communicator());
      stable_step =
        lambda_max > 0 ? 2. / lambda_max : std::numeric_limits<double>::infinity();
    }

    void
    HeatConduction::advance(const double      dt,
                            const VectorType &heat_power,
                            const VectorType &interface_power,
                            VectorType       &temperature)
    {
      extra_power = &interface_power;
      advance(dt, heat_power, true, temperature);
      extra_power = nullptr;
    }

    void
    HeatConduction::advance(const double      dt,
                            const VectorType &heat_power,
                            const bool        conduct,
                            VectorType       &temperature)
    {
      const unsigned int n = temperature.locally_owned_size();
      if (conduct)
        {
          temperature.update_ghost_values();
          flux.zero_out_ghost_values();
          flux = 0.;
          for (unsigned int c = 0; c < dofs->active_cells.size(); ++c)
            {
              const double *K = &conductance[16 * std::size_t(c)];
              double        T[4];
              for (unsigned int a = 0; a < 4; ++a)
                T[a] = temperature.local_element(dofs->index(c, a));
              for (unsigned int a = 0; a < 4; ++a)
                flux.local_element(dofs->index(c, a)) -=
                  K[4 * a] * T[0] + K[4 * a + 1] * T[1] + K[4 * a + 2] * T[2] +
                  K[4 * a + 3] * T[3];
            }
          dofs->condense(flux);
          flux.compress(VectorOperation::add);
        }
      if (extra_power)
        for (unsigned int i = 0; i < n; ++i)
          flux.local_element(i) += extra_power->local_element(i);
      for (unsigned int i = 0; i < n; ++i)
        temperature.local_element(i) +=
          dt * inverse_capacity.local_element(i) *
          (heat_power.local_element(i) + (conduct ? flux.local_element(i) : 0.));
      temperature.update_ghost_values();
      dofs->distribute_hanging(temperature);
    }

    double
    HeatConduction::heat_content(const VectorType &temperature,
                                 const double      T_ref) const
    {
      double sum = 0;
      for (unsigned int i = 0; i < temperature.locally_owned_size(); ++i)
        if (capacity.local_element(i) > 0)
          sum += capacity.local_element(i) * (temperature.local_element(i) - T_ref);
      return sum;
    }
  } // namespace Physics
} // namespace GrainShear
