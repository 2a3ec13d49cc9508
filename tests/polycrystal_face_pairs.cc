// Expected: every grain-boundary face is paired exactly once, and the pairs
// cover the grain boundaries of the tessellation.
// (1) Rectangular lattice of seeds (file), 2 columns x 3 rows in L = 4 µm,
//     H = 3 µm: the grains are the 2 x 1 rectangles [0,2] x [j,j+1] and
//     [2,4] x [j,j+1]; grain boundaries: x = 2 (3 µm), x = 0 = L between the
//     two columns (3 µm, across the periodic boundary) and y = 1, 2 (2 x 4 µm),
//     total 14 µm. Each rectangle edge is split at its midpoint, so the coarse
//     mesh has 3 x 2 + 3 x 2 + 2 x 2 x 2 = 20 pairs, 6 of them periodic, and
//     each uniform refinement doubles them: 40 (12), 80 (24). (Mesh
//     algorithm = split grains, whose midpoint splits this count assumes.)
// (2) Random, regularized tessellation (L = 12, H = 10, d = 2 µm, the default
//     split-triangles mesh): the paired
//     length equals the grain-boundary length summed over the polygons (to
//     1e-12 relative), on the coarse mesh and after 1 and 2 refinements.
// (3) The same mesh with the cells of grain 0 refined once more: the faces of
//     grain 0 are half as long as their partners, each of the partners is in
//     exactly two pairs, the length is unchanged.
// In all cases: each active grain-boundary face (id grain_boundary_id, or on
// x = 0/L facing another grain) is in exactly one pair unless its partner is
// coarser, the two grains differ, the normal is a unit vector along the
// segment's perpendicular pointing from cell 0 into cell 1, nothing is left
// unmatched, and equal faces have the same orientation (face_range {0, 1} on
// both sides).

#include <deal.II/grid/tria.h>
#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>

#include <array>
#include <fstream>
#include <map>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

