// Benchmark of the polycrystal geometry (doc/polycrystal.md): generates the full-scale
// specimen of experiment 7-1025 (L = 100 µm wide, periodic in x, H = 540 µm
// thick, 2 µm grains, refined until no element size h_k = P_k / 4 exceeds
// 0.5 µm) and prints the grain and cell counts, the shape quality
// Q_shape = 16 A / P^2 (Eq. 7, C = 16) of the coarse and of the refined cells,
// the measured grain size and the wall time of each stage. Not a test: it
// prints figures.
//
//   benchmark_polycrystal_mesh [key=value ...]
//     L=100 H=540 d=2 h=0.5 seed=1 lloyd=20 lmin=1 qmin=0.25   (µm, see
//     Geometry/Polycrystal in polycrystal.h)
//     mesh=grains     Mesh algorithm = split grains (default: split
//                     triangles, the mesh at its nominal size)
//     distributed=1   build a parallel::distributed::Triangulation (p4est)
//                     instead of a serial one
//     glue=1          add_periodicity on the pairs on x = 0/L and on the
//                     coarse grain-boundary pairs (grain_boundary_glue_pairs)
//                     before refining, so that partners become ghosts
//     verbose=1       print the piece with the shortest edge
//     vtu=FILE        write the refined mesh with grain id and Q_shape as
//                     cell data (DataOut, zlib-compressed VTU; the script in
//                     doc/polycrystal.md renders it with matplotlib)
//
// Run with mpirun for distributed=1 on several ranks.

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/numerics/data_out.h>
#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>

