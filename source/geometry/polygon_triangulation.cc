#include <deal.II/base/exceptions.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <grainshear/geometry/polygon_triangulation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    namespace
    {
      using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
      using VertexBase =
        CGAL::Triangulation_vertex_base_with_info_2<unsigned int, Kernel>;
      using FaceBase = CGAL::Triangulation_face_base_with_info_2<
        bool,
        Kernel,
        CGAL::Constrained_triangulation_face_base_2<Kernel>>;
      using CDT = CGAL::Constrained_Delaunay_triangulation_2<
        Kernel,
        CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>>;

      double
      cross(const Tensor<1, 2> &a, const Tensor<1, 2> &b)
      {
        return a[0] * b[1] - a[1] * b[0];
      }

      /// How far @p p is inside the convex polygon @p b beyond the margin
      /// of each side, min over sides of (distance to the side's line −
      /// margin), and the inward unit normal of the side where that is
      /// smallest. A side's margin grows with its length: an interior point
      /// close to a long side would make a flat triangle on it.
      std::pair<double, Tensor<1, 2>>
      slack(const std::vector<Point<2>> &b,
            const std::vector<double>   &margin,
            const Point<2>              &p)
      {
        double       best = std::numeric_limits<double>::max();
        Tensor<1, 2> normal;
        for (unsigned int i = 0; i < b.size(); ++i)
          {
            const Tensor<1, 2> e = b[(i + 1) % b.size()] - b[i];
            const double       l = e.norm();
            if (l == 0)
              continue;
            const Tensor<1, 2> n({-e[1] / l, e[0] / l});
            const double       d = n * (p - b[i]) - margin[i];
            if (d < best)
              {
                best   = d;
                normal = n;
              }
          }
        return {best, normal};
      }

      /// The constrained Delaunay triangulation of the boundary loop and the
      /// interior points, its faces inside the loop flagged (info = true):
      /// the faces reached from the infinite faces without crossing a
      /// constraint are outside. Exactly collinear or slightly concave
      /// boundary points (round-off of the split points) only make
      /// outside slivers, which the flag removes.
      void
      build(CDT &cdt, const std::vector<Point<2>> &points, const unsigned int nb)
      {
        cdt.clear();
        std::vector<CDT::Vertex_handle> v(points.size());
        for (unsigned int i = 0; i < points.size(); ++i)
          {
            v[i]         = cdt.insert(CDT::Point(points[i][0], points[i][1]));
            v[i]->info() = i;
          }
        for (unsigned int i = 0; i < nb; ++i)
          cdt.insert_constraint(v[i], v[(i + 1) % nb]);
        for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
          f->info() = true;
        std::vector<CDT::Face_handle> front;
        for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
          if (cdt.is_infinite(f))
            {
              f->info() = false;
              front.push_back(f);
            }
        while (!front.empty())
          {
            const CDT::Face_handle f = front.back();
            front.pop_back();
            for (int k = 0; k < 3; ++k)
              {
                const CDT::Face_handle g = f->neighbor(k);
                if (g->info() && !cdt.is_constrained(CDT::Edge(f, k)))
                  {
                    g->info() = false;
                    front.push_back(g);
                  }
              }
          }
      }

      /// The constrained Delaunay triangles of t.points (boundary loop
      /// first, @p nb points) inside the loop, and their smallest angle.
      void
      collect_triangles(PolygonTriangulation &t, const unsigned int nb)
      {
        CDT cdt;
        build(cdt, t.points, nb);
        t.triangles.clear();
        t.min_angle = M_PI;
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end();
             ++f)
          if (f->info())
            {
              const std::array<unsigned int, 3> tri = {
                {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}};
              t.triangles.push_back(tri);
              for (unsigned int k = 0; k < 3; ++k)
                {
                  const Tensor<1, 2> e0 =
                    t.points[tri[(k + 1) % 3]] - t.points[tri[k]];
                  const Tensor<1, 2> e1 =
                    t.points[tri[(k + 2) % 3]] - t.points[tri[k]];
                  t.min_angle =
                    std::min(t.min_angle, std::atan2(cross(e0, e1), e0 * e1));
                }
            }
      }

      /// Score of a triangulation by the quads its triangles split into:
      /// min over quads of the shortest vertex distance (edges and
      /// diagonals; it sets the transit time), scaled down by Q_shape / 0.5
      /// where Q_shape = 16 A / P² is below 0.5.
      double
      quad_score(const PolygonTriangulation &t)
      {
        double score = std::numeric_limits<double>::max();
        for (const auto &tri : t.triangles)
          {
            const Point<2> c =
              (1. / 3.) *
              (t.points[tri[0]] + t.points[tri[1]] + t.points[tri[2]]);
            for (unsigned int k = 0; k < 3; ++k)
              {
                const Point<2> &p = t.points[tri[k]];
                const Point<2>  m_pq = 0.5 * (p + t.points[tri[(k + 1) % 3]]),
                               m_rp = 0.5 * (p + t.points[tri[(k + 2) % 3]]);
                const std::array<Point<2>, 4> q = {{c, m_rp, p, m_pq}};
                double area = 0, perimeter = 0,
                       shortest = std::numeric_limits<double>::max();
                for (unsigned int i = 0; i < 4; ++i)
                  {
                    area += 0.5 * cross(q[i] - q[0], q[(i + 1) % 4] - q[0]);
                    perimeter += q[i].distance(q[(i + 1) % 4]);
                    for (unsigned int j = i + 1; j < 4; ++j)
                      shortest = std::min(shortest, q[i].distance(q[j]));
                  }
                const double quality = 16 * area / (perimeter * perimeter);
                score = std::min(score, shortest * std::min(1., quality / 0.5));
              }
          }
        return score;
      }

      /// Pattern search on the interior points of @p t while its score is
      /// below 0.2 side (the quads of an equilateral triangle score 0.29
      /// side): each point moved in turn by ±step in x and in y, every move
      /// that raises the score kept, the step halved when none does, the
      /// points kept 0.05 side inside. It mends the thin pieces at x = 0/L
      /// and the pieces next to short grain-boundary edges.
      void
      polish(PolygonTriangulation        &t,
             double                      &score,
             const unsigned int           nb,
             const double                 side)
      {
        const std::vector<Point<2>> boundary(t.points.begin(),
                                             t.points.begin() + nb);
        const std::vector<double>   inner(nb, 0.05 * side);
        for (double step = 0.2 * side; score < 0.2 * side && step > 0.01 * side;)
          {
            bool improved = false;
            for (unsigned int p = nb; p < t.points.size(); ++p)
              for (const auto &[dx, dy] : {std::make_pair(1., 0.),
                                           std::make_pair(-1., 0.),
                                           std::make_pair(0., 1.),
                                           std::make_pair(0., -1.)})
                {
                  PolygonTriangulation trial = t;
                  trial.points[p] += Tensor<1, 2>({step * dx, step * dy});
                  if (slack(boundary, inner, trial.points[p]).first < 0)
                    continue;
                  collect_triangles(trial, nb);
                  const double trial_score = quad_score(trial);
                  if (trial_score > score)
                    {
                      t        = std::move(trial);
                      score    = trial_score;
                      improved = true;
                    }
                }
            if (!improved)
              step *= 0.5;
          }
      }
    } // namespace

    std::vector<Point<2>>
    split_segment(const Point<2> &a, const Point<2> &b, const double side)
    {
      const bool forward =
        a[0] < b[0] || (a[0] == b[0] && a[1] <= b[1]);
      const Point<2>    &lo = forward ? a : b, &hi = forward ? b : a;
      const unsigned int n =
        std::max(1l, std::lround(lo.distance(hi) / side));
      std::vector<Point<2>> canonical(n + 1);
      for (unsigned int k = 0; k < n; ++k)
        canonical[k] = lo + (double(k) / n) * (hi - lo);
      canonical[n] = hi;
      if (!forward)
        std::reverse(canonical.begin(), canonical.end());
      canonical.pop_back();
      return canonical;
    }

    namespace
    {
      /// The triangulation with @p n_interior interior points.
      PolygonTriangulation
      triangulate_with(const std::vector<Point<2>> &boundary,
                       const double                 side,
                       const unsigned int           n_interior)
    {
      const unsigned int nb = boundary.size();
      AssertThrow(nb >= 3, ExcMessage("A polygon needs three corners."));
      double   area = 0;
      Point<2> centroid;
      for (unsigned int i = 0; i < nb; ++i)
        {
          const double w = cross(boundary[i], boundary[(i + 1) % nb]);
          area += 0.5 * w;
          centroid += (w / 6.) * (boundary[i] + boundary[(i + 1) % nb]);
        }
      centroid /= area;
      AssertThrow(area > 0,
                  ExcMessage("A grain piece is not counter-clockwise."));

      PolygonTriangulation result;
      result.points = boundary;
      // Interior points stay at least 0.15 side and 0.45 times the side's
      // length away from each side (an equilateral triangle's height is 0.87).
      std::vector<double> margin(nb);
      for (unsigned int i = 0; i < nb; ++i)
        margin[i] = std::max(0.15 * side,
                             0.45 * boundary[i].distance(boundary[(i + 1) % nb]));
      if (n_interior > 0)
        {
          // Farthest-point sampling on a grid of candidates: each new point is
          // the candidate farthest from the boundary points and the points
          // chosen so far.
          double xmin = boundary[0][0], xmax = xmin, ymin = boundary[0][1],
                 ymax = ymin;
          for (const Point<2> &p : boundary)
            {
              xmin = std::min(xmin, p[0]);
              xmax = std::max(xmax, p[0]);
              ymin = std::min(ymin, p[1]);
              ymax = std::max(ymax, p[1]);
            }
          const double          step = 0.2 * side;
          std::vector<Point<2>> candidate;
          std::vector<double>   distance;
          for (double y = ymin + 0.5 * step; y < ymax; y += step)
            for (double x = xmin + 0.5 * step; x < xmax; x += step)
              if (slack(boundary, margin, Point<2>(x, y)).first >= 0)
                candidate.emplace_back(x, y);
          if (candidate.empty())
            candidate.push_back(centroid);
          for (const Point<2> &c : candidate)
            {
              double d = std::numeric_limits<double>::max();
              for (const Point<2> &p : boundary)
                d = std::min(d, c.distance_square(p));
              distance.push_back(d);
            }
          for (unsigned int k = 0; k < n_interior; ++k)
            {
              const unsigned int best =
                std::max_element(distance.begin(), distance.end()) -
                distance.begin();
              if (distance[best] == 0) // fewer candidates than points
                break;
              const Point<2> chosen = candidate[best];
              result.points.push_back(chosen);
              for (unsigned int c = 0; c < candidate.size(); ++c)
                distance[c] =
                  std::min(distance[c], candidate[c].distance_square(chosen));
            }
        }

      // Truss smoothing of the interior points (DistMesh).
      CDT cdt;
      const unsigned int n_points = result.points.size();
      for (unsigned int it = 0; n_points > nb && it < 40; ++it)
        {
          build(cdt, result.points, nb);
          std::vector<std::pair<unsigned int, unsigned int>> bars;
          double                                             sum_l2 = 0;
          for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end();
               ++e)
            {
              const CDT::Face_handle f = e->first, g = f->neighbor(e->second);
              if (!f->info() && !g->info())
                continue;
              const unsigned int i = f->vertex(CDT::cw(e->second))->info();
              const unsigned int j = f->vertex(CDT::ccw(e->second))->info();
              bars.emplace_back(i, j);
              sum_l2 += result.points[i].distance_square(result.points[j]);
            }
          const double l0 = 1.2 * std::sqrt(sum_l2 / bars.size());
          std::vector<Tensor<1, 2>> force(n_points);
          for (const auto &[i, j] : bars)
            {
              const Tensor<1, 2> e = result.points[i] - result.points[j];
              const double       l = e.norm();
              if (l < l0 && l > 0)
                {
                  force[i] += ((l0 - l) / l) * e;
                  force[j] -= ((l0 - l) / l) * e;
                }
            }
          double largest_move = 0;
          for (unsigned int p = nb; p < n_points; ++p)
            {
              Point<2> moved = result.points[p] + 0.2 * force[p];
              // Back inside, at least the margin from every side (where the
              // piece is too thin for that, as far in as three passes get).
              for (unsigned int pass = 0; pass < 3; ++pass)
                {
                  const auto [d, n] = slack(boundary, margin, moved);
                  if (d >= 0)
                    break;
                  moved -= d * n;
                }
              largest_move =
                std::max(largest_move, moved.distance(result.points[p]));
              result.points[p] = moved;
            }
          if (largest_move < 1e-3 * side)
            break;
        }

      collect_triangles(result, nb);
      return result;
    }
    } // namespace

    PolygonTriangulation
    triangulate_convex_polygon(const std::vector<Point<2>> &boundary,
                               const double                 side)
    {
      const unsigned int nb   = boundary.size();
      double             area = 0;
      for (unsigned int i = 0; i < nb; ++i)
        area += 0.5 * cross(boundary[i], boundary[(i + 1) % nb]);
      // Interior points for triangles of the target area (Euler's formula
      // for a triangulated disc: T = B + 2 I − 2); one or two more where
      // that leaves a flat triangle (three boundary points around a corner
      // near 180°, or a short segment).
      const double target_triangles =
        area / (0.25 * std::sqrt(3.) * side * side);
      const unsigned int n_interior = static_cast<unsigned int>(
        std::max(0l, std::lround(0.5 * (target_triangles - nb + 2))));
      // Of the triangulations with n − 1 ... n + 3 interior points, each
      // polished, the one with the best quad score.
      PolygonTriangulation best;
      double               best_score = -1;
      for (unsigned int n = (n_interior > 0 ? n_interior - 1 : 0);
           n <= n_interior + 3;
           ++n)
        {
          PolygonTriangulation t     = triangulate_with(boundary, side, n);
          double               score = quad_score(t);
          polish(t, score, nb, side);
          if (score > best_score)
            {
              best       = std::move(t);
              best_score = score;
            }
        }
      return best;
    }
  } // namespace Geometry
} // namespace GrainShear
