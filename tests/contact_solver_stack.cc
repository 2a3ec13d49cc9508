// Contact interfaces through the whole solver (Geometry/Stack/Target and
// Flyer interface = contact), elastic steel everywhere (steel_specimen():
// E = 214.3 GPa, nu = 0.299, rho = 7861, c1 = 6049.4, cs = 3239.3 m/s),
// V0 = 148 m/s, alpha = 18 deg, periodic in x. References:
// a. Flat frictionless target interface, absorbing top and bottom (L = 4,
//    H = 20, H1 = 10 um, h = 0.5 um): 1-D impedance matching of equal bodies,
//    sigma_n = rho c1 V0 cos(a) / 2 = 3.347 GPa: the mean contact normal
//    traction over [0.3, 3] ns (before the wave reflected at the top could
//    return) within 1 % of it, the contact area 100 %; frictionless: |tau| <
//    1e-3 sigma_n, the rear transverse velocity < 1e-3 V0 sin(a), and the
//    sliding grows at V0 sin(a) = 45.73 m/s (fitted slope within 0.5 %); the
//    run ends without a penetration stop.
// b. Gap g = 0.2 um at the flyer interface (bonded target, free flyer top,
//    H = 10 um): the specimen and the flyer move together at V0 until the
//    compression from the target reaches the specimen top at H/c1; its release
//    stops the top (1-D, equal impedance: v_top = V0 cos(a) - 2 V0 cos(a) / 2
//    = 0), and the release passes into the bonded target, so the top stays at
//    rest while the flyer keeps V0 cos(a): the flyer contact area first
//    becomes > 0 at t_c = H/c1 + g / (V0 cos a) = 3.074 ns (L = 4, H1 = 10,
//    h = 0.5 um). Checked within h/c1 + 2 dt (the front is spread over about
//    an element, the first contact is seen in the step after the overlap).
// c. Energy, frictionless flat target contact, free top and bottom (H = 10,
//    H1 = 10 um, flyer bonded): the impact at t = 0 and the separation after
//    the target's round trip 2 H1/c1 = 3.3 ns (t_end = 10 ns). The kinematic
//    contact merges the normal velocities of each node pair at the first
//    contact, a perfectly plastic impact: loss = 1/4 m_row (V0 cos a)^2 with
//    m_row = rho L h / 2 the mass of one surface row, i.e. loss / E0 = h
//    cos^2(a) / (4 (H + H1)) = 0.565 % for h = 0.5 and 1.13 % for h = 1 (E0
//    the initial kinetic energy of specimen and flyer; the later separation
//    is lossless). Checked: the contact_loss column within 3 % of that
//    prediction at both h (measured: equal to 6 digits), the balance error
//    (which counts it) after the separation below 2 % of it (measured 0.73 %
//    at h = 1 and 1.1 % at h = 0.5 um), and |contact_work| / E0 <
//    1e-6 (frictionless: the impulses are normal and do no work on the
//    sliding).
// d. Rough target top (generated: lambda = 4 um on L = 8 um, R_t = 0.4, R_a =
//    0.067, RMS = 0.08 um, H = H1 = 10 um, h = 0.5 um, flat specimen
//    bottom, absorbing top and bottom):
//    the contact area (%, integer) and sigma_n (GPa, one decimal) at 1, 2 and
//    3 ns, no reference but the same on 1 and 2 ranks; checked: area in
//    (0, 100], sigma_n > 0.
// e. Rough frictionless sliding (d's cell, 0.2 us, 9 um of sliding across
//    x = 0/L) at the bulk time step (safety factor 0.5): frictionless
//    impulses cannot create energy: the contact work is never positive at
//    any row, the energy E_kin + E_stored - E0 - W_b is never above 0 (to
//    1e-9 E0: round-off), the balance error (with the half-kick term) below
//    0.2 % of E0 (measured 0.05 %), no unconverged contact step. Without
//    the end-of-step velocity projection E - E0 - W_b rose to +0.35 % of
//    E0 at the first contacts, without the half-kick term the balance
//    error was 0.54 % (doc/contact_kernel.md, "Energy"). With the kernel
//    of before (impulse from the whole predicted depth along the
//    predicted segment) the contact work was +2.9 % of E0 at 0.2 us and
//    +117 % by 0.5 us (doc/contact_kernel.md).
// Measured (1 and 2 ranks): a. sigma_n / ref - 1 within 1 %, |tau| ~ 1e-17
// sigma_n, sliding slope exact to 1e-15; b. first contact within h/c1 +
// 2 dt of t_c; c. loss / predicted = 1.000000, contact work ~ 1e-12 E0;
// d. 9 %, 50 %, 53 % and 0.8, 2.9, 3.4 GPa. The five runs take about 4 s
// on 1 rank.
#include "simulation.h"
#include "tests.h"

