#include <grainshear/materials/bulk_law.h>

namespace GrainShear
{
  namespace Materials
  {
    unsigned int
    BulkLaw::update_lanes(const LaneInput &in, LaneOutput &out) const
    {
      constexpr unsigned int n_q = LaneInput::n_q;
      unsigned int           n_failed = 0;
      for (unsigned int l = in.lane_begin; l < in.lane_end; ++l)
        {
          const BulkLaw &law     = *in.law[l];
          const unsigned int nv  = law.n_state_variables();
          Tensor<2, 2>   F[n_q], P[n_q];
          double         T[n_q], sigma_zz[n_q], W[n_q], Wp[n_q], ep[n_q],
            ep_rate[n_q], dWdT[n_q];
          for (unsigned int q = 0; q < n_q; ++q)
            {
              for (unsigned int c = 0; c < 4; ++c)
                F[q][c / 2][c % 2] = in.deformation_gradient[q][c][l];
              T[q] = in.temperature[q][l];
            }
          BulkInput point_in;
          point_in.deformation_gradient = ArrayView<const Tensor<2, 2>>(F, n_q);
          if (in.has_temperature)
            point_in.temperature = ArrayView<const double>(T, n_q);
          point_in.time_step = in.time_step;
          BulkOutput point_out;
          point_out.first_piola           = ArrayView<Tensor<2, 2>>(P, n_q);
          point_out.sigma_zz              = ArrayView<double>(sigma_zz, n_q);
          point_out.stored_energy_density = ArrayView<double>(W, n_q);
          point_out.plastic_work_rate     = ArrayView<double>(Wp, n_q);
          point_out.plastic_strain        = ArrayView<double>(ep, n_q);
          point_out.plastic_strain_rate   = ArrayView<double>(ep_rate, n_q);
          point_out.temperature_derivative = ArrayView<double>(dWdT, n_q);
          const unsigned int lane_failed = law.update(
            point_in,
            ArrayView<const double>(in.old_state[l], nv == 0 ? 0 : n_q * nv),
            ArrayView<double>(in.new_state[l], nv == 0 ? 0 : n_q * nv),
            point_out);
          if (lane_failed > 0 && n_failed == 0)
            out.first_failed_lane = l;
          n_failed += lane_failed;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              for (unsigned int c = 0; c < 4; ++c)
                out.first_piola[q][c][l] = P[q][c / 2][c % 2];
              out.sigma_zz[q][l]              = sigma_zz[q];
              out.stored_energy_density[q][l] = W[q];
              out.plastic_work_rate[q][l]     = Wp[q];
              out.plastic_strain[q][l]        = ep[q];
              out.plastic_strain_rate[q][l]   = ep_rate[q];
              out.temperature_derivative[q][l] = dWdT[q];
            }
        }
      return n_failed;
    }
  } // namespace Materials
} // namespace GrainShear
