// Expected: grain orientations from a file (Materials/Ceramic/Orientation =
// file, include/grainshear/materials/law_table.h). References:
// (1) Bunge angles (phi1, 0, 0) are a rotation by phi1 about z: the same
//     matrix as grain_rotation(axis 3 along z, phi1), to 1e-15.
// (2) (0, 90, 0) turns the crystal's c axis (axis 3) onto -y and keeps axis
//     1 on x: the plane-strain stiffness has D_xxxx = C11 = 465 GPa,
//     D_yyyy = C33 = 563 GPa, D_xxyy = C13 = 117 GPa, D_xyxy = C44 = 233 GPa
//     (Table 1), to 1e-9 relative; the fields name axis 2 as the one nearest
//     z.
// (3) The file is read by label, with comments; a bad line and a repeated
//     label are refused with the file and line; Orientation = file without a
//     microstructure file is refused naming both parameters.
// (4) The LawTable with grain labels 7, 3, 8: each grain gets the law of its
//     label's line: the fastest wave speed of grain 7 (c axis on x) is at
//     least sqrt(C33 / rho), the longitudinal speed along the c axis (the
//     maximum over directions lies slightly off the axis), bit-equal for
//     grain 8 (same angles) and equal to 1e-9 for grain 3 (c axis on y, the
//     same stiffness turned by 90 degrees); a grain without a line is
//     refused.

#include <deal.II/base/parameter_handler.h>
#include <grainshear/materials/elastic_stiffness.h>
#include <grainshear/materials/law_table.h>
#include <grainshear/parameters/run_parameters.h>

#include <fstream>

#include "tests.h"

using namespace dealii;
using namespace GrainShear;
using namespace GrainShear::Materials;

using GrainShearTests::refusal;

int
main()
{
  GrainShearTests::initlog(4);

  // (1)
  {
    const double phi1 = 0.7;
    const auto   R = bunge_rotation(phi1, 0., 0.);
    const auto   G = grain_rotation(2, phi1);
    double       d = 0;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        d = std::max(d, std::abs(R[i][j] - G[i][j]));
    deallog << "(phi1, 0, 0) = rotation about z to 1e-15: "
            << (d < 1e-15 ? "yes" : "no") << std::endl;
  }

  // (2), (3)
  std::ofstream("orientations.txt")
    << "# label phi1 Phi phi2 (degrees)\n3 0 90 0\n7 90 90 0  # c axis on x\n"
    << "8 90 90 0\n";
  const auto orientations = read_orientation_file("orientations.txt");
  {
    const auto C = transversely_isotropic_stiffness(465e9, 124e9, 117e9, 563e9, 233e9);
    const auto D = rotated_plane_strain_stiffness(C, orientations.at(3).rotation);
    const bool ok = std::abs(D.in_plane[0][0] / 465e9 - 1) < 1e-9 &&
                    std::abs(D.in_plane[1][1] / 563e9 - 1) < 1e-9 &&
                    std::abs(D.in_plane[0][1] / 117e9 - 1) < 1e-9 &&
                    std::abs(D.in_plane[2][2] / 233e9 - 1) < 1e-9;
    deallog << "(0, 90, 0): D_xxxx " << 1e-9 * D.in_plane[0][0] << ", D_yyyy "
            << 1e-9 * D.in_plane[1][1] << ", D_xxyy " << 1e-9 * D.in_plane[0][1]
            << ", D_xyxy " << 1e-9 * D.in_plane[2][2]
            << " GPa = C11, C33, C13, C44: " << (ok ? "yes" : "no")
            << "; axis nearest z " << orientations.at(3).axis_along_z + 1
            << "; labels read " << orientations.size() << std::endl;
  }
  std::ofstream("bad.txt") << "1 0 0 0\n2 0 zero 0\n";
  std::ofstream("twice.txt") << "1 0 0 0\n\n1 10 0 0\n";
  deallog << "bad line refused: "
          << (refusal([] { read_orientation_file("bad.txt"); })
                  .find("Orientation file 'bad.txt', line 2: expected 'label "
                        "phi1 Phi phi2'") != std::string::npos ?
                "yes" :
                "no")
          << "; repeated label refused: "
          << (refusal([] { read_orientation_file("twice.txt"); })
                  .find("'twice.txt', line 3: grain 1 appears twice") !=
                  std::string::npos ?
                "yes" :
                "no")
          << std::endl;
  {
    ParameterHandler          prm;
    Parameters::RunParameters run;
    const std::string         what = refusal([&] {
      Parameters::read_parameter_string(
        "subsection Materials\n subsection Ceramic\n  set Orientation = file\n"
        "  set Orientation file = orientations.txt\n end\nend\n",
        prm,
        run);
    });
    deallog << "Orientation = file without a microstructure file refused: "
            << (what.find("Materials/Ceramic/Orientation = file") !=
                    std::string::npos &&
                    what.find("Geometry/Polycrystal/Microstructure file") !=
                      std::string::npos ?
                  "yes" :
                  "no: " + what)
            << std::endl;
  }

  // (4)
  {
    SteelParameters   steel;
    CeramicParameters ceramic;
    ceramic.orientation      = "file";
    ceramic.orientation_file = "orientations.txt";
    LawTable laws(steel, ceramic);
    laws.set_grain_labels({7, 3, 8});
    const unsigned int a = laws.law_index(true, 0), b = laws.law_index(true, 1),
                       c = laws.law_index(true, 2);
    const double expected = std::sqrt(563e9 / ceramic.density);
    const double speed = laws.law(a).max_wave_speed();
    deallog << "grain 7 (c axis on x): fastest wave speed " << speed
            << " m/s, at least sqrt(C33 / rho) = " << expected << ": "
            << (speed >= expected ? "yes" : "no") << "; grain 8 the same: "
            << (laws.law(c).max_wave_speed() == speed ? "yes" : "no")
            << "; grain 3 (c axis on y) the same to 1e-9: "
            << (std::abs(laws.law(b).max_wave_speed() / speed - 1) < 1e-9 ?
                  "yes" :
                  "no")
            << std::endl;
    LawTable fresh(steel, ceramic);
    fresh.set_grain_labels({9});
    deallog << "grain without a line refused: "
            << (refusal([&] { fresh.law_index(true, 0); })
                    .find("no line for grain 9") != std::string::npos ?
                  "yes" :
                  "no")
            << std::endl;
  }
}
