// Heat across the contact with the contact's ghost band (TimeLoop): the
// case of tests/contact_band_ranks.prm (40 um wide polycrystal between rough
// contact anvils; the band is in use on 3 and 4 ranks, every rank holds
// whole surfaces on 1 and 2) with thermo-viscoplastic anvils,
// Physics/Heat/Model = conduction and Contact conductance = 1e8 W/(m^2 K).
// Reference (exact): the only heat source is delta W^p (delta = 0.9) and
// every coupling conserves heat, so heat content = 0.9 W_plastic at every
// history row once W_plastic > 1e-3 of its final value (checked to 1e-9
// relative, as tests/heat_interfaces_polycrystal). With the band each
// contact link is evaluated once, by the rank that counts its slave (or,
// for a master-only half, its master) node, and sends the ghost parts to
// their owners: a link counted twice or not at all would show in the heat
// the specimen (elastic, no heating of its own) receives, so its largest
// temperature rise is printed to 3 digits and must agree on 1-4 ranks.
#include <fstream>
#include <iomanip>
#include <sstream>

#include "simulation.h"
#include "tests.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();
  std::ifstream     file(std::string(GRAINSHEAR_SOURCE_DIR) +
                     "/tests/contact_band_ranks.prm");
  std::stringstream base;
  base << file.rdbuf();
  const std::string prm =
    base.str() +
    "subsection Materials\n subsection Steel\n"
    "  set Model = thermo-viscoplastic\n  set Hardening exponent = 1000\n"
    " end\nend\n"
    "subsection Physics\n subsection Heat\n  set Model = conduction\n"
    "  set Contact conductance = 1e8\n end\nend\n" +
    GrainShearTests::quiet_output("output_contact_band_heat", 0.0005) +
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
  dealii::deallog << "history rows " << rows.size() << std::endl;
  dealii::deallog << "plastic work > 0: " << (W_final > 0.) << std::endl;
  dealii::deallog << "heat content = 0.9 W_plastic to 1e-9 at every row: "
                  << (largest_deviation < 1e-9) << std::endl;
  dealii::deallog << "specimen warmer than T0 = 293 K: "
                  << (max_specimen_temperature > 293. + 1e-9) << std::endl;
  std::ostringstream rise;
  rise << std::setprecision(3) << max_specimen_temperature - 293.;
  dealii::deallog << "largest specimen temperature rise (K): " << rise.str()
                  << std::endl;
  std::cout << "W_plastic " << W_final << ", largest deviation "
            << largest_deviation << ", max specimen T " << std::setprecision(10)
            << max_specimen_temperature << std::endl;
  dealii::deallog << "OK" << std::endl;
}
