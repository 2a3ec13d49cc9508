#ifndef grainshear_geometry_grain_boundaries_h
#define grainshear_geometry_grain_boundaries_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/grid/cell_id.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <cstdint>
#include <vector>

namespace GrainShear
{
  namespace Geometry
  {
    /**
     * One grain-boundary face pair: the part of a grain boundary where an
     * active face of a cell of one grain (side 0) lies against an active face
     * of a cell of another grain (side 1). When both sides are at the same
     * refinement level (uniform refinement of the polycrystal mesh) the two
     * faces coincide and the segment is the whole face on both sides; else
     * the pair is the overlap of a coarser face with one of the finer faces
     * opposite it.
     */
    struct GrainBoundaryFacePair
    {
      /// The two cells, valid until the triangulation changes.
      std::array<dealii::Triangulation<2>::active_cell_iterator, 2> cell;
      /// The same as CellIds, which survive repartitioning and serialization.
      std::array<dealii::CellId, 2> cell_id;
      /// Face numbers of the pair's faces in cell[0], cell[1].
      std::array<unsigned int, 2> face_no;
      /// Grain ids of the two sides (always different).
      std::array<unsigned int, 2> grain;
      /// End points of the shared segment, on side 0 (m). Side 1's are
      /// segment + shift.
      std::array<dealii::Point<2>, 2> segment;
      /// (0, 0), or (±L, 0) for a pair across the periodic boundary.
      dealii::Tensor<1, 2> shift;
      /// Reference unit normal, from side 0 to side 1 (outward from cell[0]).
      dealii::Tensor<1, 2> normal;
      /// Length of the segment (m).
      double length;
      /// Where the segment lies on each face: the face point
      /// (1 - s) v0 + s v1 of face(face_no[i]) of cell[i], with v0, v1 its
      /// vertices 0 and 1, for s = face_range[i][0] at segment[0] and
      /// face_range[i][1] at segment[1]. {0, 1} and {0, 1} for matching faces
      /// of the same orientation, as the polycrystal mesh makes them.
      std::array<std::array<double, 2>, 2> face_range;
      /// The faces are on x = 0 and x = L.
      bool across_periodic_boundary;
      /// Partition-independent facet number (the index of the coarse face
      /// pair times 2^21 plus the start of the segment on the coarse face in
      /// units of 2^-20 of it): a key for the per-facet Weibull strength of
      /// materials/facet_strength.h. Unique up to 20 refinement levels.
      std::uint64_t facet_id;
    };

    /// Index of the coarse (level-0) ancestor of @p cell, for the tables kept
    /// per coarse cell (grain ids, coarse face slots); any cell iterator.
    template <typename CellIterator>
    unsigned int
    coarse_cell_index(CellIterator cell)
    {
      while (cell->level() > 0)
        cell = cell->parent();
      return cell->index();
    }

    /// A face of a coarse cell: cell index, face number, end points, centre.
    struct CoarseFace
    {
      unsigned int     cell, face;
      dealii::Point<2> v0, v1, center;
    };

    /// Two coarse faces on one grain boundary; side 0 is the face of the
    /// coarse cell first in the numbering (by default the lower coarse cell
    /// index; match_coarse_grain_boundary_faces()); side 1 lies at side 0 +
    /// shift.
    struct CoarseGrainBoundaryPair
    {
      std::array<CoarseFace, 2> side;
      dealii::Tensor<1, 2>      shift;
      bool                      periodic; ///< across x = 0/L
    };

    /**
     * Step 1 of find_grain_boundary_face_pairs(), the numbering every facet
     * id starts from: the coarse faces with grain_boundary_id matched by
     * their centres, and those on x = 0 with those on x = L of a different
     * grain (@p n_welded counts the same-grain ones). The coarse mesh is on
     * every rank, so the result is the same everywhere. The pairs are
     * numbered, and side 0 is chosen, in the order of @p numbering (per
     * coarse cell; empty: the coarse cell index): StackMesh::
     * coarse_cell_numbering keeps the facet ids of a stack independent of
     * the order its coarse cells are given to p4est in.
     */
    std::vector<CoarseGrainBoundaryPair>
    match_coarse_grain_boundary_faces(
      const dealii::Triangulation<2>  &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell,
      unsigned int                    &n_welded,
      const std::vector<unsigned int> &numbering = {});

    /// Unit normal of a coarse pair's faces, from side 0 to side 1 (outward
    /// from side 0's cell), in the reference configuration.
    dealii::Tensor<1, 2>
    reference_normal(const dealii::Triangulation<2>  &tria,
                     const CoarseGrainBoundaryPair &pair);

