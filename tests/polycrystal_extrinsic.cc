// Intrinsic versus extrinsic grain boundaries (Materials/Grain boundaries/
// Activation) on the polycrystal solver runs of polycrystal_solver
// (tests/polycrystal_runs.h: 8 x 20 um specimen of 40 grains of d = 2 um,
// isotropic ceramic E = 380 GPa, nu = 0.22, rho = 3980, c1 = 10440.6 m/s,
// onto an elastic steel target through a frictionless contact interface).
// The intrinsic runs use Initial stiffness k0 = 2e4 GPa/um, whose
// artificial compliance, by the argument of polycrystal_solver (a), delays
// waves and lowers plateaus by at most E/(k0 d) = 0.95 % (of 2H/c1, and
// relative); the extrinsic ties have none. References:
// (a) Wave, V0 = 20 m/s, T_max = 5 GPa fixed (no facet releases), absorbing
//     bottom: the extrinsic rear velocity history agrees with the intrinsic
//     one within that bound: its release arrival (half level of the
//     plateau, as in polycrystal_solver) within E/(k0 d) 2H/c1, its plateau
//     (mean over 2-4 ns) within E/(k0 d), and the whole 6 ns: for every t,
//     the intrinsic history somewhere in [t, t (1 + E/(k0 d))] (delayed by
//     at most the compliance) comes within E/(k0 d) of the plateau of the
//     extrinsic v(t) (measured: 0.46 % of the plateau). Without compliance the
//     extrinsic arrival is that of the structured specimen without grain
//     boundaries, up to the difference of the two meshes: within half the
//     compliance bound, E/(k0 d) 2H/c1 / 2 = 18 ps (measured 11 ps, 0.30 % of
//     2H/c1, against 33 ps for the intrinsic run). The time step: the
//     extrinsic run has the bulk step (safety 0.5 x the smallest transit
//     time), the intrinsic one is lowered by the springs (measured ratio
//     2.7).
// (b) Spall, V0 = 50 m/s, Weibull strengths of the paper's modulus m = 3
//     (scales T0 = 0.5 GPa, K0 = 1.7 MPa m^1/2), free top and bottom, six
//     strength seeds: the failed fraction of the grain-boundary length after
//     6 ns. The tolerance is the ensemble's: sigma, the standard deviation
//     of the intrinsic failed fraction over the seeds (measured 0.007, 8 %
//     of the mean). Checked: for each seed the extrinsic fraction lies within
//     2 sigma of the intrinsic one (measured: within 0.55 sigma), the two
//     ensemble means within 2 standard errors (2 sigma/sqrt 6), and every
//     extrinsic run balances its energy to 1.5 % of E0 = rho_c L H V0^2/2 as
//     the intrinsic spall of polycrystal_solver does.
// Only checks and 2-digit statistics are printed (on 2 ranks the figures
// were the same to 6 digits; that run takes 4x longer, so the test is
// serial; cohesive_extrinsic_two_grain_bar checks the ties on 2 ranks).
#include <iomanip>
#include <limits>
#include <sstream>

#include "polycrystal_runs.h"
#include "simulation.h"
#include "tests.h"

namespace
{
  using GrainShearTests::rounded;
  using Row = GrainShear::Output::HistoryRow;

