#ifndef grainshear_verification_flat_punch_h
#define grainshear_verification_flat_punch_h

#include <grainshear/materials/law_table.h>

#include <utility>
#include <vector>

namespace GrainShear
{
  namespace Verification
  {
    /**
     * A smooth rigid flat punch of half-width a pressed slowly into a block
     * of (nearly) rigid-perfectly plastic steel, plane strain: the problem
     * in which fully integrated Q1 cells lock (Nagtegaal, Parks & Rice 1974).
     * Its limit pressure is Prandtl's p = (2 + π) k, k = σ0/√3 (von Mises in
     * plane strain). Half model [0, 3a] x [−2a, 0] of square cells of size
     * h = a/n: symmetry u_x = 0 on x = 0, u_x = 0 on x = 3a, the bottom
     * fixed; the punch prescribes u_y on the top nodes with x ≤ a (u_x free:
     * smooth). The block holds Hill's mechanism (x ≤ 2a, depth a/√2) and
     * Prandtl's (x ≤ 3a, depth √2 a), so the bounds theorems give it the
     * half-space limit pressure.
     *
     * Driven through Physics::BulkForce (the solver's bulk kernel) by
     * explicit central differences with the lumped mass, Δt = 0.5 h/c_1, and
     * a light mass-proportional damping; the punch speed is ramped up over
     * the first 10 % of the steps. The steel is Table 2's E, ν, ρ with
     * σ0 = 0.05 GPa (E/σ0 = 4300: the mechanism forms by δ ≈ 0.003 a, before
     * the geometry changes much), ε̇0 = 1e7 /s and β = 1e6 (overstress and
     * hardening below 0.1 % here). The defaults are quasi-static: at a/h = 8
     * halving or doubling the number of steps changes p by 0.06 %, halving
     * or doubling the damping by 0.15 %.
     */
    struct FlatPunch
    {
      unsigned int cells_per_half_width = 8; ///< n = a / h
      Materials::Kinematics kinematics    = Materials::Kinematics::f_bar;
      double       final_indentation      = 0.006; ///< δ / a at the end
      double       yield_stress_GPa       = 0.05;  ///< σ0
      double       damping_fraction       = 0.02;  ///< of the lowest mode's ω
      /// Explicit steps to the final indentation; 0: 250 n (about 60 wave
      /// transits of the block).
      unsigned int n_steps = 0;

      struct Result
      {
        /// (δ/a, p/k) at 40 evenly spaced indentations.
        std::vector<std::pair<double, double>> curve;
        /// p/k averaged over the last 10 % of the steps.
        double final_pressure = 0;
        /// Points whose law update failed over the run.
        unsigned int n_failed = 0;
      };

      /// Run the indentation (serial, MPI_COMM_SELF).
      Result
      run() const;
    };
  } // namespace Verification
} // namespace GrainShear

#endif
