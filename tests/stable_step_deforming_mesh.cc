// The stable step follows the deformation (Solver/Time stepping/Stable step
// interval). A soft elastic stack (anvils and specimen isotropic Hencky, E =
// 10 GPa, nu = 0.3, rho = 2000 kg/m^3: c1 = 2.62 km/s; L = 2, H = H1 = 10,
// h = 0.5 um, bonded) hit normally at V0 = 1300 m/s: the shock compresses the
// cells behind it by about V0 / (2 c1) = 25 % (more at the overshoot of the
// front), so the smallest current transit time, and with it the stable step,
// falls by more than 30 %. References:
// - with the step evaluated again every step (interval 1), at safety factor
//   0.9, the run reaches 6 ns without an inverted element; the smallest step
//   it took is below 0.7 of the reference mesh's (measured 0.68);
// - with the reference mesh's step throughout (interval 0), the same run is
//   unstable: an element inverts within the first 10 steps (measured: step
//   5, the stop's diagnostic names the inverted element);
// - the same with J2 anvils of the same elastic constants and a yield
//   stress of 100 GPa (elastic until a cell inverts): the stop comes from
//   the steel's law, which cannot update the points of an inverted cell
//   (F-bar takes the square root of det F), at the same step, and names
//   the inverted target cell (the cell of the batch whose point failed,
//   its current corners' orientation checked);
// - the energy balance error of the adapted run is the scheme's truncation
//   error: it falls at second order with the step (safety 0.45 and 0.225:
//   ratio 4.3, checked in [3, 5.5]; the ratio 0.9 / 0.45 is 5.8, outside the
//   asymptotic range) and is below 1 % of E0 at safety 0.45 (measured
//   4.24 %, 0.73 %, 0.17 % at 0.9, 0.45, 0.225).
#include <iostream>

#include "simulation.h"
#include "tests.h"

namespace
{
  using Row = GrainShear::Output::HistoryRow;

  std::string
  soft_stack(const double       safety,
             const unsigned int interval,
             const bool         j2_anvils = false)
  {
    const std::string soft = "    set Young's modulus = 10\n"
                             "    set Poisson's ratio = 0.3\n"
                             "    set Density = 2000\n";
    return "subsection Geometry\n  subsection Stack\n    set Width = 2\n"
           "    set Specimen height = 10\n    set Anvil layer height = 10\n"
           "    set Element size = 0.5\n    set Maximum element size = 0.5\n"
           "    set Flyer = false\n  end\nend\n"
           "subsection Materials\n  subsection Steel\n    set Model = " +
           std::string(j2_anvils ?
                         "thermo-viscoplastic\n    set Yield stress = 100\n" :
                        "elastic\n") +
           soft + "  end\n  subsection Ceramic\n    set Model = isotropic\n" +
           soft +
           "  end\nend\n"
           "subsection Loading\n  set Impact velocity = 1300\n"
           "  set Pressure-shear angle = 0\nend\n"
           "subsection Solver\n  subsection Time stepping\n"
           "    set End time = 0.006\n    set Safety factor = " +
           std::to_string(safety) +
           "\n    set Stable step interval = " + std::to_string(interval) +
           "\n  end\nend\n" +
           GrainShearTests::quiet_output("output_deforming_mesh", 1e-5);
  }

  double
  worst_error(const std::vector<Row> &rows)
  {
    const double E0    = rows.front().kinetic_energy;
    double       worst = 0;
    for (const Row &r : rows)
      worst = std::max(worst, std::abs(r.energy_balance_error) / E0);
    return worst;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(3);

  // Adapted step, safety 0.9. A row every 0.01 ns < dt: each row is one step
  // further, so dt = its time difference.
  GrainShear::Solver::StableTimeStep dt;
  const auto rows = GrainShearTests::run_simulation(soft_stack(0.9, 1), &dt);
  double     smallest = std::numeric_limits<double>::max(), first = 0;
  for (unsigned int k = 1; k < rows.size(); ++k)
    if (rows[k].step == rows[k - 1].step + 1)
      {
        const double step = rows[k].time - rows[k - 1].time;
        if (first == 0)
          first = step;
        smallest = std::min(smallest, step);
      }
  dealii::deallog << "adapted: reached " << rows.back().time * 1e9 << " ns in "
                  << rows.back().step
                  << " steps, smallest step / reference step = "
                  << smallest / first
                  << ", below 0.7: " << (smallest / first < 0.7) << std::endl;

  // Reference step throughout: unstable.
  const auto stop_of = [](const bool j2_anvils) {
    std::string stop;
    try
      {
        GrainShearTests::run_simulation(soft_stack(0.9, 0, j2_anvils));
      }
    catch (const GrainShear::Solver::SimulationUnstable &e)
      {
        stop = e.what();
      }
    std::cout << stop << std::endl;
    const auto at = stop.find("(step ");
    return std::make_pair(stop,
                          at == std::string::npos ?
                            -1 :
                            std::stoi(stop.substr(at + 6)));
  };
  const auto [stop, step] = stop_of(false);
  dealii::deallog << "reference step: stopped unstable: " << !stop.empty()
                  << ", at step " << step
                  << ", within 10 steps: " << (step > 0 && step <= 10)
                  << ", names an inverted element: "
                  << (stop.find("inverted") != std::string::npos) << std::endl;
  const auto [j2_stop, j2_step] = stop_of(true);
  dealii::deallog << "reference step, J2 anvils: stopped by the steel's law: "
                  << (j2_stop.find("material law could not update") !=
                      std::string::npos)
                  << ", at step " << j2_step << ", names an inverted target "
                  << "cell: "
                  << (j2_stop.find("target cell") != std::string::npos &&
                      j2_stop.find("cell is inverted") != std::string::npos)
                  << std::endl;

  // Energy: second-order convergence of the balance error of adapted runs.
  const double e09 = worst_error(rows);
  const double e045 =
    worst_error(GrainShearTests::run_simulation(soft_stack(0.45, 1)));
  const double e0225 =
    worst_error(GrainShearTests::run_simulation(soft_stack(0.225, 1)));
  dealii::deallog
    << "energy: max |balance error| / E0 (%) at safety 0.9, 0.45, "
       "0.225: "
    << 100 * e09 << ", " << 100 * e045 << ", " << 100 * e0225 << std::endl;
  dealii::deallog << "energy: ratio 0.45 / 0.225 = " << e045 / e0225
                  << ", second order (in [3, 5.5]): "
                  << (e045 / e0225 > 3 && e045 / e0225 < 5.5)
                  << ", below 1 % at 0.45: " << (e045 < 0.01) << std::endl;
}
