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
        const bool with_T    = in.temperature.size() != 0;
        const bool with_dWdT = out.temperature_derivative.size() != 0;
        for (unsigned int q = 0; q < n; ++q)
          {
            law.stress(in.deformation_gradient[q],
                       out.first_piola[q],
                       out.sigma_zz[q],
                       out.stored_energy_density[q],
                       with_T ? law.theta(in.temperature[q]) : 0.,
                       with_dWdT ? &out.temperature_derivative[q] : nullptr);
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
        Double lambda, mu, alpha, T0, three_K;
        bool   expands = false;
        for (unsigned int l = 0; l < Lanes::width; ++l)
          {
            const auto &law = static_cast<const IsotropicHencky &>(*in.law[l]);
            lambda.v[l]     = law.lambda;
            mu.v[l]         = law.mu;
            alpha.v[l]      = law.parameters.thermal_expansion;
            T0.v[l]         = law.parameters.expansion_reference_temperature;
            three_K.v[l]    = 3. * law.lambda + 2. * law.mu;
            expands         = expands || law.parameters.thermal_expansion != 0.;
          }
        expands = expands && in.has_temperature;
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
            // θ = α (T − T0): the isotropic thermal strain moves the
            // pressure only.
            const Double theta =
              expands ? alpha * (Lanes::load(in.temperature[q]) - T0) :
                        Double(0.);
            const Double p    = lambda * trH - three_K * theta;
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
                           0.5 * lambda * trH * trH -
                           three_K * theta * (trH - 1.5 * theta),
                         out.stored_energy_density[q]);
            Lanes::store(-three_K * alpha * (trH - 3. * theta),
                         out.temperature_derivative[q]);
          }
        zero_plastic_outputs(out);
        return 0;
      }

      /// AnisotropicHencky::stress() on lanes; each lane's stiffness from
      /// its law (the grains of a batch differ).
      GRAINSHEAR_LANE_TARGETS unsigned int
      anisotropic_hencky_lanes(const LaneInput &in, LaneOutput &out)
      {
        Double D[3][3], Dzz[3], r[3], r_zz, r_energy, beta[3], beta_zz, c0,
          c1, T0;
        bool expands = false;
        for (unsigned int l = 0; l < Lanes::width; ++l)
          {
            const auto &law =
              static_cast<const AnisotropicHencky &>(*in.law[l]);
            const ThermalEigenstress &th = law.thermal;
            for (unsigned int a = 0; a < 3; ++a)
              {
                for (unsigned int b = 0; b < 3; ++b)
                  D[a][b].v[l] = law.D.in_plane[a][b];
                Dzz[a].v[l]  = law.D.zz_row[a];
                r[a].v[l]    = th.residual.in_plane[a];
                beta[a].v[l] = th.expands ? th.per_kelvin.in_plane[a] : 0.;
              }
            r_zz.v[l]     = th.residual.zz;
            r_energy.v[l] = th.residual.energy_density;
            beta_zz.v[l]  = th.expands ? th.per_kelvin.zz : 0.;
            c0.v[l]       = th.expands ? th.c0 : 0.;
            c1.v[l]       = th.expands ? th.c1 : 0.;
            T0.v[l]       = th.reference_temperature;
            expands       = expands || th.expands;
          }
        expands = expands && in.has_temperature;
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
            const Double theta =
              expands ? Lanes::load(in.temperature[q]) - T0 : Double(0.);
            Double e[3], s[3];
            for (unsigned int a = 0; a < 3; ++a)
              {
                e[a] = r[a] + beta[a] * theta;
                s[a] = D[a][0] * h[0] + D[a][1] * h[1] + D[a][2] * h[2] - e[a];
              }
            Lanes::store(F00 * s[0] + F01 * s[2], out.first_piola[q][0]);
            Lanes::store(F00 * s[2] + F01 * s[1], out.first_piola[q][1]);
            Lanes::store(F10 * s[0] + F11 * s[2], out.first_piola[q][2]);
            Lanes::store(F10 * s[2] + F11 * s[1], out.first_piola[q][3]);
            const Double J = F00 * F11 - F01 * F10;
            Lanes::store((Dzz[0] * h[0] + Dzz[1] * h[1] + Dzz[2] * h[2] -
                          r_zz - beta_zz * theta) /
                           J,
                         out.sigma_zz[q]);
            Lanes::store(0.5 * ((s[0] - e[0]) * h[0] + (s[1] - e[1]) * h[1] +
                                (s[2] - e[2]) * h[2]) +
                           r_energy + c0 * theta + 0.5 * c1 * theta * theta,
                         out.stored_energy_density[q]);
            Lanes::store(-(beta[0] * h[0] + beta[1] * h[1] + beta[2] * h[2]) +
                           c0 + c1 * theta,
                         out.temperature_derivative[q]);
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
      if (parameters.thermal_expansion != 0.)
        s << ", alpha = " << 1e6 * parameters.thermal_expansion
          << "e-6/K from " << parameters.expansion_reference_temperature
          << " K";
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

    AnisotropicHencky::AnisotropicHencky(const PlaneStrainStiffness &stiffness,
                                         const double                density,
                                         const ThermalEigenstress   &thermal)
      : D(stiffness)
      , thermal(thermal)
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
      const auto &r = thermal.residual;
      if (r.energy_density != 0.)
        s << ", residual eigenstress (" << r.in_plane[0] / 1e6 << ", "
          << r.in_plane[1] / 1e6 << ", " << r.in_plane[2] / 1e6 << ") MPa";
      if (thermal.expands)
        s << ", thermal stress (" << thermal.per_kelvin.in_plane[0] / 1e6
          << ", " << thermal.per_kelvin.in_plane[1] / 1e6 << ", "
          << thermal.per_kelvin.in_plane[2] / 1e6 << ") MPa/K from "
          << thermal.reference_temperature << " K";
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
