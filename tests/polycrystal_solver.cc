// Polycrystal specimen with cohesive grain boundaries in the whole solver.
// Setup of every run: no flyer (Geometry/Stack/Flyer = false), the specimen
// (L = 8 um periodic, H = 20 um, 40 Voronoi grains of d = 2 um, seed 1,
// polycrystal element size 1 um) moves at V0 onto an elastic steel target
// layer (H1 = 5 um) through a frictionless contact interface; isotropic
// ceramic (E = 380 GPa, nu = 0.22, rho = 3980: c1 = 10440.6 m/s, P-wave
// modulus M = 433.8 GPa), free specimen top, heat off. References:
// (a) Wave speed (1-D elastic wave theory; the compliance of intact cohesive
//     springs, materials/cohesive_triangular.h and doc/user_guide.md: a grain
//     of size d loses a fraction E/(k_n d) of its stiffness, wave speeds
//     drop by about half of that). V0 = 20 m/s, T_max = 5 GPa fixed (the
//     boundaries stay intact), absorbing bottom: the compression crosses the
//     specimen, reflects at its free top as a release, and the rear velocity
//     drops (half level) at t = H1/c_steel + 2H/c1. Checked: without
//     interfaces (Specimen mesh = structured, same contact interface) the
//     drop comes within 2 % of that time; with Initial stiffness k0 =
//     2e4 GPa/um the polycrystal's delay over the structured specimen is
//     below E/(k0 d) = 0.95 % of 2H/c1 (no significant compliance); and the
//     delay is the springs': from k0 = 2e4 to 5e3 GPa/um it grows by
//     M L_A/4 (1/k1 - 1/k2) of 2H/c1 within 25 %, L_A the grain-boundary
//     length per area (a plane wave crosses boundaries of normal angle theta
//     at a rate L_A |n_y| and each opens sigma |n_y|/k: strain sigma L_A/(2k)).
// (b) Spall (1-D elastic wave theory, impedance matching): V0 = 50 m/s,
//     fixed T_max = 0.5 GPa, K_IC = 1.7 MPa m^1/2, k0 = 2e4 GPa/um, free
//     top and bottom. Impact stress sigma = Zc Zs/(Zc + Zs) V0 = 1.109 GPa
//     (Zc = 41.55, Zs = 47.55 MPa s/m); the release from the target's free
//     back enters the specimen with 2 Zc/(Zc + Zs) = 0.933 of it and meets
//     the release from the specimen's free top at y' = H - H1 c1/c_steel =
//     11.4 um above the interface at t = 2 H1/c_steel + y'/c1 = 2.74 ns:
//     tension 0.933 sigma = 1.03 GPa = 2.07 T_max. Checked: no facet fails
//     before 2.74 ns, facets fail after; the cohesive dissipation satisfies
//     G_IC L_failed <= D <= G_IC (L_failed + L_softening) (a failed point
//     has dissipated G_IC, a softening one less, an intact one nothing;
//     G_IC = K_IC^2 (1 - nu^2)/E with the toughness E = 473.1 GPa, nu =
//     0.178: 5.915 J/m^2; lengths from the cracked fractions and the total
//     grain-boundary length); the energy balance error is at most 1.5 % of
//     E0 = rho_c L H V0^2/2, almost all of it the plastic-impact loss of the
//     two contact surface node rows at first contact (about 0.8 % E0 here,
//     doc/contact_kernel.md), and changes by less than 0.2 % E0 after it
//     (during the cracking).
// (c) The spall run's rounded histories and failed-facet count are printed:
//     the .mpirun=1 and .mpirun=2 outputs agree to round-off (3e-4 relative
//     in v_rear at 4 ns, which can move the last printed digit).
#include <iomanip>
#include <sstream>

#include "polycrystal_runs.h"
#include "simulation.h"
#include "tests.h"

namespace
{
  using GrainShearTests::rounded;
  using Row = GrainShear::Output::HistoryRow;
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(5);

