// The plate-stack mesh (Geometry::make_stack_mesh) with grading:
// references are the requested geometry itself. Checked: the y steps of each
// layer sum to its thickness to round-off; the finest steps (at the specimen
// surfaces) are within 10 % of h0 (the rescaling to an exact sum changes them
// by less than one step over the layer); neighbouring steps grow by at most the
// grading ratio (+1e-12); no step exceeds h_max; every cell's body matches its
// y position; the mesh is H* high and L wide; every cell on x = 0 has a
// periodic neighbour on x = L.
// Separate bodies (both interfaces contact, gap g, rough target top and
// specimen bottom, one refinement): references are again the request. No
// node is shared between bodies; each surface id has L/h faces; the flat
// flyer bottom is g above the flat specimen top; every target-top and
// specimen-bottom node, also those made by refinement, lies on its profile
// (SurfaceProfile::value of the same request, to 1e-12 of h), with the
// specimen lifted so that the surfaces touch without overlap (the smallest
// gap over the specimen's nodes is the 1e-4 h clearance, up to the chords of
// the target between its nodes: within 1e-2 h); without a flyer the
// specimen's top is the stack's top boundary.
#include <deal.II/distributed/tria.h>

#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/roughness.h>
#include <grainshear/geometry/stack.h>

#include <map>
#include <set>

#include "tests.h"

