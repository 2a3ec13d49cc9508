#include <grainshear/materials/j2_thermoviscoplastic.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
    namespace
    {
      using Lanes::Double;

      /// Whether x is finite, lane by lane.
      DEAL_II_ALWAYS_INLINE inline Lanes::Mask
      is_finite(const Double &x)
      {
        return (x - x) == Double(0.);
      }

      /**
       * J2Internal::logarithmic_strain() on lanes, the same arithmetic: the
       * series of atanh(x)/x for x ≤ 1/8, std::log1p for the lanes beyond
       * (rare for the steel's elastic strains).
       */
      DEAL_II_ALWAYS_INLINE inline void
      logarithmic_strain(const Double &C00,
                         const Double &C11,
                         const Double &C01,
                         Double       &H00,
                         Double       &H11,
                         Double       &H01)
      {
        const Double m     = 0.5 * (C00 + C11);
        const Double h     = 0.5 * (C00 - C11);
        const Double d     = Lanes::sqrt(h * h + C01 * C01);
        const Double det   = C00 * C11 - C01 * C01;
        const Double inv_m = 1. / m;
        const Double x     = d * inv_m;
        const Double y     = x * x;
        const Double y2    = y * y;
        const Double y4    = y2 * y2;
        Double       g =
          ((1. + y * (1. / 3.)) + y2 * (1. / 5. + y * (1. / 7.)) +
           y4 * ((1. / 9. + y * (1. / 11.)) +
                 y2 * (1. / 13. + y * (1. / 15.)) + y4 * (1. / 17.))) *
          inv_m;
        const Lanes::Mask large = ~(x <= Double(0.125));
        if (Lanes::any(large))
          for (unsigned int l = 0; l < Lanes::width; ++l)
            if (Lanes::lane(large, l))
              g.v[l] = 0.5 * std::log1p(2. * x[l] / (1. - x[l])) / d[l];
        const Double trace_part = 0.25 * Lanes::log(det);
        H00                     = trace_part + 0.5 * g * h;
        H11                     = trace_part - 0.5 * g * h;
        H01                     = 0.5 * g * C01;
      }

      /// J2Thermoviscoplastic::update_lanes().
      GRAINSHEAR_LANE_TARGETS unsigned int
      j2_lanes(const J2Thermoviscoplastic &law,
               const LaneInput            &in,
               LaneOutput                 &out)
      {
        using State                = J2Thermoviscoplastic::State;
        constexpr unsigned int nv  = sizeof(State) / sizeof(double);
        constexpr unsigned int n_q = LaneInput::n_q;
        const double           lambda = law.lambda, mu = law.mu;
        const double           three_K = 3. * lambda + 2. * mu;
        const double           alpha   = law.parameters.thermal_expansion;
        const bool             expands = alpha != 0. && in.has_temperature;
        // The new history starts as the old one (the elastic points keep
        // it); update_point() overwrites that of the points that yield.
        for (unsigned int l = 0; l < Lanes::width; ++l)
          std::memcpy(in.new_state[l], in.old_state[l], n_q * nv * sizeof(double));

        unsigned int n_failed = 0;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Double F00 = Lanes::load(in.deformation_gradient[q][0]),
                         F01 = Lanes::load(in.deformation_gradient[q][1]),
                         F10 = Lanes::load(in.deformation_gradient[q][2]),
                         F11 = Lanes::load(in.deformation_gradient[q][3]);
            const Double T =
              in.has_temperature ?
                Lanes::load(in.temperature[q]) :
                Double(law.parameters.reference_temperature);
            Double Fp00, Fp01, Fp10, Fp11, Fp_zz, ep, s_old;
            for (unsigned int l = 0; l < Lanes::width; ++l)
              {
                const double *state = in.old_state[l] + q * nv;
                Fp00.v[l]           = state[0];
                Fp01.v[l]           = state[1];
                Fp10.v[l]           = state[2];
                Fp11.v[l]           = state[3];
                Fp_zz.v[l]          = state[4];
                ep.v[l]             = state[5];
                s_old.v[l]          = law.flow_stress(state[5], T[l]);
              }
            const Double J = F00 * F11 - F01 * F10;
            // F^p⁻¹ (J2Internal::inverse_2x2), F^e = F F^p⁻¹, C^e, H̄.
            const Double inv  = 1. / (Fp00 * Fp11 - Fp01 * Fp10);
            const Double Pi00 = inv * Fp11, Pi01 = -inv * Fp01,
                         Pi10 = -inv * Fp10, Pi11 = inv * Fp00;
            const Double Fe00 = F00 * Pi00 + F01 * Pi10,
                         Fe01 = F00 * Pi01 + F01 * Pi11,
                         Fe10 = F10 * Pi00 + F11 * Pi10,
                         Fe11 = F10 * Pi01 + F11 * Pi11;
            const Double Ce00 = Fe00 * Fe00 + Fe10 * Fe10,
                         Ce11 = Fe01 * Fe01 + Fe11 * Fe11,
                         Ce01 = Fe00 * Fe01 + Fe10 * Fe11;
            Double H00, H11, H01;
            logarithmic_strain(Ce00, Ce11, Ce01, H00, H11, H01);
            const Lanes::Mask never_yielded = Fp_zz == Double(1.);
            const Double      H_zz =
              Lanes::any(~never_yielded) ?
                     Lanes::select(never_yielded, Double(0.), -Lanes::log(Fp_zz)) :
                     Double(0.);
            const Double tr3 = (H00 + H11 + H_zz) * (1. / 3.);
            const Double d00 = H00 - tr3, d11 = H11 - tr3, dzz = H_zz - tr3;
            const Double dev_norm =
              Lanes::sqrt(d00 * d00 + d11 * d11 + dzz * dzz + 2. * H01 * H01);
            const Double sigma_trial = (std::sqrt(6.) * mu) * dev_norm;

            // The points update_point() must take: invalid input, or yield
            // with time to flow (the conditions of update_point()).
            const Lanes::Mask ok = (J > Double(0.)) & is_finite(sigma_trial) &
                                   is_finite(T) & is_finite(s_old);
            const Lanes::Mask scalar =
              ~ok | ((sigma_trial > s_old) &
                     (Double(in.time_step) > Double(0.)));

            // The elastic response (J2Thermoviscoplastic::stress()).
            const Double theta =
              expands ?
                alpha * (T - law.parameters.expansion_reference_temperature) :
                Double(0.);
            const Double trH  = H00 + H11 + H_zz;
            const Double p    = lambda * trH - three_K * theta;
            const Double T00  = p + 2. * mu * H00;
            const Double T11  = p + 2. * mu * H11;
            const Double T01  = 2. * mu * H01;
            const Double Tzz  = p + 2. * mu * H_zz;
            const Double invC = 1. / (Ce00 * Ce11 - Ce01 * Ce01);
            const Double S00  = invC * (Ce11 * T00 - Ce01 * T01);
            const Double S01  = invC * (Ce11 * T01 - Ce01 * T11);
            const Double S11  = invC * (-Ce01 * T01 + Ce00 * T11);
            const Double FS00 = Fe00 * S00 + Fe01 * S01,
                         FS01 = Fe00 * S01 + Fe01 * S11,
                         FS10 = Fe10 * S00 + Fe11 * S01,
                         FS11 = Fe10 * S01 + Fe11 * S11;
            Lanes::store(FS00 * Pi00 + FS01 * Pi01, out.first_piola[q][0]);
            Lanes::store(FS00 * Pi10 + FS01 * Pi11, out.first_piola[q][1]);
            Lanes::store(FS10 * Pi00 + FS11 * Pi01, out.first_piola[q][2]);
            Lanes::store(FS10 * Pi10 + FS11 * Pi11, out.first_piola[q][3]);
            Lanes::store(Tzz / J, out.sigma_zz[q]);
            Lanes::store(mu * (H00 * H00 + H11 * H11 + 2. * H01 * H01 +
                               H_zz * H_zz) +
                           0.5 * lambda * trH * trH -
                           three_K * theta * (trH - 1.5 * theta),
                         out.stored_energy_density[q]);
            Lanes::store(-three_K * alpha * (trH - 3. * theta),
                         out.temperature_derivative[q]);
            Lanes::store(Double(0.), out.plastic_work_rate[q]);
            Lanes::store(ep, out.plastic_strain[q]);
            Lanes::store(Double(0.), out.plastic_strain_rate[q]);

            if (!Lanes::any(scalar))
              continue;
            J2Thermoviscoplastic::PointInput  point_in;
            J2Thermoviscoplastic::PointOutput point_out;
            point_in.time_step = in.time_step;
            for (unsigned int l = in.lane_begin; l < in.lane_end; ++l)
              if (Lanes::lane(scalar, l))
                {
                  for (unsigned int c = 0; c < 4; ++c)
                    point_in.deformation_gradient[c / 2][c % 2] =
                      in.deformation_gradient[q][c][l];
                  point_in.temperature = T[l];
                  State old, now;
                  std::memcpy(&old, in.old_state[l] + q * nv, sizeof(State));
                  if (!law.update_point(point_in, old, now, point_out) &&
                      n_failed++ == 0)
                    out.first_failed_lane = l;
                  std::memcpy(in.new_state[l] + q * nv, &now, sizeof(State));
                  for (unsigned int c = 0; c < 4; ++c)
                    out.first_piola[q][c][l] =
                      point_out.first_piola[c / 2][c % 2];
                  out.sigma_zz[q][l]              = point_out.sigma_zz;
                  out.stored_energy_density[q][l] = point_out.stored_energy_density;
                  out.plastic_work_rate[q][l]     = point_out.plastic_work_rate;
                  out.plastic_strain[q][l]        = now.plastic_strain;
                  out.plastic_strain_rate[q][l]   = point_out.plastic_strain_rate;
                  out.temperature_derivative[q][l] =
                    point_out.temperature_derivative;
                }
          }
        return n_failed;
      }
    } // namespace



    J2Thermoviscoplastic::J2Thermoviscoplastic(const Parameters &parameters)
      : parameters(parameters)
      , lambda(parameters.youngs_modulus * parameters.poisson_ratio /
               ((1. + parameters.poisson_ratio) *
                (1. - 2. * parameters.poisson_ratio)))
      , mu(parameters.youngs_modulus / (2. * (1. + parameters.poisson_ratio)))
      , inv_alpha(1. / parameters.rate_sensitivity_exponent)
      , inv_beta(1. / parameters.hardening_exponent)
      , inv_three_mu(1. / (3. * mu))
    {
      const Parameters &p = parameters;
      AssertThrow(p.youngs_modulus > 0.,
                  dealii::ExcMessage("J2 steel: E must be positive."));
      AssertThrow(p.poisson_ratio > -1. && p.poisson_ratio < 0.5,
                  dealii::ExcMessage("J2 steel: need -1 < nu < 0.5."));
      AssertThrow(p.density > 0.,
                  dealii::ExcMessage("J2 steel: rho must be positive."));
      AssertThrow(p.yield_stress > 0.,
                  dealii::ExcMessage("J2 steel: sigma0 must be positive."));
      AssertThrow(p.reference_plastic_strain > 0.,
                  dealii::ExcMessage("J2 steel: eps0 must be positive."));
      AssertThrow(p.reference_plastic_strain_rate > 0.,
                  dealii::ExcMessage("J2 steel: eps0_dot must be positive."));
      AssertThrow(p.rate_sensitivity_exponent > 0.,
                  dealii::ExcMessage("J2 steel: alpha_r must be positive."));
      // β > 0 makes s non-decreasing in ε^p, which the bracket of the local
      // solve relies on (class documentation).
      AssertThrow(p.hardening_exponent > 0.,
                  dealii::ExcMessage("J2 steel: beta must be positive."));
      AssertThrow(p.melting_temperature > p.reference_temperature,
                  dealii::ExcMessage(
                    "Materials/Steel/Melting temperature (" +
                    std::to_string(int(p.melting_temperature)) +
                    " K) must exceed Reference temperature (" +
                    std::to_string(int(p.reference_temperature)) + " K)."));
      AssertThrow(p.thermal_softening_exponent > 0.,
                  dealii::ExcMessage("J2 steel: gamma must be positive."));
      AssertThrow(p.melt_residual_fraction > 0. &&
                    p.melt_residual_fraction <= 1.,
                  dealii::ExcMessage(
                    "J2 steel: the melt residual fraction must be in (0, 1]."));
      AssertThrow(p.tolerance > 0. && p.tolerance < 1e-3,
                  dealii::ExcMessage(
                    "J2 steel: the local tolerance must be in (0, 1e-3)."));
      AssertThrow(p.max_iterations > 0,
                  dealii::ExcMessage(
                    "J2 steel: max_iterations must be positive."));
    }



    std::string
    J2Thermoviscoplastic::description() const
    {
      const Parameters  &p = parameters;
      std::ostringstream s;
      s << "J2 thermo-viscoplastic (Eqs. 3-5): E = " << p.youngs_modulus / 1e9
        << " GPa, nu = " << p.poisson_ratio << ", rho = " << p.density
        << " kg/m^3, c1 = " << max_wave_speed()
        << " m/s, sigma0 = " << p.yield_stress / 1e6
        << " MPa, eps0 = " << p.reference_plastic_strain
        << ", eps0_dot = " << p.reference_plastic_strain_rate
        << " 1/s, alpha_r = " << p.rate_sensitivity_exponent
        << ", beta = " << p.hardening_exponent
        << ", T0 = " << p.reference_temperature
        << " K, Tm = " << p.melting_temperature
        << " K, gamma = " << p.thermal_softening_exponent
        << ", residual s/s(T0) at Tm = " << p.melt_residual_fraction;
      return s.str();
    }



    double
    J2Thermoviscoplastic::max_wave_speed() const
    {
      return std::sqrt((lambda + 2. * mu) / parameters.density);
    }



    J2Thermoviscoplastic::State
    J2Thermoviscoplastic::initial_state()
    {
      State state;
      state.Fp[0][0]       = 1.;
      state.Fp[0][1]       = 0.;
      state.Fp[1][0]       = 0.;
      state.Fp[1][1]       = 1.;
      state.Fp_zz          = 1.;
      state.plastic_strain = 0.;
      state.plastic_work   = 0.;
      return state;
    }



    J2Thermoviscoplastic::State
    J2Thermoviscoplastic::unpack(ArrayView<const double> flat)
    {
      AssertDimension(flat.size(), sizeof(State) / sizeof(double));
      State state;
      std::memcpy(&state, flat.data(), sizeof(State));
      return state;
    }



    void
    J2Thermoviscoplastic::pack(const State &state, ArrayView<double> flat)
    {
      AssertDimension(flat.size(), sizeof(State) / sizeof(double));
      std::memcpy(flat.data(), &state, sizeof(State));
    }



    void
    J2Thermoviscoplastic::initialize_state(ArrayView<double> state) const
    {
      pack(initial_state(), state);
    }



    unsigned int
    J2Thermoviscoplastic::update(const BulkInput        &in,
                                 ArrayView<const double> old_state,
                                 ArrayView<double>       new_state,
                                 BulkOutput             &out) const
    {
      const unsigned int n  = in.deformation_gradient.size();
      const unsigned int nv = n_state_variables();
      AssertDimension(old_state.size(), n * nv);
      AssertDimension(new_state.size(), n * nv);
      Assert(in.temperature.size() == 0 || in.temperature.size() == n,
             dealii::ExcDimensionMismatch(in.temperature.size(), n));
      AssertDimension(out.first_piola.size(), n);
      AssertDimension(out.sigma_zz.size(), n);
      AssertDimension(out.stored_energy_density.size(), n);
      AssertDimension(out.plastic_work_rate.size(), n);

      const bool   has_temperature = (in.temperature.size() != 0);
      unsigned int n_failed        = 0;
      PointInput   point_in;
      PointOutput  point_out;
      point_in.time_step = in.time_step;
      for (unsigned int q = 0; q < n; ++q)
        {
          point_in.deformation_gradient = in.deformation_gradient[q];
          // Without a temperature field: T0 of Eq. 5, and no thermal strain.
          point_in.temperature = has_temperature ?
                                   in.temperature[q] :
                                   (parameters.thermal_expansion == 0. ?
                                      parameters.reference_temperature :
                                      parameters.expansion_reference_temperature);
          State old;
          std::memcpy(&old, old_state.data() + q * nv, sizeof(State));
          State      now;
          const bool ok = update_point(point_in, old, now, point_out);
          // On failure update_point returns now = old: the history is never
          // half-updated.
          if (!ok)
            ++n_failed;
          std::memcpy(new_state.data() + q * nv, &now, sizeof(State));
          out.first_piola[q]           = point_out.first_piola;
          out.sigma_zz[q]              = point_out.sigma_zz;
          out.stored_energy_density[q] = point_out.stored_energy_density;
          out.plastic_work_rate[q]     = point_out.plastic_work_rate;
          if (out.plastic_strain.size() != 0)
            out.plastic_strain[q] = now.plastic_strain;
          if (out.plastic_strain_rate.size() != 0)
            out.plastic_strain_rate[q] = point_out.plastic_strain_rate;
          if (out.temperature_derivative.size() != 0)
            out.temperature_derivative[q] = point_out.temperature_derivative;
        }
      return n_failed;
    }



    unsigned int
    J2Thermoviscoplastic::update_lanes(const LaneInput &in,
                                       LaneOutput      &out) const
    {
      return j2_lanes(*this, in, out);
    }
  } // namespace Materials
} // namespace GrainShear
