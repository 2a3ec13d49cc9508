#ifndef grainshear_geometry_microstructure_file_h
#define grainshear_geometry_microstructure_file_h

#include <grainshear/geometry/polycrystal.h>

#include <cstdint>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Geometry
  {
    /**
     * A polycrystal mesh read from a microstructure file instead of
     * generated from Voronoi seeds (Geometry/Polycrystal/Microstructure
     * file; doc/polycrystal.md, "Microstructure files").
     *
     * Format: gmsh's MSH 2.2 ASCII (what Neper writes, and gmsh with
     * `-format msh22`), in µm, in the specimen's own frame: the mesh covers
     * [0, L] x [0, H] exactly, y = 0 is the specimen's bottom face. Its
     * triangles (type 2) and quadrilaterals (type 3) carry one physical tag
     * per grain (the first tag of each element); lines and points are
     * ignored. The mesh must be conforming and periodic in x: every node on
     * x = 0 has a node on x = L at the same y.
     *
     * Each triangle is split into three quads and each quadrilateral into
     * four, by the centroid and the edge midpoints, as the split-triangles
     * mesh does (the lines point from the centre to a midpoint or from a
     * midpoint to a corner in every cell, so the two faces of a
     * grain-boundary or periodic pair have the same orientation). Every
     * grain gets its own vertices; an element edge between two grains is a
     * grain-boundary face pair, an edge on x = 0 / L, y = 0 / H a boundary
     * of id left / right / bottom / top. Grain ids are numbered in order of
     * first appearance; @p labels receives each grain's physical tag (the
     * grain's label for Strength field = grain boundary).
     *
     * Throws with the file name and the line, or the grain and the
     * position, for: a file that cannot be read, another MSH version, a
     * malformed or missing section, an element without a physical tag or
     * with an unknown node, a node outside [0, L] x [0, H], a mesh whose
     * area differs from L H (holes or overlaps), an element edge used by
     * more than two elements, a boundary edge inside the specimen, and a
     * node on x = 0 without a partner on x = L.
     */
    PolycrystalMesh
    read_microstructure_file(const std::string          &file_name,
                             const double                width,
                             const double                bottom,
                             const double                height,
                             std::vector<std::uint64_t> &labels);
  } // namespace Geometry
} // namespace GrainShear

#endif
