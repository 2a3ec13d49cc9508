// Expected: the mesh quality Q_shape = 16 A / P^2 (Eq. 7 with C = 16) and its
// refusal, for Mesh algorithm = split grains (tests/polycrystal_nominal_mesh.cc
// covers the default, split triangles).
// (1) Square lattice of seeds (file), 4 x 4 in a 4 x 4 µm specimen: the grains
//     are unit squares, each split into four 0.5 x 0.5 squares, so Q_shape = 1
//     (min and mean) and every corner has sine 1, also after the two
//     refinements that h = 0.2 µm needs (h_k = P_k / 4 = 0.5 coarse, 0.125
//     after two, 0.25 > 0.2 after one). A 2 x 2 lattice in 4 x 2 µm gives
//     rectangles 1 x 0.5: Q = 16 * 0.5 / 3^2 = 0.8889, corner sine 1, and
//     two refinements (h_k = 0.75, 0.375, 0.1875).
// (2) Random grains with the defaults (L = 20, H = 10, d = 2, h = 0.5 µm):
//     Q_shape min >= 0.25 (the default threshold) on the coarse and on the
//     refined mesh, mean >= 0.85 (a regular hexagon split at its centroid
//     gives kites with sides sqrt(3)/2 a and a/2 and Q = 4 sqrt(3) /
//     (4 + 2 sqrt(3)) = 0.928; the Lloyd-relaxed grains are close to that),
//     positive Jacobian at all corners, the predicted refined quality equal to
//     the one measured on the refined deal.II mesh, and the number of
//     refinements the smallest that brings every h_k to h or below.
// (3) A threshold of 0.99 is refused with an exception that names
//     "Geometry/Polycrystal/Minimum shape quality".

#include <deal.II/grid/tria.h>
#include <grainshear/geometry/polycrystal.h>

#include <fstream>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(4);

  {
    std::ofstream squares("squares.txt");
    for (unsigned int j = 0; j < 4; ++j)
      for (unsigned int i = 0; i < 4; ++i)
        squares << i + 0.5 << ' ' << j + 0.5 << '\n';
    squares.close();
    std::ofstream("rectangles.txt") << "1 0.5\n3 0.5\n1 1.5\n3 1.5\n";
    for (const auto &[file, L, H] :
         {std::make_tuple("squares.txt", 4e-6, 4e-6),
          std::make_tuple("rectangles.txt", 4e-6, 2e-6)})
      {
        PolycrystalParameters prm;
        prm.mesh_algorithm   = "split grains";
        prm.seeds_file       = file;
        prm.lloyd_iterations = 0;
        prm.element_size_um  = 0.2;
        const PolycrystalMesh mesh =
          make_polycrystal_mesh(make_tessellation(prm, L, 0., H), prm);
        deallog << file << ": coarse Q_shape min " << mesh.quality.min
                << " mean " << mesh.quality.mean << ", corner sine "
                << mesh.quality.min_corner_sine << "; "
                << mesh.global_refinements << " refinements: min "
                << mesh.refined_quality.min << " mean "
                << mesh.refined_quality.mean << std::endl;
      }
  }
  {
    PolycrystalParameters prm;
    prm.mesh_algorithm    = "split grains";
    const double          L = 20e-6, H = 10e-6;
    const Tessellation    tess = make_tessellation(prm, L, 20e-6, H);
    const PolycrystalMesh mesh = make_polycrystal_mesh(tess, prm);
    Triangulation<2>      tria;
    create_polycrystal_triangulation(tria, mesh);
    tria.refine_global(mesh.global_refinements);
    const ShapeQuality fine = shape_quality(tria);
    const double       h    = 0.5e-6;
    const unsigned int k    = mesh.global_refinements;
    deallog << "random grains: coarse min >= 0.25 "
            << (mesh.quality.min >= 0.25) << ", mean >= 0.85 "
            << (mesh.quality.mean >= 0.85) << ", corner sines > 0 "
            << (mesh.quality.min_corner_sine > 0) << "; refined min >= 0.25 "
            << (fine.min >= 0.25) << ", mean >= 0.85 " << (fine.mean >= 0.85)
            << ", as predicted "
            << (std::abs(fine.min - mesh.refined_quality.min) < 1e-12 &&
                std::abs(fine.mean - mesh.refined_quality.mean) < 1e-12 &&
                fine.n_cells == mesh.refined_quality.n_cells)
            << ", h_k <= h " << (fine.max_h <= h)
            << ", not after one refinement less "
            << (k > 0 && mesh.quality.max_h / std::pow(2., k - 1) > h)
            << std::endl;

    prm.min_shape_quality = 0.99;
    try
      {
        make_polycrystal_mesh(tess, prm);
        deallog << "threshold 0.99: accepted (wrong)" << std::endl;
      }
    catch (const ExceptionBase &e)
      {
        const std::string what =
          GrainShearTests::collapse_white_space(e.what());
        deallog
          << "threshold 0.99: refused, message names the parameter "
          << (what.find(
                "Geometry/Polycrystal/Minimum shape quality = 0.990000") !=
              std::string::npos)
          << std::endl;
      }
  }
  deallog << "OK" << std::endl;
}