using namespace GrainShear::Geometry;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  GrainShearTests::initlog(6);

  const double h0 = 0.5e-6, r = 1.2, h_max = 2e-6;
  for (const auto &[length, start, end] : {std::make_tuple(40e-6, true, true),
                                           std::make_tuple(10e-6, false, true),
                                           std::make_tuple(10e-6, true, false)})
    {
      const auto steps = graded_steps(length, h0, r, h_max, start, end);
      double     sum = 0, grow = 0, biggest = 0;
      for (unsigned int i = 0; i < steps.size(); ++i)
        {
          sum += steps[i];
          biggest = std::max(biggest, steps[i]);
          if (i > 0)
            grow = std::max(grow,
                            std::max(steps[i] / steps[i - 1],
                                     steps[i - 1] / steps[i]));
        }
      const double finest = start ? steps.front() : steps.back();
      dealii::deallog << "layer " << 1e6 * length << " um (fine at start "
                      << start << ", end " << end << "): " << steps.size()
                      << " steps, sum exact "
                      << (std::abs(sum - length) < 1e-12 * length)
                      << ", finest within 10 % of h0 "
                      << (std::abs(finest / h0 - 1) < 0.1)
                      << ", growth <= ratio " << (grow <= r * (1 + 1e-12))
                      << ", max <= h_max " << (biggest <= h_max * (1 + 1e-12))
                      << std::endl;
    }

  StackParameters stack;
  stack.width_um            = 4;
  stack.specimen_height_um  = 40;
  stack.anvil_height_um     = 10;
  stack.element_size_um     = 0.5;
  stack.grading_ratio       = 1.2;
  stack.max_element_size_um = 2;
  dealii::parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  make_stack_mesh(tria, stack);
  bool   bodies_right = true, periodic = true;
  double y_max = 0, x_max = 0;
  for (const auto &cell : tria.active_cell_iterators())
    {
      const double y = cell->center()[1];
      const auto   expected =
        y < 10e-6 ? Body::target : (y < 50e-6 ? Body::specimen : Body::flyer);
      bodies_right = bodies_right && cell->material_id() == expected;
      for (const unsigned int v : cell->vertex_indices())
        {
          y_max = std::max(y_max, cell->vertex(v)[1]);
          x_max = std::max(x_max, cell->vertex(v)[0]);
        }
      for (const unsigned int f : cell->face_indices())
        if (cell->at_boundary(f) &&
            cell->face(f)->boundary_id() == BoundaryId::left)
          periodic = periodic && cell->has_periodic_neighbor(f) &&
                     std::abs(cell->periodic_neighbor(f)->center()[0] -
                              (4e-6 - cell->center()[0])) < 1e-12;
    }
  dealii::deallog << "cells: " << tria.n_global_active_cells()
                  << ", bodies by y: " << bodies_right
                  << ", height H* = 60 um: "
                  << (std::abs(y_max - 60e-6) < 1e-15)
                  << ", width L = 4 um: " << (std::abs(x_max - 4e-6) < 1e-15)
                  << ", periodic in x: " << periodic << std::endl;

  // Separate bodies with rough contact surfaces.
  StackParameters contact;
  contact.width_um           = 20;
  contact.specimen_height_um = 20;
  contact.anvil_height_um    = 10;
  contact.element_size_um    = 1;
  contact.global_refinements = 1;
  contact.target_interface   = "contact";
  contact.flyer_interface    = "contact";
  contact.gap_um             = 0.5;
  std::array<RoughnessParameters, 4> rough;
  for (const unsigned int s : {0u, 1u})
    {
      rough[s].model             = "generated";
      rough[s].peak_spacing_um   = 10;
      rough[s].peak_to_valley_um = 0.6;
      rough[s].ra_um             = 0.1;
      rough[s].rms_um            = 0.12;
      rough[s].seed              = 1 + s;
    }
  dealii::parallel::distributed::Triangulation<2> sliced(MPI_COMM_WORLD);
  const StackMesh mesh =
    make_stack_mesh(sliced, contact, PolycrystalParameters(), rough);
  for (const auto &line : mesh.report)
    dealii::deallog << line << std::endl;
  const double h = 0.5e-6, L = 20e-6, H1 = 10e-6;
  const SurfaceProfile target_profile   = make_profile(rough[0], L);
  const SurfaceProfile specimen_profile = make_profile(rough[1], L);
  std::map<std::pair<long, long>, std::set<unsigned int>> bodies_at;
  std::map<unsigned int, unsigned int>                    faces_of;
  double target_off = 0, specimen_off = 0, lift = 0;
  double min_gap = 1, flyer_bottom = 1, specimen_top = 0;
  bool   lift_set = false;
  for (const auto &cell : sliced.active_cell_iterators())
    {
      for (const unsigned int v : cell->vertex_indices())
        bodies_at[{std::lround(cell->vertex(v)[0] / 1e-12),
                   std::lround(cell->vertex(v)[1] / 1e-12)}]
          .insert(cell->material_id());
      for (const unsigned int f : cell->face_indices())
        if (cell->at_boundary(f))
          {
            const auto id = cell->face(f)->boundary_id();
            ++faces_of[id];
            for (const unsigned int v : {0u, 1u})
              {
                const auto p = cell->face(f)->vertex(v);
                if (id == BoundaryId::target_top)
                  target_off = std::max(
                    target_off,
                    std::abs(p[1] - H1 - target_profile.value(p[0])));
                if (id == BoundaryId::specimen_bottom)
                  {
                    // The lift is the offset of the first node; every other
                    // node must have the same one.
                    const double off = p[1] - H1 - specimen_profile.value(p[0]);
                    if (!lift_set)
                      lift = off, lift_set = true;
                    specimen_off = std::max(specimen_off, std::abs(off - lift));
                    min_gap = std::min(min_gap,
                                       p[1] - H1 - target_profile.value(p[0]));
                  }
                if (id == BoundaryId::specimen_top)
                  specimen_top = std::max(specimen_top, p[1]);
                if (id == BoundaryId::flyer_bottom)
                  flyer_bottom = std::min(flyer_bottom, p[1]);
              }
          }
    }
  unsigned int shared = 0;
  for (const auto &entry : bodies_at)
    shared += entry.second.size() > 1;
  dealii::deallog << "contact stack: cells " << sliced.n_global_active_cells()
                  << ", nodes shared between bodies " << shared
                  << ", faces per surface (target top, specimen bottom, "
                     "specimen top, flyer bottom) "
                  << faces_of[BoundaryId::target_top] << " "
                  << faces_of[BoundaryId::specimen_bottom] << " "
                  << faces_of[BoundaryId::specimen_top] << " "
                  << faces_of[BoundaryId::flyer_bottom]
                  << " (L/h = " << L / h << ")" << std::endl;
  dealii::deallog << "target top on its profile: " << (target_off < 1e-12 * h)
                  << ", specimen bottom on its profile: "
                  << (specimen_off < 1e-12 * h) << ", touching without overlap: "
                  << (min_gap >= 0 && min_gap < 1e-2 * h)
                  << ", flat gap = 0.5 um: "
                  << (std::abs(flyer_bottom - specimen_top - 0.5e-6) < 1e-15)
                  << std::endl;

  // No flyer: the specimen's top is the top boundary.
  StackParameters cell_only = contact;
  cell_only.with_flyer      = false;
  cell_only.gap_um          = 0;
  dealii::parallel::distributed::Triangulation<2> cell_tria(MPI_COMM_WORLD);
  make_stack_mesh(cell_tria, cell_only);
  unsigned int top_faces = 0, flyer_cells = 0;
  for (const auto &cell : cell_tria.active_cell_iterators())
    {
      flyer_cells += cell->material_id() == Body::flyer;
      for (const unsigned int f : cell->face_indices())
        top_faces += cell->at_boundary(f) &&
                     cell->face(f)->boundary_id() == BoundaryId::top &&
                     cell->material_id() == Body::specimen;
    }
  dealii::deallog << "no flyer: flyer cells " << flyer_cells
                  << ", specimen faces on the top boundary " << top_faces
                  << std::endl;
  dealii::deallog << "OK" << std::endl;
}
