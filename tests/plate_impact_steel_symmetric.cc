// Steel-steel bonded symmetric impact, periodic in x, absorbing top and bottom.
// Reference (1-D elastic wave theory, doc/model.md): with equal
// impedances the interface jumps to v0/2, so the free-surface velocities at
// y = 0 (2 x particle velocity) settle at V0 cos(a) = 140.76 m/s and
// V0 sin(a) = 45.73 m/s (V0 = 148 m/s, a = 18 deg); the normal wave reaches
// y = 0 at H1/c1 and the shear wave at H1/cs (c1 = 6049.4, cs = 3239.3 m/s for
// E = 214.3 GPa, nu = 0.299, rho = 7861); the interface tractions are
// rho c1 u_fs / 2 = 3.348 GPa and rho cs v_fs / 2 = 0.5822 GPa.
// Checked: plateau errors below 0.5 %, arrival within one element transit
// time h/c, tractions within 0.5 %.
#include "simulation.h"
#include "tests.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(5);
  using Row = GrainShear::Output::HistoryRow;

  const std::string prm =
    "subsection Geometry\n subsection Stack\n  set Width = 4\n"
    "  set Specimen height = 40\n  set Anvil layer height = 20\n"
    "  set Element size = 0.5\n  set Maximum element size = 0.5\n end\nend\n"
    "subsection Solver\n subsection Time stepping\n  set End time = 0.04\n end\nend\n" +
    GrainShearTests::steel_specimen() +
    GrainShearTests::quiet_output("output_steel_symmetric", 1e-6);
  GrainShear::Solver::StableTimeStep dt;
  const auto rows = GrainShearTests::run_simulation(prm, &dt);

  const double V0 = 148., alpha = 18. * M_PI / 180.;
  const double E = 214.3e9, nu = 0.299, rho = 7861.;
  const double mu     = E / (2 * (1 + nu)),
               lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double c1     = std::sqrt((lambda + 2 * mu) / rho),
               cs     = std::sqrt(mu / rho);
  const double H1 = 20e-6, h = 0.5e-6;

  auto u_fs = [](const Row &r) { return 2. * r.normal_velocity_rear; };
  auto v_fs = [](const Row &r) { return 2. * r.transverse_velocity_rear; };
  const double u_plateau =
    GrainShearTests::window_mean(rows, u_fs, 15e-9, 40e-9);
  const double v_plateau =
    GrainShearTests::window_mean(rows, v_fs, 20e-9, 40e-9);
  const double sigma = GrainShearTests::window_mean(
    rows,
    [](const Row &r) { return r.interface_normal_traction; },
    15e-9,
    40e-9);
  const double tau = GrainShearTests::window_mean(
    rows,
    [](const Row &r) { return r.interface_shear_traction; },
    20e-9,
    40e-9);

  const double u_error = std::abs(u_plateau / (V0 * std::cos(alpha)) - 1.);
  const double v_error = std::abs(v_plateau / (V0 * std::sin(alpha)) - 1.);
  dealii::deallog << "reference plateaus V0 cos a, V0 sin a (m/s): "
                  << V0 * std::cos(alpha) << " " << V0 * std::sin(alpha)
                  << std::endl;
  dealii::deallog << "plateau errors below 0.5 %: "
                  << (u_error < 5e-3 && v_error < 5e-3) << std::endl;

  const double t_normal =
    GrainShearTests::crossing_time(rows, u_fs, 0.5 * u_plateau);
  const double t_shear =
    GrainShearTests::crossing_time(rows, v_fs, 0.5 * v_plateau);
  dealii::deallog << "normal arrival within h/c1 of H1/c1: "
                  << (std::abs(t_normal - H1 / c1) < h / c1) << std::endl;
  dealii::deallog << "shear arrival within h/cs of H1/cs: "
                  << (std::abs(t_shear - H1 / cs) < h / cs) << std::endl;

  const double sigma_ref = rho * c1 * V0 * std::cos(alpha) / 2.;
  const double tau_ref   = rho * cs * V0 * std::sin(alpha) / 2.;
  dealii::deallog << "interface tractions within 0.5 % of rho c u_fs / 2: "
                  << (std::abs(sigma / sigma_ref - 1.) < 5e-3 &&
                      std::abs(tau / tau_ref - 1.) < 5e-3)
                  << std::endl;

  // Figures for the closing note (not compared: printed to the screen only).
  std::cout << "u_err " << u_error << " v_err " << v_error << " t_n "
            << t_normal << " ref " << H1 / c1 << " t_s " << t_shear << " ref "
            << H1 / cs << " sigma " << sigma / sigma_ref - 1 << " tau "
            << tau / tau_ref - 1 << " dt " << dt.dt << std::endl;
  dealii::deallog << "OK" << std::endl;
}