  const double E = 380e9, nu = 0.22, rho = 3980.;
  const double M  = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double c1 = std::sqrt(M / rho);
  const double c_steel =
    std::sqrt(214.3e9 * (1 - 0.299) / ((1 + 0.299) * (1 - 2 * 0.299)) / 7861.);
  const double H = 20e-6, H1 = 5e-6, L = 8e-6, d = 2e-6;
  const double transit = 2 * H / c1;

  // (a) wave speed.
  double     plateau_s, plateau_stiff, plateau_soft;
  const auto rows_s = GrainShearTests::run_simulation(
    GrainShearTests::polycrystal_run("structured", 20, 5, 2e4, "absorbing", 0.006, "output_wave_s"));
  const double t_s = GrainShearTests::release_arrival(rows_s, plateau_s);
  double       total_length = 0;
  bool         intact       = true;
  auto         inspect      = [&](const GrainShear::Solver::TimeLoop &loop) {
    total_length = loop.has_grain_boundaries() ?
                     loop.cohesive_force().total_length() :
                     0.;
  };
  const auto rows_stiff = GrainShearTests::run_simulation(
    GrainShearTests::polycrystal_run("polycrystal", 20, 5, 2e4, "absorbing", 0.006, "output_wave_p1"),
    nullptr,
    inspect);
  const auto rows_soft = GrainShearTests::run_simulation(
    GrainShearTests::polycrystal_run("polycrystal", 20, 5, 5e3, "absorbing", 0.006, "output_wave_p2"));
  for (const auto *rows : {&rows_stiff, &rows_soft})
    intact = intact && rows->back().n_failed_facets == 0 &&
             rows->back().cracked_fraction_softening == 0;
  const double t_stiff = GrainShearTests::release_arrival(rows_stiff, plateau_stiff);
  const double t_soft  = GrainShearTests::release_arrival(rows_soft, plateau_soft);
  const double t_ref   = H1 / c_steel + transit;
  const double L_A     = total_length / (L * H);
  const double delay_stiff = (t_stiff - t_s) / transit;
  const double delay_soft  = (t_soft - t_s) / transit;
  const double growth_ref  = M * L_A / 4 * (1 / 5e18 - 1 / 2e19);
  dealii::deallog << "wave: grain boundaries intact at V0 = 20 m/s: " << intact
                  << std::endl;
  dealii::deallog << "wave: structured release arrival within 2 % of "
                     "H1/c_steel + 2H/c1 = "
                  << rounded(t_ref * 1e9, 4)
                  << " ns: " << (std::abs(t_s / t_ref - 1) < 0.02) << std::endl;
  dealii::deallog << "wave: polycrystal (k0 = 2e4 GPa/um) delay below E/(k0 d) "
                  << rounded(E / (2e19 * d)) << " of 2H/c1: "
                  << (std::abs(delay_stiff) < E / (2e19 * d)) << std::endl;
  dealii::deallog << "wave: delay growth k0 = 2e4 -> 5e3 GPa/um within 25 % of "
                     "M L_A/4 (1/k1 - 1/k2) = "
                  << rounded(growth_ref) << ": "
                  << (std::abs((delay_soft - delay_stiff) / growth_ref - 1) <
                      0.25)
                  << std::endl;
  std::cout << "wave: t_ref " << t_ref << " t_s " << t_s << " t_stiff "
            << t_stiff << " t_soft " << t_soft << " delay_stiff "
            << delay_stiff << " delay_soft " << delay_soft << " growth "
            << delay_soft - delay_stiff << " ref " << growth_ref << " L_A "
            << L_A << std::endl;

