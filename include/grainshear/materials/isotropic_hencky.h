#ifndef grainshear_materials_isotropic_hencky_h
#define grainshear_materials_isotropic_hencky_h

#include <grainshear/materials/bulk_law.h>
#include <grainshear/materials/hencky_strain.h>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Isotropic Hencky hyperelasticity in plane strain:
     * W = μ H:H + ½ λ (tr H)², H = ½ ln C. Its work-conjugate stress in the
     * reference frame is T = λ (tr H) I + 2μ H (the rotated Kirchhoff stress)
     * and, because T and C are coaxial, S = C⁻¹ T and P = F S. This is the
     * elastic part of the steel of Sec. 2.2 and the isotropic specimen option.
     *
     * Thermal expansion (Physics/Heat/Thermal expansion): the isotropic
     * eigenstrain θ I, θ = α (T − T0), in 3D (ε_zz = 0 holds it out of
     * plane): T = λ tr(H − θ I) I + 2μ (H − θ I) = λ (tr H) I + 2μ H − 3K θ I,
     * W = μ H:H + ½ λ (tr H)² − 3K θ (tr H − 3θ/2), ∂W/∂T = −3K α (tr H − 3θ),
     * 3K = 3λ + 2μ.
     */
    class IsotropicHencky : public BulkLaw
    {
    public:
      struct Parameters
      {
        double youngs_modulus = 214.3e9; ///< E (Pa), Table 2
        double poisson_ratio  = 0.299;   ///< ν, Table 2
        double density        = 7861.;   ///< ρ (kg/m^3), Table 2
        double thermal_expansion = 0.;     ///< α (1/K); 0: none
        double expansion_reference_temperature = 293.; ///< T0 of α (K)
      };

      explicit IsotropicHencky(const Parameters &parameters);

      std::string
      description() const override;

      bool
      has_thermal_strain() const override
      {
        return parameters.thermal_expansion != 0.;
      }
      double
      density() const override
      {
        return parameters.density;
      }
      double
      max_wave_speed() const override;

      unsigned int
      update(const BulkInput        &in,
             ArrayView<const double> old_state,
             ArrayView<double>       new_state,
             BulkOutput             &out) const override;

      /// Every IsotropicHencky shares lanes with every other (each lane reads
      /// its own constants).
      const void *
      lane_group() const override;

      /// The point law of stress() on lanes (Lanes::Double arithmetic).
      unsigned int
      update_lanes(const LaneInput &in, LaneOutput &out) const override;

      /// θ = α (T − T0) at temperature @p T.
      double
      theta(const double T) const
      {
        return parameters.thermal_expansion *
               (T - parameters.expansion_reference_temperature);
      }

      /// The point law: stress and stored energy for one F at the thermal
      /// strain @p theta (theta(T)), and if asked ∂W/∂T.
      inline void
      stress(const Tensor<2, 2> &F,
             Tensor<2, 2>       &P,
             double             &sigma_zz,
             double             &energy_density,
             const double        theta                  = 0.,
             double             *temperature_derivative = nullptr) const
      {
        const Tensor<2, 2> C    = right_cauchy_green(F);
        const Tensor<2, 2> H    = hencky_strain(C);
        const double       trH  = H[0][0] + H[1][1];
        const double       three_K = 3. * lambda + 2. * mu;
        const double       p    = lambda * trH - three_K * theta;
        const double       T00  = p + 2. * mu * H[0][0];
        const double       T11  = p + 2. * mu * H[1][1];
        const double       T01  = 2. * mu * H[0][1];
        const double       detC = C[0][0] * C[1][1] - C[0][1] * C[0][1];
        const double       inv  = 1. / detC;
        // S = C⁻¹ T with C⁻¹ = adj(C)/det C.
        const double S00 = inv * (C[1][1] * T00 - C[0][1] * T01);
        const double S01 = inv * (C[1][1] * T01 - C[0][1] * T11);
        const double S11 = inv * (-C[0][1] * T01 + C[0][0] * T11);
        P[0][0]          = F[0][0] * S00 + F[0][1] * S01;
        P[0][1]          = F[0][0] * S01 + F[0][1] * S11;
        P[1][0]          = F[1][0] * S00 + F[1][1] * S01;
        P[1][1]          = F[1][0] * S01 + F[1][1] * S11;
        sigma_zz         = p / std::sqrt(detC); // τ_zz / J
        energy_density   = mu * (H[0][0] * H[0][0] + H[1][1] * H[1][1] +
                               2. * H[0][1] * H[0][1]) +
                         0.5 * lambda * trH * trH -
                         three_K * theta * (trH - 1.5 * theta);
        if (temperature_derivative)
          *temperature_derivative = -three_K * parameters.thermal_expansion *
                                    (trH - 3. * theta);
      }

      const Parameters parameters;
      const double     lambda; ///< Lamé λ (Pa)
      const double     mu;     ///< shear modulus μ (Pa)
    };
  } // namespace Materials
} // namespace GrainShear

#endif
