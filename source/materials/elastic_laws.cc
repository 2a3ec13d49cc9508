#include <grainshear/materials/anisotropic_hencky.h>
#include <grainshear/materials/isotropic_hencky.h>

#include <cmath>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
    namespace
    {
      // The batch loop shared by the elastic laws: they carry no history.
      template <typename Law>
      unsigned int
      update_elastic_batch(const Law &law, const BulkInput &in, BulkOutput &out)
      {
        const unsigned int n = in.deformation_gradient.size();
        for (unsigned int q = 0; q < n; ++q)
          {
            law.stress(in.deformation_gradient[q],
                       out.first_piola[q],
                       out.sigma_zz[q],
                       out.stored_energy_density[q]);
            out.plastic_work_rate[q] = 0.;
            if (out.plastic_strain.size() != 0)
              out.plastic_strain[q] = 0.;
            if (out.plastic_strain_rate.size() != 0)
              out.plastic_strain_rate[q] = 0.;
          }
        return 0;
      }

      using Lanes::Double;

      /// The plastic outputs, zero for the elastic laws.
      DEAL_II_ALWAYS_INLINE inline void
      zero_plastic_outputs(LaneOutput &out)
      {
        for (unsigned int q = 0; q < LaneInput::n_q; ++q)
          {
            Lanes::store(Double(0.), out.plastic_work_rate[q]);
            Lanes::store(Double(0.), out.plastic_strain[q]);
            Lanes::store(Double(0.), out.plastic_strain_rate[q]);
          }
      }

      /// IsotropicHencky::stress() on lanes; each lane's λ, μ from its law.
      GRAINSHEAR_LANE_TARGETS unsigned int
      isotropic_hencky_lanes(const LaneInput &in, LaneOutput &out)
      {
        Double lambda, mu;
        for (unsigned int l = 0; l < Lanes::width; ++l)
          {
            const auto &law = static_cast<const IsotropicHencky &>(*in.law[l]);
            lambda.v[l]     = law.lambda;
            mu.v[l]         = law.mu;
          }
        for (unsigned int q = 0; q < LaneInput::n_q; ++q)
          {
            const Double F00 = Lanes::load(in.deformation_gradient[q][0]),
                         F01 = Lanes::load(in.deformation_gradient[q][1]),
                         F10 = Lanes::load(in.deformation_gradient[q][2]),
                         F11 = Lanes::load(in.deformation_gradient[q][3]);
            const Double C00 = F00 * F00 + F10 * F10,
                         C11 = F01 * F01 + F11 * F11,
                         C01 = F00 * F01 + F10 * F11;
            Double       H00, H11, H01;
            const Double detC = hencky_strain(C00, C11, C01, H00, H11, H01);
            const Double trH  = H00 + H11;
            const Double p    = lambda * trH;
            const Double T00  = p + 2. * mu * H00;
            const Double T11  = p + 2. * mu * H11;
            const Double T01  = 2. * mu * H01;
            const Double inv  = 1. / detC;
            // S = C⁻¹ T with C⁻¹ = adj(C)/det C.
            const Double S00 = inv * (C11 * T00 - C01 * T01);
            const Double S01 = inv * (C11 * T01 - C01 * T11);
            const Double S11 = inv * (-C01 * T01 + C00 * T11);
            Lanes::store(F00 * S00 + F01 * S01, out.first_piola[q][0]);
            Lanes::store(F00 * S01 + F01 * S11, out.first_piola[q][1]);
            Lanes::store(F10 * S00 + F11 * S01, out.first_piola[q][2]);
            Lanes::store(F10 * S01 + F11 * S11, out.first_piola[q][3]);
            Lanes::store(p / Lanes::sqrt(detC), out.sigma_zz[q]);
            Lanes::store(mu * (H00 * H00 + H11 * H11 + 2. * H01 * H01) +
                           0.5 * lambda * trH * trH,
                         out.stored_energy_density[q]);
          }
        zero_plastic_outputs(out);
        return 0;
      }

      /// AnisotropicHencky::stress() on lanes; each lane's stiffness from
      /// its law (the grains of a batch differ).
      GRAINSHEAR_LANE_TARGETS unsigned int
      anisotropic_hencky_lanes(const LaneInput &in, LaneOutput &out)
      {
        Double D[3][3], Dzz[3], e[3], e_zz, e_energy;
        for (unsigned int l = 0; l < Lanes::width; ++l)
          {
            const auto &law =
              static_cast<const AnisotropicHencky &>(*in.law[l]);
            for (unsigned int a = 0; a < 3; ++a)
              {
                for (unsigned int b = 0; b < 3; ++b)
                  D[a][b].v[l] = law.D.in_plane[a][b];
                Dzz[a].v[l] = law.D.zz_row[a];
                e[a].v[l]   = law.eigenstress.in_plane[a];
              }
            e_zz.v[l]     = law.eigenstress.zz;
            e_energy.v[l] = law.eigenstress.energy_density;
          }
        for (unsigned int q = 0; q < LaneInput::n_q; ++q)
          {
            const Double F00 = Lanes::load(in.deformation_gradient[q][0]),
                         F01 = Lanes::load(in.deformation_gradient[q][1]),
                         F10 = Lanes::load(in.deformation_gradient[q][2]),
                         F11 = Lanes::load(in.deformation_gradient[q][3]);
            const Double C00 = F00 * F00 + F10 * F10,
                         C11 = F01 * F01 + F11 * F11,
                         C01 = F00 * F01 + F10 * F11;
            Double       h[3];
            hencky_strain(C00, C11, C01, h[0], h[1], h[2]);
            h[2] = 2. * h[2];
            Double s[3];
            for (unsigned int a = 0; a < 3; ++a)
              s[a] = D[a][0] * h[0] + D[a][1] * h[1] + D[a][2] * h[2] - e[a];
            Lanes::store(F00 * s[0] + F01 * s[2], out.first_piola[q][0]);
            Lanes::store(F00 * s[2] + F01 * s[1], out.first_piola[q][1]);
            Lanes::store(F10 * s[0] + F11 * s[2], out.first_piola[q][2]);
            Lanes::store(F10 * s[2] + F11 * s[1], out.first_piola[q][3]);
            const Double J = F00 * F11 - F01 * F10;
            Lanes::store(
              (Dzz[0] * h[0] + Dzz[1] * h[1] + Dzz[2] * h[2] - e_zz) / J,
              out.sigma_zz[q]);
            Lanes::store(0.5 * ((s[0] - e[0]) * h[0] + (s[1] - e[1]) * h[1] +
                                (s[2] - e[2]) * h[2]) +
                           e_energy,
                         out.stored_energy_density[q]);
          }
        zero_plastic_outputs(out);
        return 0;
      }

      // The keys of lane_group(): one per class.
      const char isotropic_hencky_group  = 0;
      const char anisotropic_hencky_group = 0;
    } // namespace

    IsotropicHencky::IsotropicHencky(const Parameters &parameters)
      : parameters(parameters)
      , lambda(parameters.youngs_modulus * parameters.poisson_ratio /
               ((1. + parameters.poisson_ratio) *
                (1. - 2. * parameters.poisson_ratio)))
      , mu(parameters.youngs_modulus / (2. * (1. + parameters.poisson_ratio)))
    {}

    std::string
    IsotropicHencky::description() const
    {
      std::ostringstream s;
      s << "isotropic Hencky: E = " << parameters.youngs_modulus / 1e9
        << " GPa, nu = " << parameters.poisson_ratio
        << ", rho = " << parameters.density
        << " kg/m^3, c1 = " << max_wave_speed()
        << " m/s, cs = " << std::sqrt(mu / density()) << " m/s";
      return s.str();
    }

    double
    IsotropicHencky::max_wave_speed() const
    {
      return std::sqrt((lambda + 2. * mu) / parameters.density);
    }

    unsigned int
    IsotropicHencky::update(const BulkInput &in,
                            ArrayView<const double>,
                            ArrayView<double>,
                            BulkOutput &out) const
    {
      return update_elastic_batch(*this, in, out);
    }

    const void *
    IsotropicHencky::lane_group() const
    {
      return &isotropic_hencky_group;
    }

    unsigned int
    IsotropicHencky::update_lanes(const LaneInput &in, LaneOutput &out) const
    {
      return isotropic_hencky_lanes(in, out);
    }

    AnisotropicHencky::AnisotropicHencky(
      const PlaneStrainStiffness   &stiffness,
      const double                  density,
      const PlaneStrainEigenstress &eigenstress)
      : D(stiffness)
      , eigenstress(eigenstress)
      , rho(density)
      , c_max(max_in_plane_wave_speed(stiffness, density))
    {}

    std::string
    AnisotropicHencky::description() const
    {
      std::ostringstream s;
      s << "anisotropic Hencky (S = C:H): D11 = " << D.in_plane[0][0] / 1e9
        << " GPa, D22 = " << D.in_plane[1][1] / 1e9
        << " GPa, D33 = " << D.in_plane[2][2] / 1e9 << " GPa, rho = " << rho
        << " kg/m^3, c_max = " << c_max << " m/s";
      if (eigenstress.energy_density != 0.)
        s << ", residual eigenstress (" << eigenstress.in_plane[0] / 1e6 << ", "
          << eigenstress.in_plane[1] / 1e6 << ", "
          << eigenstress.in_plane[2] / 1e6 << ") MPa";
      return s.str();
    }

    unsigned int
    AnisotropicHencky::update(const BulkInput &in,
                              ArrayView<const double>,
                              ArrayView<double>,
                              BulkOutput &out) const
    {
      return update_elastic_batch(*this, in, out);
    }

    const void *
    AnisotropicHencky::lane_group() const
    {
      return &anisotropic_hencky_group;
    }

    unsigned int
    AnisotropicHencky::update_lanes(const LaneInput &in, LaneOutput &out) const
    {
      return anisotropic_hencky_lanes(in, out);
    }
  } // namespace Materials
} // namespace GrainShear
