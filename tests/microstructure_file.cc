// Expected: a polycrystal read from a microstructure file (MSH 2.2,
// include/grainshear/geometry/microstructure_file.h) against the same
// geometry built by the generator, and the file's errors.
// (1) Four square grains of 2 x 2 µm tiling a 4 x 4 µm specimen, written by
//     hand: grains 11 and 12 as two triangles each (diagonals in both
//     directions), 13 as one quadrilateral, 14 as four triangles around its
//     centre. The generator with seeds at the squares' centres (no Lloyd
//     steps, so the Voronoi cells are the squares) gives the same grains.
//     References, exact: every grain's area 4 µm²; the grain-boundary length
//     12 µm (x = 2 and y = 2, 4 µm each, and x = 0 = L between the two
//     columns, 4 µm across the periodic boundary), paired completely
//     (nothing unmatched) in both meshes; cell counts 3 per triangle and 4
//     per quadrilateral (6 + 6 + 4 + 12 = 28); labels = the physical tags;
//     every cell convex. The file also builds a stack through
//     make_stack_mesh (specimen cells 28, periodic faces paired).
// (2) Broken files, each refused with a message that names the file and
//     the line or the position: MSH 4.1; a node outside the specimen; an
//     element without a physical tag; a hole (one triangle missing); a node
//     on x = L moved off its partner's height (not periodic).
// (3) Labelled images of 4 x 4 pixels of 1 µm: the same four squares as
//     text (2 x 2 blocks of one label each), refined once for the element
//     size 0.5 µm: 64 cells, every grain 4 µm², 12 µm of grain boundary;
//     a checkerboard of 16 labels as PGM (P2): every grain 1 µm², grain
//     boundaries on x = 1, 2, 3 and x = 0 = L (16 µm) and y = 1, 2, 3
//     (12 µm), 28 µm. Refused: a row with a missing pixel, non-square pixels
//     (4 x 3 pixels on 4 x 4 µm).

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/tria.h>
#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/microstructure_file.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/roughness.h>
#include <grainshear/geometry/stack.h>

#include <fstream>
#include <map>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

namespace
{
  // Nodes (µm): the 3 x 3 lattice of the squares' corners, 10 = centre of
  // grain 14 (the square [2, 4] x [2, 4]).
  const char *nodes = "$Nodes\n10\n"
                      "1 0 0 0\n2 2 0 0\n3 4 0 0\n"
                      "4 0 2 0\n5 2 2 0\n6 4 2 0\n"
                      "7 0 4 0\n8 2 4 0\n9 4 4 0\n"
                      "10 3 3 0\n$EndNodes\n";

  std::string
  elements(const bool with_hole, const bool untagged)
  {
    std::string e = "$Elements\n";
    std::string body;
    unsigned    n = 0;
    const auto  add = [&](const std::string &type_and_nodes,
                         const unsigned int tag) {
      ++n;
      body += std::to_string(n) + " " + type_and_nodes.substr(0, 1) + " " +
              (untagged && n == 3 ? std::string("0") :
                                    "2 " + std::to_string(tag) + " 1") +
              type_and_nodes.substr(1) + "\n";
    };
    add("2 1 2 5", 11); // grain 11: [0,2] x [0,2], diagonal 1-5
    if (!with_hole)
      add("2 1 5 4", 11);
    add("2 2 3 6", 12); // grain 12: [2,4] x [0,2], diagonal 2-6
    add("2 2 6 5", 12);
    add("3 4 5 8 7", 13); // grain 13: [0,2] x [2,4], a quadrilateral
    add("2 5 6 10", 14);  // grain 14: four triangles around node 10
    add("2 6 9 10", 14);
    add("2 9 8 10", 14);
    add("2 8 5 10", 14);
    add("1 1 2", 99); // a line: ignored
    return e + std::to_string(n) + "\n" + body + "$EndElements\n";
  }

  void
  write(const std::string &name, const std::string &text)
  {
    std::ofstream(name) << text;
  }

  void
  report(const std::string     &name,
         const PolycrystalMesh &mesh,
         const double           grain_area = 4e-12)
  {
    Triangulation<2> tria;
    create_polycrystal_triangulation(tria, mesh);
    tria.refine_global(mesh.global_refinements);
    std::map<unsigned int, double> area;
    for (const auto &cell : tria.active_cell_iterators())
      {
        auto coarse = Triangulation<2>::cell_iterator(cell);
        while (coarse->level() > 0)
          coarse = coarse->parent();
        area[mesh.grain_of_cell[coarse->index()]] += cell->measure();
      }
    bool areas = area.size() == mesh.n_grains;
    for (const auto &[grain, a] : area)
      areas = areas && std::abs(a - grain_area) < 1e-12 * grain_area;
    const GrainBoundaryTable table =
      find_grain_boundary_face_pairs(tria, mesh.grain_of_cell);
    deallog << name << ": " << mesh.n_grains << " grains, "
            << tria.n_active_cells() << " cells, every grain "
            << 1e12 * grain_area << " um^2: " << (areas ? "yes" : "no")
            << ", paired grain-boundary length "
            << 1e6 * table.total_length << " um, unmatched "
            << 1e6 * table.unmatched_length << " um, convex "
            << (mesh.quality.min_corner_sine > 0 ? "yes" : "no") << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);
  const std::string format = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  const std::string names =
    "$PhysicalNames\n1\n2 11 \"grain\"\n$EndPhysicalNames\n";

