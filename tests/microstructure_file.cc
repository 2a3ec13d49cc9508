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
//     the line or the position: MSH 4.1 binary; a node outside the specimen; an
//     element without a physical tag; a hole (one triangle missing); a node
//     on x = L moved off its partner's height (not periodic).
// (3) Labelled images of 4 x 4 pixels of 1 µm: the same four squares as
//     text (2 x 2 blocks of one label each), refined once for the element
//     size 0.5 µm: 64 cells, every grain 4 µm², 12 µm of grain boundary;
//     a checkerboard of 16 labels as PGM (P2): every grain 1 µm², grain
//     boundaries on x = 1, 2, 3 and x = 0 = L (16 µm) and y = 1, 2, 3
//     (12 µm), 28 µm. Refused: a row with a missing pixel, non-square pixels
//     (4 x 3 pixels on 4 x 4 µm).
// (4) The four squares of (1) as MSH 4.1 ASCII: nodes in blocks of points,
//     a curve (parametric) and surfaces, in another order than in (1);
//     elements in blocks per surface (physical tags 11 to 14 in $Entities),
//     with a block of lines and one of points (ignored) and a surface
//     without a physical tag or elements (ignored). Reference: the MSH 2.2
//     reading of (1), exactly (vertices, cells, grains, boundary lines,
//     labels, quality), and the same report line. Then broken MSH 4.1
//     files, each message printed (file and line): MSH 4.0; a truncated
//     node block; a wrong node count; a node tag not found; an element type
//     that is neither triangle nor quadrilateral in a surface; a surface of
//     elements without a physical tag, and one with two; too few element
//     blocks announced; $Elements without $Entities.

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

  // The geometry of nodes and elements(false, false) as MSH 4.1: points
  // 1 to 4 at the specimen's corners, curve 1 its bottom (physical 99),
  // surfaces 1 to 4 the grains 11 to 14, surface 5 untagged and empty.
  const char *entities41 = "$Entities\n4 2 5 0\n"
                           "1 0 0 0 0\n2 4 0 0 0\n3 4 4 0 0\n4 0 4 0 1 98\n"
                           "1 0 0 0 4 0 0 1 99 2 1 -2\n"
                           "2 0 0 0 0 4 0 0 2 1 -4\n"
                           "1 0 0 0 2 2 0 1 11 0\n"
                           "2 2 0 0 4 2 0 1 12 0\n"
                           "3 0 2 0 2 4 0 1 13 0\n"
                           "4 2 2 0 4 4 0 1 14 0\n"
                           "5 0 0 0 4 4 0 0 0\n"
                           "$EndEntities\n";
  const char *nodes41 = "$Nodes\n5 10 1 10\n"
                        "0 1 0 1\n1\n0 0 0\n"
                        "0 2 0 1\n3\n4 0 0\n"
                        "1 1 1 1\n2\n2 0 0 0.5\n"
                        "2 5 0 6\n4\n5\n6\n7\n8\n9\n"
                        "0 2 0\n2 2 0\n4 2 0\n0 4 0\n2 4 0\n4 4 0\n"
                        "2 4 1 1\n10\n3 3 0 0.5 0.5\n"
                        "$EndNodes\n";
  const char *elements41 = "$Elements\n6 11 1 102\n"
                           "1 1 1 1\n101 1 2\n"
                           "2 1 2 2\n1 1 2 5\n2 1 5 4\n"
                           "2 2 2 2\n3 2 3 6\n4 2 6 5\n"
                           "2 3 3 1\n5 4 5 8 7\n"
                           "2 4 2 4\n6 5 6 10\n7 6 9 10\n8 9 8 10\n"
                           "9 8 5 10\n"
                           "0 4 15 1\n102 7\n"
                           "$EndElements\n";

  /// @p text with @p from replaced by @p to (once; it must be there).
  std::string
  replaced(std::string text, const std::string &from, const std::string &to)
  {
    const auto at = text.find(from);
    AssertThrow(at != std::string::npos, ExcInternalError());
    return text.replace(at, from.size(), to);
  }

  /// Whether two meshes are the same, exactly.
  bool
  same(const PolycrystalMesh &a, const PolycrystalMesh &b)
  {
    bool equal = a.vertices == b.vertices && a.cells.size() == b.cells.size() &&
                 a.grain_of_cell == b.grain_of_cell &&
                 a.n_grains == b.n_grains &&
                 a.global_refinements == b.global_refinements &&
                 a.quality.min == b.quality.min &&
                 a.quality.mean == b.quality.mean &&
                 a.quality.min_corner_sine == b.quality.min_corner_sine &&
                 a.boundary.boundary_lines.size() ==
                   b.boundary.boundary_lines.size();
    for (unsigned int c = 0; equal && c < a.cells.size(); ++c)
      equal = a.cells[c].vertices == b.cells[c].vertices &&
              a.cells[c].material_id == b.cells[c].material_id;
    for (unsigned int l = 0; equal && l < a.boundary.boundary_lines.size(); ++l)
      equal = a.boundary.boundary_lines[l].vertices ==
                b.boundary.boundary_lines[l].vertices &&
              a.boundary.boundary_lines[l].boundary_id ==
                b.boundary.boundary_lines[l].boundary_id;
    return equal;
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
     "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n",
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
  // (4)
  const std::string format41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string four41   = format41 + names + entities41 + nodes41 +
                             elements41;
  write("four41.msh", four41);
  std::vector<std::uint64_t> labels41;
  const PolycrystalMesh      from_41 =
    read_microstructure_file("four41.msh", 4e-6, 0., 4e-6, 0.5e-6, labels41);
  std::vector<std::uint64_t> labels22;
  const PolycrystalMesh      from_22 =
    read_microstructure_file("four.msh", 4e-6, 0., 4e-6, 0.5e-6, labels22);
  report("four41.msh", from_41);
  deallog << "four41.msh: the mesh of four.msh (MSH 2.2), exactly: "
          << (same(from_41, from_22) && labels41 == labels22 ? "yes" : "NO")
          << "; labels";
  for (const auto l : labels41)
    deallog << ' ' << l;
  deallog << std::endl;

  const std::string body = names + entities41 + nodes41 + elements41;
  const std::vector<std::pair<std::string, std::string>> broken41 = {
    {"v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n" + body},
    {"truncated41.msh",
     format41 + names + entities41 +
       replaced(nodes41, "10\n3 3 0 0.5 0.5\n", "10\n") + elements41},
    {"count41.msh",
     format41 + names + entities41 +
       replaced(nodes41, "5 10 1 10", "5 11 1 10") + elements41},
    {"unknown41.msh",
     format41 + names + entities41 + nodes41 +
       replaced(elements41, "9 8 5 10", "9 8 5 11")},
    {"type41.msh",
     format41 + names + entities41 + nodes41 +
       replaced(elements41, "2 3 3 1\n5 4 5 8 7", "2 3 16 1\n5 4 5 8 7")},
    {"untagged41.msh",
     format41 + names +
       replaced(entities41, "2 2 0 0 4 2 0 1 12 0", "2 2 0 0 4 2 0 0 0") +
       nodes41 + elements41},
    {"two_tags41.msh",
     format41 + names +
       replaced(entities41, "3 0 2 0 2 4 0 1 13 0", "3 0 2 0 2 4 0 2 13 15 0") +
       nodes41 + elements41},
    {"blocks41.msh",
     format41 + names + entities41 + nodes41 +
       replaced(elements41, "6 11 1 102", "5 11 1 102")},
    {"no_entities41.msh", format41 + names + nodes41 + elements41}};
  for (const auto &[name, text] : broken41)
    {
      write(name, text);
      std::string what = GrainShearTests::refusal(read(name));
      // The message without deal.II's frame (source line, condition,
      // stack trace).
      const auto from = what.find("Microstructure file '");
      if (from != std::string::npos)
        what = what.substr(from, std::min(what.find(" Stacktrace", from),
                                          what.find(" ---", from)) -
                                   from);
      deallog << name << ": " << what << std::endl;
    }
}