using namespace dealii;
using namespace GrainShear::Geometry;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  std::map<std::string, std::string> arg = {{"L", "100"},
                                            {"H", "540"},
                                            {"y0", "20"},
                                            {"d", "2"},
                                            {"h", "0.5"},
                                            {"seed", "1"},
                                            {"lloyd", "20"},
                                            {"lmin", "1"},
                                            {"qmin", "0.25"},
                                            {"distributed", "0"},
                                            {"vtu", ""},
                                            {"verbose", "0"},
                                            {"glue", "0"},
                                            {"mesh", "triangles"}};
  for (int i = 1; i < argc; ++i)
    {
      const std::string a  = argv[i];
      const auto        eq = a.find('=');
      if (eq == std::string::npos || arg.count(a.substr(0, eq)) == 0)
        {
          if (root)
            std::cerr << "unknown argument '" << a << "'\n";
          return 2;
        }
      arg[a.substr(0, eq)] = a.substr(eq + 1);
    }
  PolycrystalParameters prm;
  prm.mean_grain_size_um    = std::stod(arg["d"]);
  prm.element_size_um       = std::stod(arg["h"]);
  prm.seed                  = std::stoul(arg["seed"]);
  prm.lloyd_iterations      = std::stoul(arg["lloyd"]);
  prm.min_edge_length_ratio = std::stod(arg["lmin"]);
  prm.min_shape_quality     = std::stod(arg["qmin"]);
  AssertThrow(arg["mesh"] == "triangles" || arg["mesh"] == "grains",
              ExcMessage("mesh=triangles or mesh=grains"));
  prm.mesh_algorithm = "split " + arg["mesh"];
  const double L = 1e-6 * std::stod(arg["L"]), H = 1e-6 * std::stod(arg["H"]),
               y0 = 1e-6 * std::stod(arg["y0"]);

  std::ostream &out = std::cout;
  out << std::fixed;
  Timer      timer;
  const auto stage = [&](const std::string &name) {
    timer.stop();
    if (root)
      out << "  [" << std::setprecision(3) << std::setw(7) << timer.wall_time()
          << " s] " << name << std::endl;
    timer.reset();
    timer.start();
  };
  if (root)
    out << "Polycrystal " << arg["L"] << " x " << arg["H"]
        << " um, d = " << arg["d"] << " um, h = " << arg["h"] << " um, seed "
        << prm.seed << ", " << prm.lloyd_iterations
        << " Lloyd iterations, l_min = " << prm.min_edge_length_ratio
        << " h, mesh algorithm " << prm.mesh_algorithm << std::endl;
  timer.start();

  const Tessellation tess = make_tessellation(prm, L, y0, H);
  stage("tessellation (CGAL Voronoi, Lloyd, regularization)");
  if (arg["verbose"] == "1" && root)
    {
      double       shortest = 1e300;
      unsigned int worst    = 0;
      for (unsigned int p = 0; p < tess.pieces.size(); ++p)
        for (unsigned int i = 0; i < tess.pieces[p].polygon.size(); ++i)
          {
            const auto  &poly = tess.pieces[p].polygon;
            const double l    = poly[i].distance(poly[(i + 1) % poly.size()]);
            if (l < shortest)
              {
                shortest = l;
                worst    = p;
              }
          }
      out << "piece with the shortest edge (" << 1e6 * shortest
          << " um), grain " << tess.pieces[worst].grain << ":\n";
      for (unsigned int i = 0; i < tess.pieces[worst].polygon.size(); ++i)
        out << "  (" << 1e6 * tess.pieces[worst].polygon[i][0] << ", "
            << 1e6 * tess.pieces[worst].polygon[i][1] << ") edge id "
            << int(tess.pieces[worst].edge_id[i]) << " spoke "
            << tess.pieces[worst].spoke_corner[i] << "\n";
    }
  const PolycrystalMesh mesh = make_polycrystal_mesh(tess, prm);
  stage("quadrilateral coarse mesh");

  std::unique_ptr<Triangulation<2>> tria;
  if (arg["distributed"] == "1")
    tria =
      std::make_unique<parallel::distributed::Triangulation<2>>(MPI_COMM_WORLD);
  else
    tria = std::make_unique<Triangulation<2>>();
  create_polycrystal_triangulation(*tria, mesh);
  stage(std::string("create_triangulation (") +
        (arg["distributed"] == "1" ? "p4est" : "serial") + ")");
  std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>>
    periodic;
  GridTools::collect_periodic_faces(
    *tria, BoundaryId::left, BoundaryId::right, 0, periodic);
  const auto welded = same_grain_periodic_pairs(periodic, mesh.grain_of_cell);
  stage("collect_periodic_faces");
  if (arg["glue"] == "1")
    {
      auto glue = grain_boundary_glue_pairs(*tria, mesh.grain_of_cell);
      if (root)
        out << "  gluing " << periodic.size() << " periodic and " << glue.size()
            << " grain-boundary coarse face pairs" << std::endl;
      glue.insert(glue.end(), periodic.begin(), periodic.end());
      tria->add_periodicity(glue);
      stage("add_periodicity (glue)");
    }
  tria->refine_global(mesh.global_refinements);
  stage("refine_global(" + std::to_string(mesh.global_refinements) + ")");
  const ShapeQuality fine = shape_quality(*tria);
  AssertThrow(std::abs(fine.min - mesh.refined_quality.min) < 1e-9 &&
                fine.n_cells == mesh.refined_quality.n_cells,
              ExcMessage("refined quality differs from its prediction"));
  stage("shape quality of the refined cells");
  const GrainBoundaryTable table =
    find_grain_boundary_face_pairs(*tria, mesh.grain_of_cell);
  stage("grain-boundary face pairs");

  const double gb_length =
    Utilities::MPI::sum(table.total_length, MPI_COMM_WORLD);
  const double unmatched =
    Utilities::MPI::sum(table.unmatched_length, MPI_COMM_WORLD);
  unsigned int n_periodic_gb = 0;
  double       owned_length  = 0; // each pair once: on the owner of side 0
  for (const auto &p : table.pairs)
    {
      n_periodic_gb += p.across_periodic_boundary;
      if (p.cell[0]->is_locally_owned())
        owned_length += p.length;
    }
  owned_length = Utilities::MPI::sum(owned_length, MPI_COMM_WORLD);
  const unsigned int n_pairs =
    Utilities::MPI::sum<unsigned int>(table.pairs.size(), MPI_COMM_WORLD);
  if (root)
    {
      out << std::setprecision(4);
      out << "grains " << tess.n_grains << ", pieces " << tess.pieces.size()
          << ", coarse cells " << mesh.cells.size() << ", active cells "
          << tria->n_global_active_cells() << "\n"
          << "grain size: requested " << 1e6 * tess.requested_grain_size
          << " um, measured (sqrt mean area) " << 1e6 * tess.measured_grain_size
          << " um, mean linear intercept " << 1e6 * tess.mean_intercept_length
          << " um\n"
          << "regularization: " << tess.n_extra_lloyd_iterations
          << " extra Lloyd iterations, " << tess.n_collapsed_edges
          << " edges collapsed, " << tess.n_snapped_vertices
          << " vertices moved onto x = 0, " << tess.n_vanished_pieces
          << " pieces vanished, " << tess.n_spoke_vertices
          << " spoke corners; shortest grain edge " << 1e6 * tess.shortest_edge
          << " um\n"
          << "coarse Q_shape min " << mesh.quality.min << " mean "
          << mesh.quality.mean << ", min corner sine "
          << mesh.quality.min_corner_sine << ", edges "
          << 1e6 * mesh.quality.min_edge << " .. "
          << 1e6 * mesh.quality.max_edge << " um, P/4 mean "
          << 1e6 * mesh.quality.mean_h << " max " << 1e6 * mesh.quality.max_h
          << " um\n"
          << "refined Q_shape min " << fine.min << " mean " << fine.mean
          << ", min corner sine " << fine.min_corner_sine << ", edges "
          << 1e6 * fine.min_edge << " .. " << 1e6 * fine.max_edge
          << " um, P/4 mean " << 1e6 * fine.mean_h << " max "
          << 1e6 * fine.max_h << " um\n"
          << "grain-boundary pairs " << n_pairs << " summed over ranks ("
          << n_periodic_gb << " across x = 0/L on rank 0), coarse "
          << table.n_coarse_pairs << "; paired length " << 1e6 * gb_length
          << " um summed over ranks, " << 1e6 * owned_length
          << " um counting each pair on the owner of side 0, polygons "
          << 1e6 * tess.grain_boundary_length << " um; unmatched "
          << 1e6 * unmatched << " um\n"
          << "periodic faces " << periodic.size() << ", welded (same grain) "
          << welded.size() << std::endl;
    }
  // The two figures of the time step: the smallest transit time over that
  // of a cell of the nominal size h (the acoustic speed is the same in every
  // grain, so it is the shortest vertex distance over h), and the cell count
  // over L H / h².
  double   shortest = std::numeric_limits<double>::max();
  Point<2> where;
  for (const auto &cell : tria->active_cell_iterators())
    if (cell->is_locally_owned() &&
        cell->minimum_vertex_distance() < shortest)
      {
        shortest = cell->minimum_vertex_distance();
        where    = cell->center();
      }
  if (arg["verbose"] == "1")
    {
      out << "shortest vertex distance " << 1e6 * shortest
          << " um in the cell at (" << 1e6 * where[0] << ", "
          << 1e6 * where[1] << ") um, in the piece" << std::endl;
      for (const auto &piece : tess.pieces)
        {
          bool inside = true;
          for (unsigned int i = 0; i < piece.polygon.size(); ++i)
            {
              const auto a = piece.polygon[i],
                         b = piece.polygon[(i + 1) % piece.polygon.size()];
              inside = inside && ((b[0] - a[0]) * (where[1] - a[1]) -
                                    (b[1] - a[1]) * (where[0] - a[0]) >=
                                  0);
            }
          if (inside)
            for (const auto &p : piece.polygon)
              out << "  (" << 1e6 * p[0] << ", " << 1e6 * p[1] << ")\n";
        }
    }
  shortest               = Utilities::MPI::min(shortest, MPI_COMM_WORLD);
  const double h_nominal = 1e-6 * prm.element_size_um;
  if (root)
    out << "transit-time ratio (shortest vertex distance / h) "
        << shortest / h_nominal << ", cell-count ratio (cells h^2 / (L H)) "
        << tria->n_global_active_cells() * h_nominal * h_nominal / (L * H)
        << std::endl;

  if (!arg["vtu"].empty())
    {
      Vector<float> grain(tria->n_active_cells()),
        quality(tria->n_active_cells());
      for (const auto &cell : tria->active_cell_iterators())
        if (cell->is_locally_owned())
          {
            auto coarse = Triangulation<2>::cell_iterator(cell);
            while (coarse->level() > 0)
              coarse = coarse->parent();
            grain[cell->active_cell_index()] =
              mesh.grain_of_cell[coarse->index()];
            quality[cell->active_cell_index()] =
              shape_quality(
                std::vector<std::array<Point<2>, 4>>{{{cell->vertex(0),
                                                       cell->vertex(1),
                                                       cell->vertex(2),
                                                       cell->vertex(3)}}})
                .min;
          }
      DataOut<2> data_out;
      data_out.attach_triangulation(*tria);
      data_out.add_data_vector(grain, "grain");
      data_out.add_data_vector(quality, "Q_shape");
      data_out.build_patches();
      DataOutBase::VtkFlags flags;
      flags.compression_level = DataOutBase::VtkFlags::no_compression;
      data_out.set_flags(flags);
      std::ofstream file(arg["vtu"]);
      data_out.write_vtu(file);
      stage("VTU written to " + arg["vtu"]);
    }
  return 0;
}