  /// v(t) of a history, linearly interpolated (the last value beyond it).
  double
  velocity_at(const std::vector<Row> &rows, const double t)
  {
    for (unsigned int i = 1; i < rows.size(); ++i)
      if (rows[i].time >= t)
        {
          const double s = (t - rows[i - 1].time) / (rows[i].time - rows[i - 1].time);
          return (1 - s) * rows[i - 1].normal_velocity_rear +
                 s * rows[i].normal_velocity_rear;
        }
    return rows.empty() ? 0. : rows.back().normal_velocity_rear;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(5);
  using GrainShearTests::polycrystal_run;
  using GrainShearTests::run_simulation;

  const double E = 380e9, rho = 3980., k0 = 2e19, d = 2e-6;
  const double H = 20e-6, L = 8e-6;
  const double c1 = std::sqrt(E * (1 - 0.22) / ((1 + 0.22) * (1 - 2 * 0.22)) / rho);
  const double transit = 2 * H / c1, bound = E / (k0 * d);
  const std::string extrinsic = "  set Activation = extrinsic\n";

  // (a) wave.
  GrainShear::Solver::StableTimeStep dt_s, dt_i, dt_e;
  const auto rows_s = run_simulation(
    polycrystal_run("structured", 20, 5, 2e4, "absorbing", 0.006, "out_s"), &dt_s);
  const auto rows_i = run_simulation(
    polycrystal_run("polycrystal", 20, 5, 2e4, "absorbing", 0.006, "out_i"), &dt_i);
  const auto rows_e = run_simulation(
    polycrystal_run("polycrystal", 20, 5, 2e4, "absorbing", 0.006, "out_e", extrinsic),
    &dt_e);
  double       p_s, p_i, p_e;
  const double t_s = GrainShearTests::release_arrival(rows_s, p_s);
  const double t_i = GrainShearTests::release_arrival(rows_i, p_i);
  const double t_e = GrainShearTests::release_arrival(rows_e, p_e);
  // The compliance delays by at most E/(k0 d) of the travel time and
  // changes amplitudes by at most E/(k0 d): for every t, v_int somewhere in
  // [t, t (1 + E/(k0 d))] must be within E/(k0 d) of the plateau of v_ext(t).
  double worst_v = 0;
  for (const auto &r : rows_e)
    {
      double best = std::numeric_limits<double>::max();
      for (unsigned int k = 0; k <= 20; ++k)
        best = std::min(best,
                        std::abs(r.normal_velocity_rear -
                                 velocity_at(rows_i, r.time * (1 + bound * k / 20.))));
      worst_v = std::max(worst_v, best);
    }
  dealii::deallog << "wave: E/(k0 d) = " << rounded(bound, 2) << std::endl;
  dealii::deallog << "wave: extrinsic arrival within E/(k0 d) 2H/c1 of the "
                     "intrinsic: "
                  << (std::abs(t_e - t_i) < bound * transit)
                  << ", plateau within E/(k0 d): "
                  << (std::abs(p_e / p_i - 1) < bound)
                  << ", whole history within the delay and amplitude bounds: "
                  << (worst_v < bound * p_i) << std::endl;
  dealii::deallog << "wave: extrinsic arrival within E/(k0 d) H/c1 of the "
                     "structured specimen's: "
                  << (std::abs(t_e - t_s) < 0.5 * bound * transit) << std::endl;
  const double bulk = 0.5 * dt_e.transit; // Safety factor 0.5
  dealii::deallog << "time step: extrinsic = the bulk step: "
                  << (std::abs(dt_e.dt / bulk - 1) < 1e-12 && !dt_e.cohesive_limited)
                  << ", intrinsic lowered by the springs: "
                  << (dt_i.cohesive_limited && dt_i.dt < dt_e.dt)
                  << ", ratio " << rounded(dt_e.dt / dt_i.dt, 2) << std::endl;
  std::cout << "wave: t_s " << t_s << " t_i " << t_i << " t_e " << t_e
            << " (t_i - t_e)/(2H/c1) " << (t_i - t_e) / transit << " plateaus "
            << p_s << " " << p_i << " " << p_e << " worst history difference "
            << worst_v / p_i << " of the plateau, dt " << dt_i.dt << " " << dt_e.dt
            << std::endl;

  // (b) spall ensemble.
  const unsigned int  n_seeds = 6;
  std::vector<double> failed[2];
  double              worst_error = 0;
  const double        E0 = 0.5 * rho * L * H * 50. * 50.;
  for (unsigned int seed = 1; seed <= n_seeds; ++seed)
    for (const unsigned int e : {0u, 1u})
      {
        const std::string gb =
          "  set Strength distribution = Weibull\n  set Seed = " +
          std::to_string(seed) + "\n" + (e ? extrinsic : "");
        const auto rows = run_simulation(
          polycrystal_run("polycrystal", 50, 0.5, 2e4, "free", 0.006, "out_spall", gb));
        failed[e].push_back(rows.back().cracked_fraction_failed);
        if (e)
          worst_error =
            std::max(worst_error, std::abs(rows.back().energy_balance_error) / E0);
        std::cout << "spall seed " << seed << (e ? " extrinsic" : " intrinsic")
                  << ": failed " << rows.back().cracked_fraction_failed
                  << ", softening " << rows.back().cracked_fraction_softening
                  << ", D " << rows.back().cohesive_dissipated_energy
                  << ", energy error / E0 "
                  << rows.back().energy_balance_error / E0 << std::endl;
      }
  double mean[2] = {0, 0}, sigma = 0, worst = 0;
  for (unsigned int e = 0; e < 2; ++e)
    for (const double f : failed[e])
      mean[e] += f / n_seeds;
  for (const double f : failed[0])
    sigma += (f - mean[0]) * (f - mean[0]) / (n_seeds - 1);
  sigma = std::sqrt(sigma);
  for (unsigned int s = 0; s < n_seeds; ++s)
    worst = std::max(worst, std::abs(failed[1][s] - failed[0][s]));
  dealii::deallog << "spall: intrinsic failed fraction over " << n_seeds
                  << " seeds: mean " << rounded(mean[0], 2) << ", sigma "
                  << rounded(sigma, 1) << std::endl;
  dealii::deallog << "spall: extrinsic within 2 sigma of the intrinsic, seed "
                     "by seed: "
                  << (worst < 2 * sigma) << "; means within 2 sigma/sqrt("
                  << n_seeds << "): "
                  << (std::abs(mean[1] - mean[0]) < 2 * sigma / std::sqrt(n_seeds))
                  << "; energy balance within 1.5 % E0: " << (worst_error < 0.015)
                  << std::endl;
  std::cout << "spall: means " << mean[0] << " " << mean[1] << " sigma " << sigma
            << " worst seed difference " << worst << " = " << worst / sigma
            << " sigma, worst energy error " << worst_error << std::endl;
  dealii::deallog << "OK" << std::endl;
}
