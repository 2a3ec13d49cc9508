// Expected: the split-triangles polycrystal mesh (the default Mesh algorithm)
// has cells at its nominal size, for three seeds and two grain sizes
// (d = 2 µm = 4 h and d = 5 µm = 10 h, h = 0.5 µm, 40 x 40 µm specimen).
// The two figures that set the cost of a run:
//  - transit-time ratio: the smallest transit time over that of a cell of the
//    nominal size, h_min / h with h_min the shortest vertex distance of any
//    cell (the stable step of TimeLoop::smallest_transit_time; every grain has
//    the same fastest wave speed, so it cancels). Bounds: >= 0.3 at d = 4 h,
//    >= 0.45 at d = 10 h. Why not more: a quad of a split triangle is no
//    longer than a third of the triangle's height (an equilateral triangle of
//    side a gives 0.289 a = 0.72 h at a = 2.5 h), and a triangle on a
//    grain-boundary edge of length s has a height over its longest side
//    below s, so an edge of h gives h / 3 (doc/polycrystal.md).
//  - cell-count ratio: cells h² / (L H), bound <= 1.5 (0.90 h² per cell for
//    equilateral triangles of side 2.5 h).
// For comparison the same figures of Mesh algorithm = split grains (each
// grain split at its centroid, refined uniformly) are printed with their
// ratios to the split-triangles figures; these are measurements of the older
// algorithm, bounded only in that the new mesh must be better on both.
// Also checked against exact references: the cells tile the specimen (sum of
// cell measures = L H to 1e-12 relative), every grain-boundary face has its
// partner (unmatched length 0, paired length = the polygons' grain-boundary
// length to 1e-12 relative), every cell is convex (corner sines > 0), and no
// refinement is needed (0 global refinements).

#include <deal.II/grid/tria.h>
#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

namespace
{
  struct Figures
  {
    double       transit_ratio = 0, cell_ratio = 0, q_min = 0, mean_h = 0;
    double       area_error = 0, pair_error = 0, unmatched = 0;
    double       min_corner_sine = 0;
    unsigned int refinements = 0;
  };

  Figures
  measure(const double d_um, const unsigned int seed, const std::string &algorithm)
  {
    PolycrystalParameters prm;
    prm.mean_grain_size_um = d_um;
    prm.seed               = seed;
    prm.mesh_algorithm     = algorithm;
    prm.min_shape_quality  = 0;
    const double       L = 40e-6, H = 40e-6, h = 1e-6 * prm.element_size_um;
    const Tessellation tess = make_tessellation(prm, L, 20e-6, H);
    const PolycrystalMesh mesh = make_polycrystal_mesh(tess, prm);
    Triangulation<2>      tria;
    create_polycrystal_triangulation(tria, mesh);
    tria.refine_global(mesh.global_refinements);
    Figures f;
    f.refinements  = mesh.global_refinements;
    double shortest = 1e300, area = 0;
    for (const auto &cell : tria.active_cell_iterators())
      {
        shortest = std::min(shortest, cell->minimum_vertex_distance());
        area += cell->measure();
      }
    const ShapeQuality q = shape_quality(tria);
    f.transit_ratio      = shortest / h;
    f.cell_ratio         = tria.n_active_cells() * h * h / (L * H);
    f.q_min              = q.min;
    f.mean_h             = q.mean_h / h;
    f.min_corner_sine    = q.min_corner_sine;
    f.area_error         = std::abs(area - L * H) / (L * H);
    const GrainBoundaryTable table =
      find_grain_boundary_face_pairs(tria, mesh.grain_of_cell);
    f.unmatched  = table.unmatched_length;
    f.pair_error = std::abs(table.total_length - tess.grain_boundary_length) /
                   tess.grain_boundary_length;
    return f;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(3);
  bool all = true;
  for (const double d : {2., 5.})
    for (const unsigned int seed : {1u, 2u, 3u})
      {
        const Figures f = measure(d, seed, "split triangles");
        const Figures g = measure(d, seed, "split grains");
        const bool    within =
          f.transit_ratio >= (d == 2. ? 0.3 : 0.45) && f.cell_ratio <= 1.5;
        const bool exact = f.area_error < 1e-12 && f.pair_error < 1e-12 &&
                           f.unmatched == 0 && f.min_corner_sine > 0 &&
                           f.refinements == 0;
        const bool better = f.transit_ratio > g.transit_ratio &&
                            f.cell_ratio < g.cell_ratio;
        all = all && within && exact && better;
        deallog << "d = " << d << " um, seed " << seed
                << ": transit ratio " << f.transit_ratio << ", cell ratio "
                << f.cell_ratio << ", Q_shape min " << f.q_min
                << ", mean h_k / h " << f.mean_h << "; bounds "
                << (within ? "met" : "MISSED") << ", tiling and pairs exact "
                << (exact ? "yes" : "NO") << "; split grains: transit "
                << g.transit_ratio << ", cells " << g.cell_ratio
                << " (element-steps " << (g.cell_ratio / g.transit_ratio) /
                                           (f.cell_ratio / f.transit_ratio)
                << " times more)" << std::endl;
      }
  deallog << (all ? "OK" : "FAILED") << std::endl;
}
