// Expected: the entries of "Geometry/Polycrystal" read back the struct's
// defaults (d = 2 µm, seed 1, 20 Lloyd iterations, h = 0.5 µm, l_min / h = 1,
// no seeds file, Q_min = 0.25) and the values set (d = 3, seed 9, 4 Lloyd
// iterations, h = 0.25, l_min / h = 0.5, file "s.txt", Q_min = 0.4); a value
// outside its pattern (Q_min = 1.5 > 1) is rejected by the ParameterHandler;
// l_min = 2 x 1 µm > d / 2 = 1 µm is refused naming "Minimum edge length";
// a seeds file with a bad line or a seed outside the specimen is refused with
// a message naming the file, and the line or the seed.

#include <deal.II/base/parameter_handler.h>

#include <grainshear/geometry/polycrystal.h>

#include <fstream>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

using GrainShearTests::collapse_white_space;

template <typename F>
void
expect_error(const std::string &what, const std::string &needle, const F &f)
{
  try
    {
      f();
      deallog << what << ": accepted (wrong)" << std::endl;
    }
  catch (const std::exception &e)
    {
      deallog << what << ": refused, message names it "
              << (collapse_white_space(e.what()).find(needle) != std::string::npos)
              << std::endl;
    }
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();

  {
    ParameterHandler      prm;
    PolycrystalParameters p;
    p.declare(prm);
    const PolycrystalParameters d;
    deallog << "defaults: d " << p.mean_grain_size_um << " um, seed " << p.seed
            << ", " << p.lloyd_iterations << " Lloyd iterations, h "
            << p.element_size_um << " um, l_min/h " << p.min_edge_length_ratio
            << ", seeds file '" << p.seeds_file << "', Q_min "
            << p.min_shape_quality << std::endl;
    prm.parse_input_from_string("subsection Geometry\n"
                                "  subsection Polycrystal\n"
                                "    set Mean grain size = 3\n"
                                "    set Seed = 9\n"
                                "    set Lloyd iterations = 4\n"
                                "    set Element size = 0.25\n"
                                "    set Minimum edge length = 0.5\n"
                                "    set Seeds file = s.txt\n"
                                "    set Minimum shape quality = 0.4\n"
                                "  end\n"
                                "end\n");
    deallog << "set: d " << p.mean_grain_size_um << " um, seed " << p.seed
            << ", " << p.lloyd_iterations << " Lloyd iterations, h "
            << p.element_size_um << " um, l_min/h " << p.min_edge_length_ratio
            << ", seeds file '" << p.seeds_file << "', Q_min "
            << p.min_shape_quality << std::endl;
    expect_error("Minimum shape quality = 1.5", "Minimum shape quality", [&]() {
      prm.parse_input_from_string("subsection Geometry\n"
                                  "  subsection Polycrystal\n"
                                  "    set Minimum shape quality = 1.5\n"
                                  "  end\n"
                                  "end\n");
    });
  }
  {
    PolycrystalParameters p;
    p.element_size_um       = 1;
    p.min_edge_length_ratio = 2;
    expect_error("l_min = 2 um with d = 2 um",
                 "Geometry/Polycrystal/Minimum edge length",
                 [&]() { p.check(); });
  }
  {
    std::ofstream("bad_line.txt") << "1 1\n2 x\n";
    std::ofstream("outside.txt") << "1 1\n5 1\n";
    PolycrystalParameters p;
    p.seeds_file = "bad_line.txt";
    expect_error("seeds file with 'x' on line 2",
                 "'bad_line.txt', line 2",
                 [&]() { make_tessellation(p, 4e-6, 0., 4e-6); });
    p.seeds_file = "outside.txt";
    expect_error("seed (5, 1) um in a 4 um wide specimen",
                 "'outside.txt': the seed (5.000000, 1.000000)",
                 [&]() { make_tessellation(p, 4e-6, 0., 4e-6); });
  }
  deallog << "OK" << std::endl;
}