/// Prints the checks; returns {pairs, pairs with a side in grain 0, faces in
/// two pairs}.
std::array<unsigned int, 3>
check(const Triangulation<2>          &tria,
      const std::vector<unsigned int> &grain_of_cell,
      const double                     polygon_length,
      const std::string               &name,
      const bool                       print_counts)
{
  const GrainBoundaryTable table =
    find_grain_boundary_face_pairs(tria, grain_of_cell);
  std::map<std::pair<CellId, unsigned int>, unsigned int> uses;
  unsigned int                                            n_periodic = 0;
  bool grains_differ = true, normals = true, orientation = true;
  for (const auto &p : table.pairs)
    {
      n_periodic += p.across_periodic_boundary;
      grains_differ        = grains_differ && p.grain[0] != p.grain[1];
      const Tensor<1, 2> t = p.segment[1] - p.segment[0];
      const Tensor<1, 2> to =
        (p.cell[1]->center() - p.shift) - p.cell[0]->center();
      normals = normals && std::abs(p.normal.norm() - 1) < 1e-12 &&
                std::abs(p.normal * t) < 1e-12 * t.norm() &&
                p.normal * to > 0 &&
                std::abs(t.norm() - p.length) < 1e-12 * p.length;
      const bool equal = p.cell[0]->level() == p.cell[1]->level();
      if (equal)
        orientation = orientation && std::abs(p.face_range[0][0]) < 1e-12 &&
                      std::abs(p.face_range[0][1] - 1) < 1e-12 &&
                      std::abs(p.face_range[1][0]) < 1e-12 &&
                      std::abs(p.face_range[1][1] - 1) < 1e-12;
      for (unsigned int s = 0; s < 2; ++s)
        ++uses[{p.cell_id[s], p.face_no[s]}];
    }
  // every grain-boundary face of the mesh is used once (twice if its
  // partners are finer); faces on x = 0/L are only used if they face
  // another grain
  bool         once    = true;
  unsigned int n_twice = 0;
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->at_boundary(f))
        {
          const auto id = cell->face(f)->boundary_id();
          const auto it = uses.find({cell->id(), f});
          if (id == grain_boundary_id)
            once = once && it != uses.end() && it->second <= 2;
        }
  unsigned int n_grain_0 = 0;
  for (const auto &p : table.pairs)
    n_grain_0 += (p.grain[0] == 0 || p.grain[1] == 0);
  for (const auto &[face, n] : uses)
    n_twice += (n == 2);
  deallog << name;
  if (print_counts)
    deallog << ": pairs " << table.pairs.size() << " (" << n_periodic
            << " across x = 0/L), paired length " << 1e6 * table.total_length
            << " um";
  deallog << ": paired length = polygons "
          << (std::abs(table.total_length - polygon_length) <
              1e-12 * polygon_length)
          << ", faces in a pair " << once << ", none in two pairs "
          << (n_twice == 0) << ", grains differ " << grains_differ
          << ", normals " << normals << ", same orientation " << orientation
          << ", unmatched " << (table.unmatched_length == 0) << std::endl;
  return {{static_cast<unsigned int>(table.pairs.size()), n_grain_0, n_twice}};
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog();

  {
    std::ofstream("lattice.txt")
      << "1 0.5\n3 0.5\n1 1.5\n3 1.5\n1 2.5\n3 2.5\n";
    PolycrystalParameters prm;
    prm.seeds_file             = "lattice.txt";
    prm.lloyd_iterations       = 0;
    prm.mesh_algorithm         = "split grains"; // the midpoint count above
    const Tessellation    tess = make_tessellation(prm, 4e-6, 0., 3e-6);
    const PolycrystalMesh mesh = make_polycrystal_mesh(tess, prm);
    deallog << "lattice: grains " << tess.n_grains << ", pieces "
            << tess.pieces.size() << ", coarse cells " << mesh.cells.size()
            << ", grain-boundary length " << 1e6 * tess.grain_boundary_length
            << " um" << std::endl;
    Triangulation<2> tria;
    create_polycrystal_triangulation(tria, mesh);
    for (unsigned int r = 0; r < 3; ++r)
      {
        check(tria,
              mesh.grain_of_cell,
              14e-6,
              "  " + std::to_string(r) + " refinements",
              true);
        tria.refine_global(1);
      }
  }
  {
    PolycrystalParameters prm;
    prm.seed                   = 3;
    const Tessellation    tess = make_tessellation(prm, 12e-6, 20e-6, 10e-6);
    const PolycrystalMesh mesh = make_polycrystal_mesh(tess, prm);
    deallog << "random: grains " << tess.n_grains << std::endl;
    Triangulation<2> tria;
    create_polycrystal_triangulation(tria, mesh);
    std::array<unsigned int, 3> counts{};
    for (unsigned int r = 0; r < 3; ++r)
      {
        const auto now = check(tria,
                               mesh.grain_of_cell,
                               tess.grain_boundary_length,
                               "  " + std::to_string(r) + " refinements",
                               false);
        if (r > 0)
          deallog << "    pairs doubled by the refinement: "
                  << (now[0] == 2 * counts[0]) << std::endl;
        counts = now;
        if (r < 2)
          tria.refine_global(1);
      }
    for (const auto &cell : tria.active_cell_iterators())
      {
        auto coarse = Triangulation<2>::cell_iterator(cell);
        while (coarse->level() > 0)
          coarse = coarse->parent();
        if (mesh.grain_of_cell[coarse->index()] == 0)
          cell->set_refine_flag();
      }
    tria.execute_coarsening_and_refinement();
    const auto now = check(tria,
                           mesh.grain_of_cell,
                           tess.grain_boundary_length,
                           "  grain 0 refined once more",
                           false);
    // each face of grain 0 splits into two pairs; its partner is in both
    deallog << "    pairs: one more per face of grain 0 "
            << (now[0] == counts[0] + counts[1])
            << ", faces in two pairs = faces of grain 0 before "
            << (now[2] == counts[1]) << std::endl;
  }
  deallog << "OK" << std::endl;
}
