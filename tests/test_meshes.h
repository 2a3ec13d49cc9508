// Small meshes several tests build by hand.
#ifndef grainshear_tests_test_meshes_h
#define grainshear_tests_test_meshes_h

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>

#include <fstream>
#include <vector>

namespace GrainShearTests
{
  /// Append an nx x ny block of cells [x0, x1] x [y0, y1] with its own
  /// vertices (deal.II vertex order) and material @p material.
  inline void
  add_block(std::vector<dealii::Point<2>>    &vertices,
            std::vector<dealii::CellData<2>> &cells,
            const double                      x0,
            const double                      x1,
            const unsigned int                nx,
            const double                      y0,
            const double                      y1,
            const unsigned int                ny,
            const dealii::types::material_id  material)
  {
    const unsigned int base = vertices.size();
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        vertices.emplace_back(x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          dealii::CellData<2> c;
          const unsigned int  v = base + j * (nx + 1) + i;
          c.vertices            = {v, v + 1, v + nx + 1, v + nx + 2};
          c.material_id         = material;
          cells.push_back(c);
        }
  }

  /// Two grains from seeds (0, 5) and (10, 5) µm in a 20 x 10 µm specimen
  /// (grain boundaries x = 5, 15 µm and none else): its tessellation and
  /// mesh, the triangulation made periodic in x (connectivity only) and
  /// refined twice. The grains are split at their centroids (Mesh algorithm
  /// = split grains): the rectangles give the regular face counts that the
  /// tests using this mesh check by hand.
  struct TwoGrains
  {
    GrainShear::Geometry::PolycrystalParameters parameters;
    GrainShear::Geometry::Tessellation          tessellation;
    GrainShear::Geometry::PolycrystalMesh       mesh;
  };

  inline TwoGrains
  make_two_grains(dealii::parallel::distributed::Triangulation<2> &tria)
  {
    namespace Geometry = GrainShear::Geometry;
    const MPI_Comm comm = tria.get_communicator();
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::ofstream("two_grains.txt") << "0 5\n10 5\n";
    MPI_Barrier(comm);
    TwoGrains two;
    two.parameters.seeds_file       = "two_grains.txt";
    two.parameters.lloyd_iterations = 0;
    two.parameters.mesh_algorithm   = "split grains";
    two.tessellation =
      Geometry::make_tessellation(two.parameters, 20e-6, 0., 10e-6);
    two.mesh = Geometry::make_polycrystal_mesh(two.tessellation, two.parameters);
    Geometry::create_polycrystal_triangulation(tria, two.mesh);
    std::vector<dealii::GridTools::PeriodicFacePair<
      dealii::Triangulation<2>::cell_iterator>>
      periodic;
    dealii::GridTools::collect_periodic_faces(tria,
                                              Geometry::BoundaryId::left,
                                              Geometry::BoundaryId::right,
                                              0,
                                              periodic);
    tria.add_periodicity(periodic); // connectivity only (welds A's two pieces)
    tria.refine_global(2);
    return two;
  }
} // namespace GrainShearTests

#endif
