// Flat-punch limit load under element refinement, full vs F-bar kinematics of
// the steel (Verification::FlatPunch): prints p/k at the final indentation
// against Prandtl's 2 + π for a/h = 4, 8, 16, ... and writes the pressure-
// indentation curves to flat_punch.csv (columns: a/h, kinematics, δ/a, p/k).
//
// Usage: flat_punch_study [max a/h = 16] [steps at a/h = 8: 2000]
//          [final δ/a = 0.006] [σ0 in GPa = 0.05] [damping fraction = 0.02]
// (the defaults of Verification::FlatPunch; steps scale with a/h).
#include <deal.II/base/mpi.h>

#include <grainshear/verification/flat_punch.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using namespace GrainShear;
  const unsigned int max_n    = argc > 1 ? std::atoi(argv[1]) : 16;
  const unsigned int steps_8  = argc > 2 ? std::atoi(argv[2]) : 2000;
  const double       final_di = argc > 3 ? std::atof(argv[3]) : 0.006;
  const double       sigma0   = argc > 4 ? std::atof(argv[4]) : 0.05;
  const double       damping  = argc > 5 ? std::atof(argv[5]) : 0.02;
  const double       prandtl  = 2 + M_PI;

  std::ofstream csv("flat_punch.csv");
  csv << "a_over_h,kinematics,indentation_over_a,pressure_over_k\n";
  std::cout << "Prandtl limit pressure p/k = 2 + pi = " << prandtl << "\n"
            << std::setw(6) << "a/h" << std::setw(8) << "kin." << std::setw(10)
            << "p/k" << std::setw(10) << "error" << std::setw(8) << "failed"
            << std::setw(10) << "time (s)\n";
  for (unsigned int n = 4; n <= max_n; n *= 2)
    for (const auto kinematics :
         {Materials::Kinematics::full, Materials::Kinematics::f_bar})
      {
        Verification::FlatPunch punch;
        punch.cells_per_half_width = n;
        punch.kinematics           = kinematics;
        punch.final_indentation    = final_di;
        punch.yield_stress_GPa     = sigma0;
        punch.damping_fraction     = damping;
        punch.n_steps              = steps_8 * n / 8;
        const auto start           = std::chrono::steady_clock::now();
        const auto result          = punch.run();
        const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
        const char *name =
          kinematics == Materials::Kinematics::full ? "full" : "F-bar";
        std::cout << std::setw(6) << n << std::setw(8) << name << std::fixed
                  << std::setprecision(3) << std::setw(10)
                  << result.final_pressure << std::setw(9)
                  << 100 * (result.final_pressure / prandtl - 1) << "%"
                  << std::setw(8) << result.n_failed << std::setw(10)
                  << std::setprecision(1) << seconds << std::endl;
        for (const auto &point : result.curve)
          csv << n << ',' << name << ',' << point.first << ','
              << point.second << '\n';
      }
}
