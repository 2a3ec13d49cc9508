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
     * MSH format (a name ending in ".msh"): gmsh's MSH 2.2 ASCII (what
     * Neper writes, and gmsh with `-format msh22`) or MSH 4.1 ASCII (gmsh's
     * default, `-format msh41`), in µm, in the specimen's own frame: the
     * mesh covers [0, L] x [0, H] exactly, y = 0 is the specimen's bottom
     * face. Its triangles (type 2) and quadrilaterals (type 3) carry one
     * physical tag per grain: in MSH 2.2 the first tag of each element, in
     * MSH 4.1 the physical tag of the element's surface entity ($Entities),
     * of which a surface with elements must have exactly one. Lines and
     * points are ignored (MSH 2.2: every other element type; MSH 4.1: the
     * element blocks of points, curves and volumes, while a surface's block
     * of another element type is refused). Both versions give the same
     * mesh for the same nodes and elements in the same order. The mesh
     * must be conforming and periodic in x: every node on x = 0 has a node
     * on x = L at the same y.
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
     * A file whose name does not end in ".msh" is a labelled image: one
     * grain label (a non-negative integer) per pixel, either as text (one
     * image row per line, the first line the top of the specimen, '#'
     * starts a comment) or as an ASCII PGM image (P2; the gray value is the
     * label). The image spans the specimen, with square pixels; each pixel
     * is a cell, refined uniformly until no cell exceeds @p element_size
     * (m). Pixels with the same label are one grain; the first and the last
     * column are neighbours across x = 0 = L, so a grain there is welded
     * and a boundary there is a grain boundary. The grain boundaries follow
     * the pixel edges (a staircase; no smoothing).
     *
     * Throws with the file name and the line, or the grain and the
     * position, for: a file that cannot be read, a binary MSH file or
     * another MSH version (4.0 included), a malformed or missing section
     * (in MSH 4.1 also a truncated block, a count that does not match the
     * blocks, a surface of elements without exactly one physical tag or
     * with elements that are neither triangles nor quadrilaterals, a
     * partitioned mesh), an element without a physical tag or with an
     * unknown node, a node outside [0, L] x [0, H], a mesh whose
     * area differs from L H (holes or overlaps), an element edge used by
     * more than two elements, a boundary edge inside the specimen, and a
     * node on x = 0 without a partner on x = L.
     */
    PolycrystalMesh
    read_microstructure_file(const std::string          &file_name,
                             const double                width,
                             const double                bottom,
                             const double                height,
                             const double                element_size,
                             std::vector<std::uint64_t> &labels);
  } // namespace Geometry
} // namespace GrainShear

#endif