#include <iostream>
#include <sstream>

namespace
{
  using Row = GrainShear::Output::HistoryRow;

  std::string
  stack(const double width,
        const double specimen,
        const double layer,
        const double h,
        const std::string &extra)
  {
    std::ostringstream s;
    s << "subsection Geometry\n subsection Stack\n  set Width = " << width
      << "\n  set Specimen height = " << specimen
      << "\n  set Anvil layer height = " << layer
      << "\n  set Element size = " << h
      << "\n  set Maximum element size = " << h << "\n" << extra
      << " end\nend\n";
    return s.str();
  }

  /// Cases d and e: L = 8 um, rough target top (lambda = 4 um).
  std::string
  rough_cell()
  {
    return stack(8, 10, 10, 0.5, "  set Target interface = contact\n") +
           "subsection Geometry\n subsection Roughness\n  subsection Target "
           "top\n   set Model = generated\n   set Mean peak spacing = 4\n"
           "   set Peak-to-valley height = 0.4\n   set Ra = 0.067\n"
           "   set RMS = 0.08\n  end\n end\nend\n";
  }

  std::string
  end_time(const double t_us)
  {
    return "subsection Solver\n subsection Time stepping\n  set End time = " +
           std::to_string(t_us) + "\n end\nend\n";
  }

  std::string
  free_boundaries()
  {
    return "subsection Loading\n set Top boundary = free\n"
           " set Bottom boundary = free\nend\n";
  }