  // (1)
  write("four.msh", format + names + nodes + elements(false, false));
  std::vector<std::uint64_t> labels;
  const PolycrystalMesh      from_file =
    read_microstructure_file("four.msh", 4e-6, 0., 4e-6, 0.5e-6, labels);
  report("file", from_file);
  deallog << "labels";
  for (const auto l : labels)
    deallog << ' ' << l;
  deallog << std::endl;

  write("centres.txt", "1 1\n3 1\n1 3\n3 3\n");
  PolycrystalParameters prm;
  prm.seeds_file       = "centres.txt";
  prm.lloyd_iterations = 0;
  prm.element_size_um  = 0.5;
  report("generator",
         make_polycrystal_mesh(make_tessellation(prm, 4e-6, 0., 4e-6), prm));

  {
    StackParameters stack;
    stack.width_um           = 4;
    stack.specimen_height_um = 4;
    stack.anvil_height_um    = 2;
    stack.element_size_um    = 0.5;
    stack.specimen_mesh      = "polycrystal";
    stack.target_interface   = "contact";
    stack.flyer_interface    = "contact";
    PolycrystalParameters file_prm;
    file_prm.microstructure_file = "four.msh";
    parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
    const StackMesh stack_mesh =
      make_stack_mesh(tria, stack, file_prm, std::array<RoughnessParameters, 4>());
    unsigned int specimen = 0;
    for (const auto &cell : tria.active_cell_iterators())
      specimen += cell->material_id() == Body::specimen;
    deallog << "stack: specimen cells " << specimen << ", periodic face pairs "
            << stack_mesh.periodic_faces.size() << ", grain labels "
            << stack_mesh.grain_label.size() << std::endl;
  }

  // (2)
  const auto read = [](const std::string &name) {
    return [name]() {
      std::vector<std::uint64_t> l;
      read_microstructure_file(name, 4e-6, 0., 4e-6, 0.5e-6, l);
    };
  };
  std::string moved = nodes;
  moved.replace(moved.find("6 4 2 0"), 7, "6 4 2.5 0");
  std::string outside = nodes;
  outside.replace(outside.find("10 3 3 0"), 8, "10 3 5 0");
  std::vector<std::tuple<std::string, std::string, std::string>> cases = {
    {"v41.msh",
     "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n",
     "'v41.msh', line 2: MSH version '4.1'"},
    {"outside.msh",
     format + outside + elements(false, false),
     "line 15: node 10 at (3.000000, 5.000000) µm lies outside the specimen"},
    {"untagged.msh",
     format + nodes + elements(false, true),
     "line 21: element 3 has no physical tag"},
    {"hole.msh",
     format + nodes + elements(true, false),
     "holes or overlaps"},
    {"moved.msh",
     format + moved + elements(false, false),
     "not periodic in x: the node at y = 2.000000 µm on x = 0 has no partner"}};
  // (3)
  write("blocks.txt", "# 2 x 2 blocks\n3 3 4 4\n3 3 4 4\n1 1 2 2\n1 1 2 2\n");
  report("blocks.txt",
         read_microstructure_file("blocks.txt", 4e-6, 0., 4e-6, 0.5e-6, labels));
  deallog << "labels";
  for (const auto l : labels)
    deallog << ' ' << l;
  deallog << std::endl;
  std::string checker = "P2\n# 16 grains\n4 4\n15\n";
  for (unsigned int k = 0; k < 16; ++k)
    checker += std::to_string(k) + (k % 4 == 3 ? "\n" : " ");
  write("checker.pgm", checker);
  report("checker.pgm",
         read_microstructure_file("checker.pgm", 4e-6, 0., 4e-6, 1e-6, labels),
         1e-12);
  const std::vector<std::tuple<std::string, std::string, std::string>>
    image_cases = {{"ragged.txt",
                    "1 1 2 2\n1 1 2\n3 3 4 4\n3 3 4 4\n",
                    "'ragged.txt': image row 2 has 3 pixels, the first row 4"},
                   {"flat.txt",
                    "1 1 2 2\n1 1 2 2\n3 3 4 4\n",
                    "4 x 3 pixels on a 4.000000 x 4.000000 µm specimen are "
                    "not square"}};
  cases.insert(cases.end(), image_cases.begin(), image_cases.end());
  for (const auto &[name, text, expected] : cases)
    {
      write(name, text);
      const std::string what = GrainShearTests::refusal(read(name));
      deallog << name << ": refused with the expected message "
              << (what.find(expected) != std::string::npos ? "yes" : "NO: " + what)
              << std::endl;
    }
}