  // (b) spall.
  const double V0       = 50;
  const double Zc       = rho * c1, Zs = 7861. * c_steel;
  const double sigma    = Zc * Zs / (Zc + Zs) * V0;
  const double tension  = 2 * Zc / (Zc + Zs) * sigma;
  const double y_meet   = H - H1 * c1 / c_steel;
  const double t_meet   = 2 * H1 / c_steel + y_meet / c1;
  const double G_IC     = 1.7e6 * 1.7e6 * (1 - 0.178 * 0.178) / 473.1e9;
  unsigned int n_facets = 0;
  const auto   rows     = GrainShearTests::run_simulation(
    GrainShearTests::polycrystal_run("polycrystal", V0, 0.5, 2e4, "free", 0.006, "output_spall"),
    nullptr,
    [&](const GrainShear::Solver::TimeLoop &loop) {
      total_length = loop.cohesive_force().total_length();
      n_facets     = loop.cohesive_force().n_facets();
    });
  dealii::deallog << "spall: tension 0.933 sigma = " << rounded(tension * 1e-9)
                  << " GPa at y' = " << rounded(y_meet * 1e6)
                  << " um, t = " << rounded(t_meet * 1e9) << " ns" << std::endl;
  dealii::deallog << "spall: " << n_facets << " facets, "
                  << rounded(total_length * 1e6, 4) << " um" << std::endl;
  double first_failure = NAN, error_after_impact = NAN;
  for (const auto &r : rows)
    {
      if (std::isnan(first_failure) && r.n_failed_facets > 0)
        first_failure = r.time;
      if (std::isnan(error_after_impact) && r.time >= 0.5e-9)
        error_after_impact = r.energy_balance_error;
    }
  const Row   &last = rows.back();
  const double E0   = 0.5 * rho * L * H * V0 * V0;
  const double L_f  = last.cracked_fraction_failed * total_length;
  const double L_s  = last.cracked_fraction_softening * total_length;
  const double D    = last.cohesive_dissipated_energy;
  dealii::deallog << "spall: no facet fails before the release waves meet, "
                     "some after: "
                  << (first_failure > t_meet) << std::endl;
  dealii::deallog << "spall: G_IC L_failed <= D <= G_IC (L_failed + "
                     "L_softening): "
                  << (G_IC * L_f <= D * (1 + 1e-9) &&
                      D <= G_IC * (L_f + L_s) * (1 + 1e-9))
                  << std::endl;
  dealii::deallog << "spall: energy balance error below 1.5 % E0, change after "
                     "the first contact below 0.2 % E0: "
                  << (std::abs(last.energy_balance_error) < 0.015 * E0 &&
                      std::abs(last.energy_balance_error - error_after_impact) <
                        0.002 * E0)
                  << std::endl;
  std::cout << "spall: first failure " << first_failure << " t_meet " << t_meet
            << " D " << D << " G L_f " << G_IC * L_f << " G (L_f + L_s) "
            << G_IC * (L_f + L_s) << " error " << last.energy_balance_error / E0
            << " after impact " << error_after_impact / E0 << " E0 " << E0
            << std::endl;

  // (c) rounded histories of the cracking run (compared between 1 and 2
  // ranks through the .output files). D to two digits, and no softening
  // fraction: softening amplifies the round-off of the different summation
  // order on 2 ranks (relative 2e-5 in D; the softening length differed by
  // 1e-3 of itself at 6 ns, when a point crosses lambda_cr a step apart).
  for (const auto &r : rows)
    if (std::fmod(r.time + 1e-13, 1e-9) < 5e-12)
      dealii::deallog << "t_ns " << rounded(r.time * 1e9, 3) << " v_rear "
                      << rounded(r.normal_velocity_rear, 3) << " D "
                      << rounded(r.cohesive_dissipated_energy, 2)
                      << " failed " << rounded(r.cracked_fraction_failed)
                      << " n_failed " << r.n_failed_facets << std::endl;
  dealii::deallog << "spall: failed facets at the end " << last.n_failed_facets
                  << ", D/E0 " << rounded(D / E0) << std::endl;
  dealii::deallog << "OK" << std::endl;
}
