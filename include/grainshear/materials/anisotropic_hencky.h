#ifndef grainshear_materials_anisotropic_hencky_h
#define grainshear_materials_anisotropic_hencky_h

#include <grainshear/materials/bulk_law.h>
#include <grainshear/materials/elastic_stiffness.h>
#include <grainshear/materials/hencky_strain.h>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Anisotropic Hencky elasticity of one ceramic grain (Sec. 2.1): total
     * Lagrangian, H = ½ ln C, S = 𝒞 : H with the grain's rotated stiffness,
     * P = F S. As printed in the paper S is not the work conjugate of H, so
     * the stored energy ½ H:𝒞:H reported here is exact only to O(|H|³);
     * at the strains of the simulations (|H| ~ 1e-2) that is below 1e-2 of
     * the stored energy and shows up as such in the energy balance.
     *
     * A grain may carry an eigenstrain ε*(T) = ε_res + α (T − T0) (the
     * residual thermal strain of the cooling pre-step,
     * solver/residual_stress.h, and its thermal expansion in the run,
     * Physics/Heat/Thermal expansion), through its stress s* = 𝒞 : ε*:
     * S = 𝒞 : (H − ε*) = 𝒞 : H − s*, with ε_zz = 0 in plane strain, and
     * W = ½ (H − ε*) : 𝒞 : (H − ε*) = ½ S : H − ½ s* : H + ½ ε* : 𝒞 : ε*
     * over the in-plane H; ∂W/∂T = −H : 𝒞 : α + ε* : 𝒞 : α.
     */
    class AnisotropicHencky : public BulkLaw
    {
    public:
      /**
       * @param stiffness plane-strain stiffness of the rotated grain (Pa)
       * @param density   ρ (kg/m^3)
       * @param thermal   its eigenstress as a function of T (none by
       *        default)
       */
      AnisotropicHencky(const PlaneStrainStiffness &stiffness,
                        const double                density,
                        const ThermalEigenstress   &thermal = {});

      std::string
      description() const override;

      bool
      has_thermal_strain() const override
      {
        return thermal.expands;
      }
      double
      density() const override
      {
        return rho;
      }
      double
      max_wave_speed() const override
      {
        return c_max;
      }

      unsigned int
      update(const BulkInput        &in,
             ArrayView<const double> old_state,
             ArrayView<double>       new_state,
             BulkOutput             &out) const override;

      /// Every AnisotropicHencky shares lanes with every other (each lane reads
      /// its own constants).
      const void *
      lane_group() const override;

      /// The point law of stress() on lanes (Lanes::Double arithmetic).
      unsigned int
      update_lanes(const LaneInput &in, LaneOutput &out) const override;

      /// Θ = T − T0 (0 without thermal expansion).
      double
      theta(const double T) const
      {
        return thermal.theta(T);
      }

      /// The point law: stress and stored energy for one F at Θ = T − T0
      /// (thermal.theta(T)), and if asked ∂W/∂T.
      inline void
      stress(const Tensor<2, 2> &F,
             Tensor<2, 2>       &P,
             double             &sigma_zz,
             double             &energy_density,
             const double        theta                  = 0.,
             double             *temperature_derivative = nullptr) const
      {
        const auto  &r = thermal.residual;
        const auto  &b = thermal.per_kelvin;
        const double e[3] = {r.in_plane[0] + b.in_plane[0] * theta,
                             r.in_plane[1] + b.in_plane[1] * theta,
                             r.in_plane[2] + b.in_plane[2] * theta};
        const Tensor<2, 2> C    = right_cauchy_green(F);
        const Tensor<2, 2> H    = hencky_strain(C);
        const double       h[3] = {H[0][0], H[1][1], 2. * H[0][1]};
        double             s[3];
        for (unsigned int a = 0; a < 3; ++a)
          s[a] = D.in_plane[a][0] * h[0] + D.in_plane[a][1] * h[1] +
                 D.in_plane[a][2] * h[2] - e[a];
        P[0][0]        = F[0][0] * s[0] + F[0][1] * s[2];
        P[0][1]        = F[0][0] * s[2] + F[0][1] * s[1];
        P[1][0]        = F[1][0] * s[0] + F[1][1] * s[2];
        P[1][1]        = F[1][0] * s[2] + F[1][1] * s[1];
        const double J = F[0][0] * F[1][1] - F[0][1] * F[1][0];
        sigma_zz = (D.zz_row[0] * h[0] + D.zz_row[1] * h[1] +
                    D.zz_row[2] * h[2] - r.zz - b.zz * theta) /
                   J;
        energy_density = 0.5 * ((s[0] - e[0]) * h[0] + (s[1] - e[1]) * h[1] +
                                (s[2] - e[2]) * h[2]) +
                         r.energy_density + thermal.c0 * theta +
                         0.5 * thermal.c1 * theta * theta;
        if (temperature_derivative)
          *temperature_derivative =
            -(b.in_plane[0] * h[0] + b.in_plane[1] * h[1] +
              b.in_plane[2] * h[2]) +
            thermal.c0 + thermal.c1 * theta;
      }

      const PlaneStrainStiffness D;
      const ThermalEigenstress   thermal;
      const double               rho;
      const double               c_max;
    };
  } // namespace Materials
} // namespace GrainShear

#endif
