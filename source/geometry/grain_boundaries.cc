#include <deal.II/base/exceptions.h>

#include <grainshear/geometry/grain_boundaries.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    namespace
    {
      /// Coarse faces binned by their centres, for matching to a tolerance.
      class CenterIndex
      {
      public:
        explicit CenterIndex(const double tolerance)
          : tol(tolerance)
        {}

        void
        add(const Point<2> &c, const unsigned int index)
        {
          bins[bin(c)].push_back({c, index});
        }

        /// Indices of the entries within the tolerance of @p c.
        std::vector<unsigned int>
        find(const Point<2> &c) const
        {
          std::vector<unsigned int> found;
          const auto                b = bin(c);
          for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy)
              {
                const auto it = bins.find({b.first + dx, b.second + dy});
                if (it != bins.end())
                  for (const auto &[p, i] : it->second)
                    if (p.distance(c) <= tol)
                      found.push_back(i);
              }
          return found;
        }

      private:
        std::pair<long, long>
        bin(const Point<2> &c) const
        {
          return {std::lround(std::floor(c[0] / (4 * tol))),
                  std::lround(std::floor(c[1] / (4 * tol)))};
        }

        const double tol;
        std::map<std::pair<long, long>,
                 std::vector<std::pair<Point<2>, unsigned int>>>
          bins;
      };

      /// Parameter of x along the segment v0 -> v1.
      double
      parameter(const Point<2> &x, const Point<2> &v0, const Point<2> &v1)
      {
        const Tensor<1, 2> t = v1 - v0;
        return (x - v0) * t / (t * t);
      }

      struct ActiveFace
      {
        Triangulation<2>::active_cell_iterator cell;
        unsigned int                           face;
        double t0, t1; // on side 0's coarse face
        double covered = 0;
      };

      using CoarsePair = CoarseGrainBoundaryPair;

      /**
       * Step 1 of find_grain_boundary_face_pairs(): the coarse faces on
       * grain boundaries matched by their centres, and those on x = 0 with
       * those on x = L between different grains; side 0 is the face of the
       * lower coarse cell index. Same result on every rank.
       */
      std::vector<CoarsePair>
      match_coarse_faces(const Triangulation<2>          &tria,
                         const std::vector<unsigned int> &grain_of_coarse_cell,
                         unsigned int                    &n_welded,
                         const std::vector<unsigned int> &numbering)
      {
        AssertThrow(numbering.empty() || numbering.size() == tria.n_cells(0),
                    ExcMessage("Grain-boundary pair numbering: " +
                               std::to_string(numbering.size()) +
                               " entries for " +
                               std::to_string(tria.n_cells(0)) +
                               " coarse cells."));
        // The pairs are numbered (and side 0 chosen) in the order of the
        // cells' numbering, not of their index, so that the facet ids (and
        // the strengths drawn from them) do not depend on how the cells are
        // ordered in the triangulation.
        const auto key = [&](const unsigned int cell) {
          return numbering.empty() ? cell : numbering[cell];
        };
        n_welded = 0;
        std::vector<CoarseFace> gb, left, right;
        double                  shortest = std::numeric_limits<double>::max();
        double                  x_left   = std::numeric_limits<double>::max();
        double                  x_right  = -std::numeric_limits<double>::max();
        for (const auto &cell : tria.cell_iterators_on_level(0))
          for (const unsigned int f : cell->face_indices())
            if (cell->at_boundary(f))
              {
                const auto       face = cell->face(f);
                const CoarseFace cf{static_cast<unsigned int>(cell->index()),
                                    f,
                                    face->vertex(0),
                                    face->vertex(1),
                                    face->center()};
                const auto       id = face->boundary_id();
                if (id == grain_boundary_id)
                  gb.push_back(cf);
                else if (id == BoundaryId::left)
                  {
                    left.push_back(cf);
                    x_left = std::min(x_left, cf.center[0]);
                  }
                else if (id == BoundaryId::right)
                  {
                    right.push_back(cf);
                    x_right = std::max(x_right, cf.center[0]);
                  }
                else
                  continue;
                shortest = std::min(shortest, cf.v0.distance(cf.v1));
              }
        const double tol = 1e-6 * shortest;
        if (!numbering.empty())
          for (auto *list : {&gb, &left})
            std::sort(list->begin(),
                      list->end(),
                      [&](const CoarseFace &a, const CoarseFace &b) {
                        return key(a.cell) < key(b.cell) ||
                               (a.cell == b.cell && a.face < b.face);
                      });

        std::vector<CoarsePair> coarse_pairs;
        const auto              add_pair = [&](const CoarseFace   &a,
                                  const CoarseFace   &b,
                                  const Tensor<1, 2> &shift_a_to_b,
                                  const bool          periodic) {
          // side 0: the face of the cell first in the numbering, so the
          // choice does not depend on the search order
          const bool a_first = key(a.cell) < key(b.cell) ||
                               (a.cell == b.cell && a.face < b.face);
          const CoarseFace  &s0 = a_first ? a : b, &s1 = a_first ? b : a;
          const Tensor<1, 2> shift = a_first ? shift_a_to_b : -shift_a_to_b;
          const bool same_ends = (s0.v0.distance(s1.v0 - shift) <= tol &&
                                  s0.v1.distance(s1.v1 - shift) <= tol) ||
                                 (s0.v0.distance(s1.v1 - shift) <= tol &&
                                  s0.v1.distance(s1.v0 - shift) <= tol);
          AssertThrow(same_ends,
                      ExcMessage("Grain-boundary faces with the same centre "
                                              "but different end points: the polycrystal "
                                              "mesh is not conforming across grains."));
          coarse_pairs.push_back({{{s0, s1}}, shift, periodic});
        };

        {
          CenterIndex index(tol);
          for (unsigned int i = 0; i < gb.size(); ++i)
            index.add(gb[i].center, i);
          std::vector<bool> done(gb.size(), false);
          for (unsigned int i = 0; i < gb.size(); ++i)
            {
              if (done[i])
                continue;
              std::vector<unsigned int> partner;
              for (const unsigned int j : index.find(gb[i].center))
                if (j != i)
                  partner.push_back(j);
              AssertThrow(partner.size() == 1,
                          ExcMessage("A coarse grain-boundary face at (" +
                                     std::to_string(gb[i].center[0]) + ", " +
                                     std::to_string(gb[i].center[1]) +
                                     ") m has " +
                                     std::to_string(partner.size()) +
                                     " partner faces instead of 1."));
              done[i] = done[partner[0]] = true;
              AssertThrow(grain_of_coarse_cell[gb[i].cell] !=
                            grain_of_coarse_cell[gb[partner[0]].cell],
                          ExcMessage("A grain-boundary face lies between two "
                                     "cells of the same grain."));
              add_pair(gb[i], gb[partner[0]], Tensor<1, 2>(), false);
            }
        }
        if (!left.empty() || !right.empty())
          {
            AssertThrow(left.size() == right.size(),
                        ExcMessage(
                          "Polycrystal mesh: " + std::to_string(left.size()) +
                          " faces on x = 0 but " +
                          std::to_string(right.size()) + " on x = L."));
            Tensor<1, 2> shift;
            shift[0] = x_right - x_left;
            CenterIndex index(tol);
            for (unsigned int i = 0; i < right.size(); ++i)
              index.add(right[i].center, i);
            for (const CoarseFace &l : left)
              {
                const auto found = index.find(l.center + shift);
                AssertThrow(found.size() == 1,
                            ExcMessage("A face on x = 0 at y = " +
                                       std::to_string(l.center[1]) +
                                       " m has no partner on x = L."));
                const CoarseFace &r = right[found[0]];
                if (grain_of_coarse_cell[l.cell] ==
                    grain_of_coarse_cell[r.cell])
                  ++n_welded;
                else
                  add_pair(l, r, shift, true);
              }
          }
        return coarse_pairs;
      }
    } // namespace

    Tensor<1, 2>
    reference_normal(const Triangulation<2>        &tria,
                     const CoarseGrainBoundaryPair &pair)
    {
      const Tensor<1, 2> t = pair.side[0].v1 - pair.side[0].v0;
      Tensor<1, 2>       normal;
      normal[0]        = t[1] / t.norm();
      normal[1]        = -t[0] / t.norm();
      const auto cell0 =
        Triangulation<2>::cell_iterator(&tria, 0, pair.side[0].cell);
      if ((pair.side[0].center - cell0->center()) * normal < 0)
        normal = -normal;
      return normal;
    }

    std::vector<CoarseGrainBoundaryPair>
    match_coarse_grain_boundary_faces(
      const Triangulation<2>          &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell,
      unsigned int                    &n_welded,
      const std::vector<unsigned int> &numbering)
    {
      return match_coarse_faces(tria, grain_of_coarse_cell, n_welded, numbering);
    }

    GrainBoundaryTable
    find_grain_boundary_face_pairs(
      const Triangulation<2>          &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell,
      const std::vector<unsigned int> &numbering)
    {
      AssertThrow(grain_of_coarse_cell.size() == tria.n_cells(0),
                  ExcMessage("find_grain_boundary_face_pairs: " +
                             std::to_string(grain_of_coarse_cell.size()) +
                             " grain ids for " +
                             std::to_string(tria.n_cells(0)) +
                             " coarse cells."));
      GrainBoundaryTable table;

      // 1. Coarse faces on grain boundaries and on x = 0 / x = L.
      const std::vector<CoarsePair> coarse_pairs =
        match_coarse_faces(tria,
                           grain_of_coarse_cell,
                           table.n_welded_periodic_faces,
                           numbering);
      table.n_coarse_pairs = coarse_pairs.size();

      // 2. Active faces, traced back to their coarse face.
      std::vector<int> slot(4 * tria.n_cells(0), -1);
      for (unsigned int p = 0; p < coarse_pairs.size(); ++p)
        for (unsigned int s = 0; s < 2; ++s)
          slot[4 * coarse_pairs[p].side[s].cell +
               coarse_pairs[p].side[s].face] = 2 * p + s;
      std::vector<std::array<std::vector<ActiveFace>, 2>> active(
        coarse_pairs.size());
      for (const auto &cell : tria.active_cell_iterators())
        {
          if (cell->is_artificial())
            continue;
          for (const unsigned int f : cell->face_indices())
            {
              if (!cell->at_boundary(f))
                continue;
              const auto id = cell->face(f)->boundary_id();
              if (id != grain_boundary_id && id != BoundaryId::left &&
                  id != BoundaryId::right)
                continue;
              // Isotropic refinement: the boundary face f of a child lies in
              // face f of its parent.
              const int s = slot[4 * coarse_cell_index(cell) + f];
              if (s < 0)
                continue;
              const CoarsePair  &cp = coarse_pairs[s / 2];
              const Tensor<1, 2> back =
                (s % 2 == 1) ? cp.shift : Tensor<1, 2>();
              double t0 = parameter(cell->face(f)->vertex(0) - back,
                                    cp.side[0].v0,
                                    cp.side[0].v1);
              double t1 = parameter(cell->face(f)->vertex(1) - back,
                                    cp.side[0].v0,
                                    cp.side[0].v1);
              if (t1 < t0)
                std::swap(t0, t1);
              active[s / 2][s % 2].push_back({cell, f, t0, t1});
            }
        }

      // 3. Overlaps along each coarse pair.
      const double eps = 1e-9;
      for (unsigned int p = 0; p < coarse_pairs.size(); ++p)
        {
          const CoarsePair &cp = coarse_pairs[p];
          auto             &A = active[p][0], &B = active[p][1];
          for (auto *list : {&A, &B})
            std::sort(list->begin(),
                      list->end(),
                      [](const ActiveFace &a, const ActiveFace &b) {
                        return a.t0 < b.t0;
                      });
          const double coarse_length = cp.side[0].v0.distance(cp.side[0].v1);
          const Tensor<1, 2> normal = reference_normal(tria, cp);
          for (unsigned int i = 0, j = 0; i < A.size() && j < B.size();)
            {
              const double lo = std::max(A[i].t0, B[j].t0);
              const double hi = std::min(A[i].t1, B[j].t1);
              if (hi - lo > eps)
                {
                  GrainBoundaryFacePair pair;
                  const ActiveFace     *sides[2] = {&A[i], &B[j]};
                  for (unsigned int s = 0; s < 2; ++s)
                    {
                      pair.cell[s]    = sides[s]->cell;
                      pair.cell_id[s] = sides[s]->cell->id();
                      pair.face_no[s] = sides[s]->face;
                      pair.grain[s]   = grain_of_coarse_cell[cp.side[s].cell];
                    }
                  const Tensor<1, 2> t = cp.side[0].v1 - cp.side[0].v0;
                  pair.segment         = {
                            {cp.side[0].v0 + lo * t, cp.side[0].v0 + hi * t}};
                  pair.shift  = cp.shift;
                  pair.normal = normal;
                  pair.length = (hi - lo) * coarse_length;
                  for (unsigned int s = 0; s < 2; ++s)
                    {
                      const auto face = sides[s]->cell->face(sides[s]->face);
                      const Tensor<1, 2> shift =
                        s == 1 ? cp.shift : Tensor<1, 2>();
                      for (unsigned int e = 0; e < 2; ++e)
                        pair.face_range[s][e] =
                          parameter(pair.segment[e] + shift,
                                    face->vertex(0),
                                    face->vertex(1));
                    }
                  pair.across_periodic_boundary = cp.periodic;
                  pair.facet_id =
                    (static_cast<std::uint64_t>(p) << 21) +
                    static_cast<std::uint64_t>(std::llround(lo * (1 << 20)));
                  A[i].covered += hi - lo;
                  B[j].covered += hi - lo;
                  if (pair.cell[0]->is_locally_owned() ||
                      pair.cell[1]->is_locally_owned())
                    {
                      table.total_length += pair.length;
                      table.pairs.push_back(pair);
                    }
                }
              if (A[i].t1 < B[j].t1 - eps)
                ++i;
              else if (B[j].t1 < A[i].t1 - eps)
                ++j;
              else
                {
                  ++i;
                  ++j;
                }
            }
          for (const auto *list : {&A, &B})
            for (const ActiveFace &a : *list)
              if (a.cell->is_locally_owned())
                table.unmatched_length +=
                  std::max(0., a.t1 - a.t0 - a.covered) * coarse_length;
        }
      return table;
    }

    std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>>
    grain_boundary_glue_pairs(
      const Triangulation<2>          &tria,
      const std::vector<unsigned int> &grain_of_coarse_cell)
    {
      unsigned int n_welded;
      std::vector<GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator>>
        pairs;
      for (const CoarsePair &cp :
           match_coarse_faces(tria, grain_of_coarse_cell, n_welded, {}))
        {
          if (cp.periodic)
            continue; // already among the pairs of collect_periodic_faces
          GridTools::PeriodicFacePair<Triangulation<2>::cell_iterator> pair;
          for (unsigned int s = 0; s < 2; ++s)
            {
              pair.cell[s] =
                Triangulation<2>::cell_iterator(&tria, 0, cp.side[s].cell);
              pair.face_idx[s] = cp.side[s].face;
            }
          // Same orientation (the mesh makes every matching pair so; checked
          // here): bit 0 set, no flip, no rotation.
          AssertThrow(cp.side[0].v0.distance(cp.side[1].v0) <
                        1e-6 * cp.side[0].v0.distance(cp.side[0].v1),
                      ExcMessage("A grain-boundary face pair has reversed "
                                 "orientation; it cannot be glued with "
                                 "deal.II 9.4's add_periodicity in 2-D."));
          pair.orientation[0] = true;
          pairs.push_back(pair);
        }
      return pairs;
    }
  } // namespace Geometry
} // namespace GrainShear