  // Run; false if it stopped (penetration stop or instability).
  bool
  run(const std::string &prm, std::vector<Row> &rows, double &dt)
  {
    try
      {
        GrainShear::Solver::StableTimeStep step;
        rows = GrainShearTests::run_simulation(prm, &step);
        dt   = step.dt;
        return true;
      }
    catch (const std::exception &e)
      {
        std::cout << "run stopped: " << e.what() << std::endl;
        return false;
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  const double V0 = 148., alpha = 18. * M_PI / 180.;
  const double E = 214.3e9, nu = 0.299, rho = 7861.;
  const double mu = E / (2 * (1 + nu)),
               lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double c1 = std::sqrt((lambda + 2 * mu) / rho);
  const double vn = V0 * std::cos(alpha), vt = V0 * std::sin(alpha);

  // a. Normal impact across a frictionless contact.
  {
    std::vector<Row> rows;
    double           dt = 0;
    const bool       done =
      run(stack(4, 20, 10, 0.5, "  set Target interface = contact\n") +
            end_time(0.004) + GrainShearTests::steel_specimen() +
            GrainShearTests::quiet_output("output_contact_stack_a", 1e-4),
          rows,
          dt);
    dealii::deallog << "a: no penetration stop: " << done << std::endl;
    const double sigma_ref = rho * c1 * vn / 2.;
    const double sigma     = GrainShearTests::window_mean(
      rows, [](const Row &r) { return r.contact[0].normal_traction; }, 0.3e-9, 3e-9);
    double max_tau = 0, max_vt_rear = 0, min_area = 1;
    for (const auto &r : rows)
      if (r.time > 0.3e-9 && r.time < 3e-9)
        {
          max_tau     = std::max(max_tau, std::abs(r.contact[0].shear_traction));
          max_vt_rear = std::max(max_vt_rear, std::abs(r.transverse_velocity_rear));
          min_area    = std::min(min_area, r.contact[0].area_fraction);
        }
    // Least-squares slope of sliding(t) over [0.3, 4] ns.
    double st = 0, ss = 0, stt = 0, sts = 0;
    int    n  = 0;
    for (const auto &r : rows)
      if (r.time > 0.3e-9)
        {
          st += r.time;
          ss += r.contact[0].sliding;
          stt += r.time * r.time;
          sts += r.time * r.contact[0].sliding;
          ++n;
        }
    const double slope = (n * sts - st * ss) / (n * stt - st * st);
    dealii::deallog << "a: reference sigma_n (GPa): " << 1e-9 * sigma_ref
                    << std::endl;
    dealii::deallog << "a: sigma_n within 1 %: "
                    << (std::abs(sigma / sigma_ref - 1) < 0.01) << std::endl;
    dealii::deallog << "a: contact area 100 %: " << (min_area > 0.999999)
                    << std::endl;
    dealii::deallog << "a: |tau| < 1e-3 sigma_n: " << (max_tau < 1e-3 * sigma_ref)
                    << std::endl;
    dealii::deallog << "a: rear transverse velocity < 1e-3 V0 sin a: "
                    << (max_vt_rear < 1e-3 * vt) << std::endl;
    dealii::deallog << "a: sliding rate within 0.5 % of V0 sin a: "
                    << (std::abs(slope / vt - 1) < 5e-3) << std::endl;
    if (root)
      std::cout << "a: sigma/ref-1 " << sigma / sigma_ref - 1 << " max_tau/sigma "
                << max_tau / sigma_ref << " max_vt_rear " << max_vt_rear
                << " slope/vt-1 " << slope / vt - 1 << " min_area " << min_area
                << " dt " << dt << std::endl;
  }

  // b. The flyer gap closes at H/c1 + g/(V0 cos a).
  {
    const double     H = 10e-6, g = 0.2e-6, h = 0.5e-6;
    std::vector<Row> rows;
    double           dt = 0;
    const bool       done =
      run(stack(4, 10, 10, 0.5,
                "  set Flyer interface = contact\n  set Gap = 0.2\n") +
            "subsection Loading\n set Top boundary = free\nend\n" +
            end_time(0.004) + GrainShearTests::steel_specimen() +
            GrainShearTests::quiet_output("output_contact_stack_b", 1e-6),
          rows,
          dt);
    double t_first = NAN;
    for (const auto &r : rows)
      if (r.contact[1].area_fraction > 0)
        {
          t_first = r.time;
          break;
        }
    const double t_ref = H / c1 + g / vn;
    dealii::deallog << "b: no penetration stop: " << done << std::endl;
    dealii::deallog << "b: reference first flyer contact (ns): " << 1e9 * t_ref
                    << std::endl;
    dealii::deallog << "b: first contact within h/c1 + 2 dt: "
                    << (std::abs(t_first - t_ref) < h / c1 + 2 * dt)
                    << std::endl;
    if (root)
      std::cout << "b: t_first " << t_first << " ref " << t_ref << " diff/dt "
                << (t_first - t_ref) / dt << " h/c1/dt " << h / c1 / dt
                << std::endl;
  }

  // c. Energy balance with frictionless contact, free boundaries.
  for (const double h : {1.0, 0.5})
    {
      std::vector<Row> rows;
      double           dt = 0;
      const bool       done =
        run(stack(4, 10, 10, h, "  set Target interface = contact\n") +
              free_boundaries() + end_time(0.01) +
              GrainShearTests::steel_specimen() +
              GrainShearTests::quiet_output("output_contact_stack_c", 1e-4),
            rows,
            dt);
      const double E0 = rows.front().kinetic_energy + rows.front().stored_energy;
      const double predicted =
        h * std::cos(alpha) * std::cos(alpha) / (4 * (10. + 10.));
      const double loss = rows.back().contact_loss;
      const double final_error = rows.back().energy_balance_error;
      const double work = rows.back().contact_work;
      const bool   separated = rows.back().contact[0].area_fraction == 0;
      dealii::deallog << "c: h = " << h << " um: no penetration stop: " << done
                      << ", predicted first-contact loss / E0 (%): "
                      << 100 * predicted << std::endl;
      dealii::deallog << "c: h = " << h
                      << " um: contact loss column within 3 % of it: "
                      << (std::abs(loss / E0 / predicted - 1) < 0.03)
                      << ", balance error after separation < 2 % of it: "
                      << (std::abs(final_error / E0) < 0.02 * predicted)
                      << ", |contact work| / E0 < 1e-6: "
                      << (std::abs(work) / E0 < 1e-6)
                      << ", separated at the end: " << separated << std::endl;
      if (root)
        std::cout << "c: h " << h << " E0 " << E0 << " t0 " << rows.front().time
                  << " loss/E0 " << loss / E0 << " final_err/E0 "
                  << final_error / E0 << " work/E0 " << work / E0
                  << " predicted " << predicted << " area_end "
                  << rows.back().contact[0].area_fraction << std::endl;
    }

  // d. Rough target top: rounded figures at fixed times.
  {
    std::vector<Row> rows;
    double           dt = 0;
    const bool       done =
      run(rough_cell() + end_time(0.003) + GrainShearTests::steel_specimen() +
            GrainShearTests::quiet_output("output_contact_stack_d", 1e-3),
          rows,
          dt);
    dealii::deallog << "d: no penetration stop: " << done << std::endl;
    bool sane = true;
    for (const auto &r : rows)
      if (r.time > 0.5e-9)
        {
          sane = sane && r.contact[0].area_fraction > 0 &&
                 r.contact[0].area_fraction <= 1 &&
                 r.contact[0].normal_traction > 0;
          const double t_ns = 1e9 * r.time;
          if (t_ns > 0.5) // the rows at 1, 2, 3 ns (History interval)
            {
              std::ostringstream s;
              s << std::fixed << std::setprecision(0) << "d: t = " << t_ns
                << " ns: contact area (%) "
                << 100 * r.contact[0].area_fraction << std::setprecision(1)
                << ", sigma_n (GPa) " << 1e-9 * r.contact[0].normal_traction;
              dealii::deallog << s.str() << std::endl;
              if (root)
                std::cout << std::setprecision(6) << "d raw: t " << r.time
                          << " area " << r.contact[0].area_fraction
                          << " sigma " << r.contact[0].normal_traction
                          << std::endl;
            }
        }
    dealii::deallog << "d: area in (0, 100 %] and sigma_n > 0 after 0.5 ns: "
                    << sane << std::endl;
  }

  // e. Energy of rough frictionless sliding (case d's cell, 0.2 us: 9 um of
  //    sliding, more than the width) at the bulk time step (safety 0.5).
  {
    std::vector<Row> rows;
    double           dt = 0;
    const bool       done =
      run(rough_cell() + end_time(0.2) + GrainShearTests::steel_specimen() +
            GrainShearTests::quiet_output("output_contact_stack_e", 1e-2),
          rows,
          dt);
    const double E0 = rows.front().kinetic_energy;
    double       worst = 0, most_work = -1, most_excess = -1;
    for (const auto &r : rows)
      {
        worst     = std::max(worst, std::abs(r.energy_balance_error) / E0);
        most_work = std::max(most_work, r.contact_work / E0);
        most_excess =
          std::max(most_excess,
                   (r.kinetic_energy + r.stored_energy - E0 - r.boundary_work) /
                     E0);
      }
    const Row   &last   = rows.back();
    const double excess = (last.kinetic_energy + last.stored_energy - E0 -
                           last.boundary_work) /
                          E0;
    dealii::deallog << "e: no penetration stop: " << done
                    << ", max |balance error| / E0 < 0.2 %: " << (worst < 0.002)
                    << ", contact work never positive: "
                    << (most_work <= 1e-12)
                    << ", E - E0 - W_b never above 0: "
                    << (most_excess <= 1e-9)
                    << ", unconverged contact steps: "
                    << last.contact_unconverged_steps << std::endl;
    if (root)
      std::cout << "e: worst err " << worst << " most work " << most_work
                << " most excess " << most_excess << " final excess " << excess
                << " loss " << last.contact_loss / E0 << std::endl;
  }
  dealii::deallog << "OK" << std::endl;
}
