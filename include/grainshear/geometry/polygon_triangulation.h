#ifndef grainshear_geometry_polygon_triangulation_h
#define grainshear_geometry_polygon_triangulation_h

#include <deal.II/base/point.h>

#include <array>
#include <vector>

namespace GrainShear
{
  namespace Geometry
  {
    /**
     * Triangles of a convex polygon at a target side length, the first stage
     * of the polycrystal mesh at its nominal element size
     * (doc/polycrystal.md, "Split triangles"): every grain piece is
     * triangulated at side a ≈ 2.5 h and each triangle is then split into
     * three quadrilaterals, so the cells are close to h wherever the grain
     * is, instead of being refined uniformly until the largest coarse cell
     * is small enough.
     */
    struct PolygonTriangulation
    {
      /// The boundary points first, in the order given, then the interior
      /// points (m).
      std::vector<dealii::Point<2>> points;
      /// Counter-clockwise vertex indices into points.
      std::vector<std::array<unsigned int, 3>> triangles;
      /// Smallest corner angle of any triangle (rad).
      double min_angle = 0;
    };

    /**
     * Points that split the segment from @p a to @p b into
     * n = max(1, round(|b − a| / side)) equal parts: a and the n − 1 inner
     * points, in the direction a → b, without b. The points are computed in
     * a canonical direction (from the lexicographically smaller end), so the
     * two grains on either side of a grain boundary, which walk it in
     * opposite directions, get bit-identical points; a segment on x = L gets
     * the same y values as its periodic image on x = 0.
     */
    std::vector<dealii::Point<2>>
    split_segment(const dealii::Point<2> &a,
                  const dealii::Point<2> &b,
                  const double            side);

    /**
     * Triangulation of the convex polygon whose boundary points (corners and
     * split points, counter-clockwise) are @p boundary, with triangles of
     * side about @p side. The boundary points are kept as they are (both
     * grains of a boundary must see the same points) and no point is added
     * on the boundary. Interior points: as many as a triangulation into
     * triangles of area √3/4 side² needs (Euler: T = B + 2 I − 2), placed by
     * farthest-point sampling and then relaxed by the truss smoothing of
     * DistMesh (Persson and Strang, SIAM Review 46, 2004: repulsive bar
     * forces towards a common length 1.2 × the rms bar length), kept at
     * least 0.15 side inside. Triangles are the constrained Delaunay
     * triangles (CGAL) inside the boundary. Deterministic.
     */
    PolygonTriangulation
    triangulate_convex_polygon(const std::vector<dealii::Point<2>> &boundary,
                               const double                         side);
  } // namespace Geometry
} // namespace GrainShear

#endif
