// Heat across interfaces in a whole run (TimeLoop): the polycrystal of
// tests/mesh_adaptation_polycrystal.prm (extrinsic grain boundaries with
// crack-face contact, rough contact target interface, thermo-viscoplastic
// steel, adaptive refinement every 20 steps) with
// Physics/Heat/Contact conductance = 1e8 W/(m^2 K) and the default perfect
// grain-boundary conductance, for 20 ns, on 1 and 2 ranks (partners on the
// other rank), without and with the adaptive refinement.
// Reference (exact): the only heat source is δ Ẇ^p (δ = 0.9) and every
// coupling conserves heat, so heat content = δ W_plastic at every history
// row, to round-off: checked to 1e-9 relative (once W_plastic > 1e-3 of its
// final value) on the fixed mesh (measured 1.2e-11: T is kept absolute,
// about 300 K, and changes by far less than 1 K a step). With adaptive refinement the couplings are
// rebuilt after every remeshing; the transfer of T to the new nodes
// (interpolation) does not conserve heat by itself, before and after this
// coupling alike (1e-4 relative measured with Contact conductance = 0 too),
// so there the check is 1e-3.
// Also: the specimen (elastic, no heating of its own) warms above T0: heat
// has crossed the contact (with the default Contact conductance = 0 it stays
// at T0 exactly, tests/mesh_adaptation_polycrystal).
#include <fstream>
#include <sstream>

#include "simulation.h"
#include "tests.h"

namespace
{
  void
  run(const std::string &base, const bool adaptive)
  {
    const std::string prm =
      base +
      "subsection Physics\n subsection Heat\n  set Model = conduction\n"
      "  set Contact conductance = 1e8\n"
      "  set Grain boundary conductance = perfect\n end\nend\n"
      "subsection Solver\n subsection Mesh refinement\n  set Adaptive = " +
      std::string(adaptive ? "true" : "false") + "\n end\nend\n" +
      GrainShearTests::quiet_output("output_heat_interfaces", 0.0005) +
      "subsection Output\n set Summary file =\nend\n";
    const auto   rows    = GrainShearTests::run_simulation(prm);
    const double W_final = rows.back().plastic_work;
    double       max_specimen_temperature = 0, largest_deviation = 0;
    for (const auto &r : rows)
      {
        max_specimen_temperature =
          std::max(max_specimen_temperature, r.max_temperature[1]);
        if (r.plastic_work > 1e-3 * W_final)
          largest_deviation =
            std::max(largest_deviation,
                     std::abs(r.heat_content / (0.9 * r.plastic_work) - 1.));
      }
    const double bound = adaptive ? 1e-3 : 1e-9;
    dealii::deallog << (adaptive ? "adaptive refinement" : "fixed mesh")
                    << ": history rows " << rows.size() << std::endl;
    dealii::deallog << "heat content = 0.9 W_plastic to "
                    << (adaptive ? "1e-3" : "1e-9") << " at every row: " << (largest_deviation < bound) << std::endl;
    dealii::deallog << "specimen warmer than T0 = 293 K: "
                    << (max_specimen_temperature > 293. + 1e-9) << std::endl;
    std::cout << "largest deviation " << largest_deviation << ", max specimen T "
              << std::setprecision(10) << max_specimen_temperature << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();
  std::ifstream     file(std::string(GRAINSHEAR_SOURCE_DIR) +
                     "/tests/mesh_adaptation_polycrystal.prm");
  std::stringstream base;
  base << file.rdbuf();
  run(base.str(), false);
  run(base.str(), true);
  dealii::deallog << "OK" << std::endl;
}
