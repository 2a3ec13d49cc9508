#ifndef grainshear_physics_heat_conduction_h
#define grainshear_physics_heat_conduction_h

#include <deal.II/base/parameter_handler.h>

#include <grainshear/physics/dof_tables.h>

#include <string>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /// Subsection "Physics/Heat".
    struct HeatParameters
    {
      /// conduction: k ∇²T + δ Ẇ^p = ρ c Ṫ; adiabatic: no conduction;
      /// off: isothermal at the initial temperature (no plastic heating).
      std::string model               = "conduction";
      double      initial_temperature = 293.; ///< K, every body
      /// Thermal strains α (T − T0) in the run, T0 the initial temperature
      /// (the paper's laws have none: off by default).
      bool thermal_expansion = false;
      /// Across intact grain boundaries: "perfect" (T continuous) or a
      /// conductance h in W/(m² K) (0: insulating, the former behaviour).
      std::string grain_boundary_conductance = "perfect";
      /// Across contact interfaces in contact, W/(m² K); 0: insulating.
      double contact_conductance = 0.;

      /// grain_boundary_conductance as a number: h (W/(m² K)), or
      /// GrainBoundaryConduction::perfect (< 0). Throws on anything else.
      double
      grain_boundary_conductance_value() const;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /**
     * Heat equation ρ c Ṫ = ∇·(k ∇T) + Q in every body (paper Sec. 2.2), on
     * FE_Q(1) in the reference configuration (total Lagrangian; conduction
     * over the deformed geometry differs at O(strain)), with lumped heat
     * capacity and explicit (forward Euler) steps:
     *   T^{n+1} = T^n + Δt C⁻¹ (Q^{n+1} − K T^n).
     * Q is the nodal heat power (the plastic heating δ Ẇ^p N_a JxW assembled
     * by BulkForce). All outer boundaries are insulated, so conduction
     * conserves the heat content Σ C_a (T_a − T0) exactly.
     * The stable step is 2 / λ_max(C⁻¹K), bounded from below by Gershgorin:
     * Δt_T = 2 / max_a (Σ_b |K_ab| / C_a).
     */
    class HeatConduction
    {
    public:
      /**
       * @param density_heat_capacity ρ c per owned cell (J/m^3/K)
       * @param conductivity          k per owned cell (W/m/K)
       */
      void
      reinit(const DofTables           &temperature_dofs,
             const std::vector<double> &density_heat_capacity,
             const std::vector<double> &conductivity);

      /// Stable explicit step of the conduction (s); infinite without conduction.
      double
      stable_time_step() const
      {
        return stable_step;
      }

      /**
       * One step: @p temperature (ghosted) from T^n to T^{n+1} with the
       * compressed nodal heat power @p heat_power (W/m); conduction only if
       * @p conduct.
       */
      void
      advance(const double      dt,
              const VectorType &heat_power,
              const bool        conduct,
              VectorType       &temperature);

      /// As above, with the conduction across interfaces @p interface_power
      /// (W/m, owned entries, evaluated at T^n) added to the heat power.
      void
      advance(const double      dt,
              const VectorType &heat_power,
              const VectorType &interface_power,
              VectorType       &temperature);

      /// Local heat content Σ C_a (T_a − T_ref) over owned nodes (J/m).
      double
      heat_content(const VectorType &temperature, const double T_ref) const;

      VectorType capacity; ///< lumped ρ c per node (J/K per m)

    private:
      const DofTables    *dofs = nullptr;
      std::vector<double> conductance; ///< 16 per owned cell: k ∫∇N_a·∇N_b
      VectorType          inverse_capacity;
      VectorType          flux;        ///< scratch: −K T (ghosted layout)
      const VectorType   *extra_power = nullptr; ///< interface power, if any
      double              stable_step = 0;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
