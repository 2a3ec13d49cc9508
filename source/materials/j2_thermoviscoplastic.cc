#include <grainshear/materials/j2_thermoviscoplastic.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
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
          point_in.temperature          = has_temperature ?
                                            in.temperature[q] :
                                            parameters.reference_temperature;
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
        }
      return n_failed;
    }
  } // namespace Materials
} // namespace GrainShear
