// Expected: the triangulation of one grain piece for the split-triangles
// polycrystal mesh (include/grainshear/geometry/polygon_triangulation.h).
// References:
// (1) split_segment: a segment of length 2.6 side splits into round(2.6) = 3
//     equal parts; walked backwards it gives the same points (bit-identical)
//     in reverse order; its periodic image on x = L has the same y values.
// (2) A regular hexagon of side a meshed at side a: Euler's formula
//     T = B + 2 I − 2 with B = 6 and the target T = area / (√3/4 a²) = 6 asks
//     for one interior point, so the result is the six equilateral triangles
//     around the centre: interior point at the centre and smallest angle 60°,
//     to the truss smoothing's convergence (moves below 1e-3 a per
//     iteration): within 1e-2 a and 1°.
// (3) Random convex polygons (convex hulls of random points, edges split at
//     side 0.4): the triangles are counter-clockwise, tile the polygon (sum of
//     areas = polygon area to 1e-12 relative), use every boundary point, keep
//     the boundary points unchanged, and hold interior points strictly inside.

#include <grainshear/geometry/polygon_triangulation.h>

#include <algorithm>
#include <random>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Geometry;

namespace
{
  double
  cross(const Tensor<1, 2> &a, const Tensor<1, 2> &b)
  {
    return a[0] * b[1] - a[1] * b[0];
  }

  double
  polygon_area(const std::vector<Point<2>> &p)
  {
    double a = 0;
    for (unsigned int i = 0; i < p.size(); ++i)
      a += 0.5 * cross(p[i], p[(i + 1) % p.size()]);
    return a;
  }

  /// Convex hull (Andrew's monotone chain), counter-clockwise.
  std::vector<Point<2>>
  convex_hull(std::vector<Point<2>> p)
  {
    std::sort(p.begin(), p.end(), [](const Point<2> &a, const Point<2> &b) {
      return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
    });
    std::vector<Point<2>> h(2 * p.size());
    unsigned int          k = 0;
    for (unsigned int i = 0; i < p.size(); ++i)
      {
        while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0)
          --k;
        h[k++] = p[i];
      }
    for (int i = int(p.size()) - 2, t = k + 1; i >= 0; --i)
      {
        while (int(k) >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0)
          --k;
        h[k++] = p[i];
      }
    h.resize(k - 1);
    return h;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(4);

  // (1)
  {
    const Point<2> a(0.3, 0.1), b(0.3 + 2.6 * 0.6, 0.1 + 2.6 * 0.8);
    const auto     forward  = split_segment(a, b, 1.);
    const auto     backward = split_segment(b, a, 1.);
    bool           mirrored = forward.size() == backward.size();
    for (unsigned int k = 1; mirrored && k < forward.size(); ++k)
      mirrored = forward[k] == backward[forward.size() - k];
    const auto left  = split_segment(Point<2>(0, 0.1), Point<2>(0, 2.9), 1.);
    const auto right = split_segment(Point<2>(7, 2.9), Point<2>(7, 0.1), 1.);
    bool       same_y = left.size() == right.size();
    for (unsigned int k = 1; same_y && k < left.size(); ++k)
      same_y = left[k][1] == right[left.size() - k][1];
    deallog << "split_segment: " << forward.size()
            << " parts, first inner point " << forward[1]
            << "; reversed walk bit-identical: " << (mirrored ? "yes" : "no")
            << "; periodic image same y: " << (same_y ? "yes" : "no")
            << std::endl;
  }

  // (2)
  {
    std::vector<Point<2>> hexagon;
    for (unsigned int k = 0; k < 6; ++k)
      hexagon.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3));
    const PolygonTriangulation t = triangulate_convex_polygon(hexagon, 1.);
    const bool one = t.points.size() == 7;
    deallog << "hexagon: " << t.points.size() - 6 << " interior point(s), "
            << t.triangles.size() << " triangles; centre within 1e-2 a: "
            << (one && t.points[6].norm() < 1e-2 ? "yes" : "no")
            << ", smallest angle within 1 deg of 60: "
            << (std::abs(t.min_angle * 180 / M_PI - 60) < 1 ? "yes" : "no")
            << std::endl;
  }

  // (3)
  {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(0., 3.);
    unsigned int n_bad = 0, n_triangles = 0;
    double       worst_area = 0, smallest_angle = M_PI;
    for (unsigned int trial = 0; trial < 40; ++trial)
      {
        std::vector<Point<2>> cloud;
        for (unsigned int i = 0; i < 4 + trial % 6; ++i)
          cloud.emplace_back(u(random), u(random));
        const auto            hull = convex_hull(cloud);
        std::vector<Point<2>> boundary;
        for (unsigned int i = 0; i < hull.size(); ++i)
          for (const Point<2> &p :
               split_segment(hull[i], hull[(i + 1) % hull.size()], 0.4))
            boundary.push_back(p);
        const PolygonTriangulation t = triangulate_convex_polygon(boundary, 0.4);
        double                     sum = 0;
        std::vector<bool>          used(t.points.size(), false);
        for (const auto &tri : t.triangles)
          {
            const double a = 0.5 * cross(t.points[tri[1]] - t.points[tri[0]],
                                         t.points[tri[2]] - t.points[tri[0]]);
            n_bad += a <= 0;
            sum += a;
            for (const unsigned int v : tri)
              used[v] = true;
          }
        n_triangles += t.triangles.size();
        smallest_angle = std::min(smallest_angle, t.min_angle);
        for (unsigned int i = 0; i < boundary.size(); ++i)
          n_bad += !used[i] || t.points[i] != boundary[i];
        for (unsigned int i = boundary.size(); i < t.points.size(); ++i)
          {
            // strictly inside: left of every boundary segment
            for (unsigned int j = 0; j < boundary.size(); ++j)
              n_bad += cross(boundary[(j + 1) % boundary.size()] - boundary[j],
                             t.points[i] - boundary[j]) <= 0;
            n_bad += !used[i];
          }
        const double area = polygon_area(boundary);
        worst_area        = std::max(worst_area, std::abs(sum - area) / area);
      }
    deallog << "40 random convex polygons: " << n_triangles
            << " triangles, violations " << n_bad
            << ", area error below 1e-12: "
            << (worst_area < 1e-12 ? "yes" : "no") << ", smallest angle "
            << smallest_angle * 180 / M_PI << " deg" << std::endl;
  }
}