    /// The pairs, and what the search saw.
    struct GrainBoundaryTable
    {
      /// Pairs ordered by facet_id. On a distributed triangulation, the
      /// pairs with at least one locally owned side.
      std::vector<GrainBoundaryFacePair> pairs;
      /// Grain-boundary face pairs of the coarse mesh, including those
      /// across x = 0/L between different grains.
      unsigned int n_coarse_pairs = 0;
      /// Coarse faces on x = 0/L that face a face of the same grain (welded
      /// by periodicity constraints, not grain boundaries).
      unsigned int n_welded_periodic_faces = 0;
      /// Locally owned grain-boundary face length without an available
      /// partner (m): 0 in serial; on a distributed mesh, the partner cells
      /// that are neither owned nor ghosts.
      double unmatched_length = 0;
      /// Sum of the pairs' lengths (m).
      double total_length = 0;
    };

    /**
     * Find every grain-boundary face pair of @p tria, a Triangulation<2> (or
     * parallel::distributed::Triangulation<2>) created from a
     * PolycrystalMesh (polycrystal.h), possibly refined, with the grain id
     * of each coarse cell in @p grain_of_coarse_cell. Geometric: the coarse
     * faces with boundary id grain_boundary_id are matched by their centres,
     * and those on x = 0 (BoundaryId::left) with those on x = L
     * (BoundaryId::right) shifted by L (the width is read from the mesh);
     * periodic matches between different grains are grain boundaries, the
     * others are not. Then each active face is traced back to its coarse
     * face and the active faces of the two sides are paired by overlap along
     * it. Each geometric grain-boundary segment appears exactly once. Throws
     * if a coarse grain-boundary face has no partner.
     *
     * Serial: all cells. Distributed (not tested yet): the coarse mesh is on
     * every rank, so the coarse matching is the same everywhere; the active
     * faces are taken from locally owned and ghost cells, and a pair is kept
     * if one side is locally owned (a pair with both sides owned by different
     * ranks is then on both; the solver decides which one computes it, e.g.
     * the owner of side 0). Partner cells that are not ghosts show up in
     * unmatched_length. To make them ghosts either glue the coarse
     * grain-boundary faces with Triangulation::add_periodicity (the face pairs
     * have the same orientation, so the deal.II 9.4 bug with reversed 2-D
     * faces does not apply; never build DoF constraints for them), or
     * exchange the records of the owned faces keyed by their centres
     * (Utilities::MPI::some_to_some) and add the partner DoFs to the ghost
     * set.
     */
    GrainBoundaryTable
    find_grain_boundary_face_pairs(
      const dealii::Triangulation<2>  &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell,
      const std::vector<unsigned int> &numbering = {});

    /**
     * The coarse grain-boundary face pairs (not those across x = 0/L, which
     * GridTools::collect_periodic_faces gives) as periodic face pairs of the
     * coarse cells with the same orientation and zero offset, for gluing the
     * grains in p4est: tria.add_periodicity(these + the pairs on x = 0/L)
     * before refining makes the partner cells across every grain boundary
     * neighbours (has_periodic_neighbor(), ghosts on other ranks) and keeps
     * p4est's 2:1 balance across grain boundaries. Only connectivity: never
     * build DoF constraints for these pairs (that would weld the grains).
     * The same on every rank (coarse mesh only). Throws if a pair has reversed
     * orientation (the polycrystal mesh never makes one).
     */
    std::vector<dealii::GridTools::PeriodicFacePair<
      dealii::Triangulation<2>::cell_iterator>>
    grain_boundary_glue_pairs(
      const dealii::Triangulation<2>  &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell);

    /**
     * The periodic face pairs (from GridTools::collect_periodic_faces on
     * BoundaryId::left/right, on the coarse level) whose two cells belong to
     * the same grain: only these may be welded by periodicity constraints
     * (DoFTools::make_periodicity_constraints); the others are grain
     * boundaries. All of them may be given to add_periodicity, which only
     * makes the partners neighbours (ghosts) without constraining anything.
     */
    template <typename CellIterator>
    std::vector<dealii::GridTools::PeriodicFacePair<CellIterator>>
    same_grain_periodic_pairs(
      const std::vector<dealii::GridTools::PeriodicFacePair<CellIterator>>
                                      &pairs,
      const std::vector<unsigned int> &grain_of_coarse_cell)
    {
      std::vector<dealii::GridTools::PeriodicFacePair<CellIterator>> same;
      for (const auto &pair : pairs)
        {
          Assert(pair.cell[0]->level() == 0 && pair.cell[1]->level() == 0,
                 dealii::ExcMessage("Expects coarse-level face pairs."));
          if (grain_of_coarse_cell[pair.cell[0]->index()] ==
              grain_of_coarse_cell[pair.cell[1]->index()])
            same.push_back(pair);
        }
      return same;
    }
  } // namespace Geometry
} // namespace GrainShear

#endif
