// Locking of fully integrated Q1 cells in plastic flow, and its cure by F-bar:
// a smooth rigid flat punch pressed slowly into a block of nearly rigid-
// perfectly plastic steel in plane strain (Verification::FlatPunch, driven
// through the solver's bulk kernel). Reference: Prandtl's limit pressure
// p = (2 + π) k, k = σ0/√3 (the block holds Hill's and Prandtl's mechanisms,
// so the bounds theorems give the half-space value). The load curve has its
// knee at δ ≈ 0.0025 a (E/σ0 = 4300); p is read at δ = 0.006 a.
// Measured (doc/fbar.md; contrib/flat_punch_study adds a/h = 32): F-bar
// +8.3 % at a/h = 4, +4.7 % at 8, +2.8 % at 16 (+1.9 % at 32: the element at
// the punch edge makes the FE limit load converge from above, like
// (h/a)^0.7), with a flat plateau (+0.5 % from δ = 0.003 a to 0.006 a at
// a/h = 8); full integration +31 %, +18 %, +11 % (+6.9 %) and no limit load:
// its pressure keeps rising past the knee (+4.8 % over the same range).
// Checked: F-bar within 6 % at a/h = 8 and 3.5 % at 16, error decreasing
// with h; full error more than 3 times F-bar's and more than 10 % at a/h = 8
// and 16; past the knee the full pressure rises by more than 2 %, F-bar's by
// less than 1 %.
#include <deal.II/base/mpi.h>

#include <grainshear/verification/flat_punch.h>

#include "tests.h"

#include <cmath>
#include <iostream>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(3);
  using namespace GrainShear;

  const double prandtl        = 2 + M_PI;
  double       previous_error = 1e300;
  bool         converging     = true;
  for (const unsigned int n : {4u, 8u, 16u})
    {
      double error[2], rise[2];
      for (const auto kinematics :
           {Materials::Kinematics::f_bar, Materials::Kinematics::full})
        {
          Verification::FlatPunch punch;
          punch.cells_per_half_width = n;
          punch.kinematics           = kinematics;
          const auto         result  = punch.run();
          const unsigned int i = kinematics == Materials::Kinematics::f_bar ? 0 : 1;
          error[i] = result.final_pressure / prandtl - 1;
          // From the middle of the run (δ ≈ 0.0028 a) to its end.
          rise[i] = result.curve.back().second / result.curve[19].second - 1;
          dealii::deallog << "a/h = " << n << ", " << (i == 0 ? "F-bar" : "full")
                          << ": p/k = " << result.final_pressure
                          << ", failed points " << result.n_failed << std::endl;
          std::cout << n << (i == 0 ? " F-bar " : " full ") << 100 * error[i]
                    << " %, rise past the knee " << 100 * rise[i] << " %"
                    << std::endl;
        }
      converging = converging && error[0] > 0 && error[0] < previous_error;
      previous_error = error[0];
      dealii::deallog << "a/h = " << n
                      << ": full error > 3 x F-bar error: " << (error[1] > 3 * error[0])
                      << ", past the knee p rises < 1 % (F-bar): " << (rise[0] < 0.01)
                      << ", > 2 % (full): " << (rise[1] > 0.02);
      if (n == 8)
        dealii::deallog << ", F-bar within 6 %: " << (error[0] < 0.06)
                        << ", full more than 10 % off: " << (error[1] > 0.1);
      if (n == 16)
        dealii::deallog << ", F-bar within 3.5 %: " << (error[0] < 0.035)
                        << ", full more than 10 % off: " << (error[1] > 0.1);
      dealii::deallog << std::endl;
    }
  dealii::deallog << "F-bar converges from above as h decreases: " << converging
                  << std::endl;
  dealii::deallog << "OK" << std::endl;
}
