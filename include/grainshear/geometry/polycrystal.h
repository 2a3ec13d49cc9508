#ifndef grainshear_geometry_polycrystal_h
#define grainshear_geometry_polycrystal_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_description.h>
#include <grainshear/geometry/stack.h>

#include <array>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Geometry
  {
    /**
     * Boundary id of the faces on grain boundaries. Every grain owns its
     * vertices, so grain-boundary faces are boundary faces of the
     * triangulation; they get this id so that they are told apart from the
     * specimen's own boundaries (BoundaryId left/right/bottom/top of stack.h)
     * and never picked up by GridTools::collect_periodic_faces. The cohesive
     * law acts on them through the face-pair table of grain_boundaries.h.
     */
    constexpr dealii::types::boundary_id grain_boundary_id = 4;

    /**
     * Microstructure and mesh of the ceramic specimen (doc/polycrystal.md,
     * paper Sec. 2.1 and Figs. 4 and 13), in the paper's units (µm) as
     * read from the parameter file, subsection "Geometry/Polycrystal".
     *
     * Grain size. The mean grain size d is the square root of the mean grain
     * area: a specimen of area L H holds N = round(L H / d²) grains, and the
     * measured figure is d = sqrt(L H / N_mesh) with N_mesh the number of
     * distinct grain ids in the mesh (a grain cut by x = 0 and x = L counts
     * once). The mean linear intercept ℓ = π A / (2 L_gb) (stereology, A the
     * specimen area and L_gb the total grain-boundary length) is reported as
     * well for comparison with micrographs; it is about 0.8 d (0.785 d for a
     * Poisson-Voronoi tessellation, 0.844 d for regular hexagons).
     *
     * Seeds file format: plain text, one seed per line, "x y" in µm in the
     * specimen's own frame (0 <= x < L, 0 < y < H, y measured from the
     * specimen's bottom face); blank lines and everything after a '#' are
     * ignored. The number of seeds is the number of grains; "Mean grain size"
     * is then not used (the measured size is still reported).
     */
    struct PolycrystalParameters
    {
      /// d: requested mean grain size, sqrt of the mean grain area (µm).
      double mean_grain_size_um = 2.;
      /// Seed of the std::mt19937_64 stream of the Voronoi seed points.
      unsigned int seed = 1;
      /// Lloyd iterations: each moves every seed to its cell's centroid.
      unsigned int lloyd_iterations = 20;
      /// h: element size h_k = P_k / 4 (µm): the mean with split
      /// triangles, the largest after refinement with split grains.
      double element_size_um = 0.5;
      /// Grain-boundary edges shorter than this times h are collapsed.
      double min_edge_length_ratio = 1.;
      /// Optional seeds file (format above); empty: random seeds.
      std::string seeds_file = "";
      /// Q_shape below which the mesh is refused (Eq. 7, C = 16).
      double min_shape_quality = 0.25;
      /// "split triangles": each grain piece triangulated at side 2.5 h,
      /// each triangle split into three quads (cells near h everywhere);
      /// "split grains": each piece split at its centroid into one quad per
      /// corner, then refined uniformly until no cell exceeds h.
      std::string mesh_algorithm = "split triangles";
      /// Optional microstructure file (MSH 2.2 or 4.1, or a labelled
      /// image; microstructure_file.h);
      /// empty: Voronoi grains from the seeds.
      std::string microstructure_file = "";

      void
      declare(dealii::ParameterHandler &prm);
      /// Cross-checks that single-entry patterns cannot express; throws with a
      /// message.
      void
      check() const;
    };

    /**
     * A polycrystal periodic in x: convex grain pieces tiling
     * [0, L] x [y0, y0 + H]. A grain cut by x = 0 consists of two pieces, one
     * at x = 0 and one at x = L, with the same grain id. Coordinates in m.
     *
     * Library choice. The Voronoi diagram is CGAL's Delaunay_triangulation_2
     * (exact predicates, inexact constructions) of the seeds, their copies
     * shifted by ±L in x, and the mirror images of all these in the lines
     * y = y0 and y = y0 + H. The mirrors make the cells of the seeds exactly
     * the Voronoi cells clipped to the specimen (for a point inside, a mirror
     * image is never closer than the original; the bisector of a seed and
     * its own image is the boundary line), so no cell is unbounded and no
     * polygon clipping is needed at the top and bottom. CGAL's periodic
     * Periodic_2_Delaunay_triangulation_2 was not used: in CGAL 5.5 it needs
     * a square domain and is periodic in both directions. gmsh (which
     * deal.II already links) was not used for the grains: the quads that it
     * makes by recombining triangles have no lower bound on their quality and
     * no control of the face orientation, whereas the centroid split of
     * make_polycrystal_mesh() gives convex, positively oriented quads by
     * construction, matching faces across every grain boundary with the same
     * line orientation on both sides, in a fraction of a second for the
     * full-scale specimen. doc/polycrystal.md has the details and figures.
     *
     * CGAL 5.5 protects its interval arithmetic against compiler reordering
     * by opacifying every operation (CGAL/FPU.h), so it is correct without
     * -frounding-math, which deal.II's flags do not contain.
     */
    struct Tessellation
    {
      /// One convex piece of a grain, counter-clockwise.
      struct Piece
      {
        unsigned int                  grain;
        std::vector<dealii::Point<2>> polygon;
        /// Boundary id of edge i = (polygon[i], polygon[i + 1]):
        /// BoundaryId::left/right/bottom/top, or grain_boundary_id for an
        /// edge shared with another piece (of another grain, or of the same
        /// grain across x = 0/L, which is an edge on left/right instead).
        std::vector<dealii::types::boundary_id> edge_id;
        /// Corner i is a vertex where some piece has a corner above 160°:
        /// in the mesh it is joined to the centroid (a spoke end, its angle
        /// split in two) in every piece around it, and its edges are not
        /// split at their midpoints. Never true at both ends of an edge.
        std::vector<bool> spoke_corner;
      };

      double width  = 0; ///< L (m)
      double bottom = 0; ///< y0 (m)
      double height = 0; ///< H (m)

      /// Seeds after the Lloyd iterations, by grain id, x in [0, L).
      std::vector<dealii::Point<2>> seeds;
      /// Pieces, ordered along a Hilbert curve through their centroids;
      /// grain ids are numbered in the order of first appearance.
      std::vector<Piece> pieces;

      unsigned int n_grains = 0;
      /// Requested d (m); 0 when the seeds come from a file.
      double requested_grain_size = 0;
      /// sqrt(L H / n_grains) (m).
      double measured_grain_size = 0;
      /// π L H / (2 L_gb) (m).
      double mean_intercept_length = 0;
      /// L_gb: total length of the boundaries between different grains,
      /// including those lying on x = 0 (= x = L), each counted once (m).
      double grain_boundary_length = 0;
      /// Shortest edge of any piece (m).
      double shortest_edge = 0;
      /// Lloyd iterations made beyond the requested ones (at most as many)
      /// until every cell that crosses x = 0 has its seed on it.
      unsigned int n_extra_lloyd_iterations = 0;
      /// Regularization counts: collapsed short edges, vertices moved onto
      /// x = 0, pieces that vanished in a collapse.
      unsigned int n_collapsed_edges  = 0;
      unsigned int n_snapped_vertices = 0;
      unsigned int n_vanished_pieces  = 0;
      /// Piece corners (counted once per piece) that are spoke ends, see
      /// Piece::spoke_corner.
      unsigned int n_spoke_vertices = 0;
    };

    /**
     * The tessellation of [0, L) x [y0, y0 + H] (m) of the parameters:
     *
     *  1. seeds: random (below) or from the file;
     *  2. Lloyd iterations, each seed moving to the centroid of its clipped
     *     periodic Voronoi cell; a seed whose cell crosses x = 0 is held on
     *     that line (moved to the projection of its centroid), so that the
     *     line cuts such grains through their middle and leaves no sliver;
     *     if some crossing cell still has its seed off the line after the
     *     requested iterations, up to as many more are made;
     *  3. every edge shorter than ℓ_min = (Minimum edge length) h is
     *     collapsed to a point (its midpoint, or its end on y = y0,
     *     y = y0 + H or x = 0), shortest first, unless that makes a grain
     *     non-convex or turns its worst corner beyond 178.9° when it was not
     *     already; then a vertex closer than ℓ_min / 2 to x = 0 that has a
     *     neighbour on the other side is moved onto x = 0 (to the candidate
     *     point that keeps the grains convex with the best corners), so an
     *     edge crossing x = 0 spans at least ℓ_min in x;
     *  4. cells crossing x = 0 are cut into a piece at x = 0 and one at
     *     x = L (same grain id), and short edges from the cut collapsed as
     *     in 3 (a tiny piece may vanish);
     *  5. vertices where a piece has a corner above 160° become spoke
     *     corners (Piece::spoke_corner) where that improves the quads.
     *
     * Reproducible: seed coordinates come from consecutive raw 64-bit draws b
     * of std::mt19937_64(Seed) (whose output the standard fixes) as
     * (L u1, y0 + H u2) with u = ((b >> 11) + 1/2) 2^-53 ∈ (0, 1), never from
     * std distributions; CGAL's Delaunay triangulation does not depend on the
     * insertion order (cocircular points are resolved by symbolic
     * perturbation), and everything after it is deterministic.
     * Throws if a grain is wider than L, or a seed from the file is outside
     * the specimen or repeated.
     */
    Tessellation
    make_tessellation(const PolycrystalParameters &parameters,
                      const double                 width,
                      const double                 bottom,
                      const double                 height);

    /// Q_shape = 16 A / P² of a set of quadrilaterals (Eq. 7 with C = 16).
    struct ShapeQuality
    {
      unsigned int n_cells = 0;
      double       min     = 0;
      double       mean    = 0;
      /// Smallest sine of a corner angle: the Jacobian determinant at a
      /// vertex divided by the lengths of the two edges there; > 0 means
      /// every cell is convex and positively oriented.
      double min_corner_sine = 0;
      /// Shortest and longest edge (m).
      double min_edge = 0;
      double max_edge = 0;
      /// Element size h_k = P_k / 4 (doc/model.md; the mean edge
      /// length): mean and largest (m).
      double mean_h = 0;
      double max_h  = 0;
    };

    /**
     * Coarse mesh of a tessellation in deal.II's input form. Each piece is
     * split into quadrilaterals by joining its centroid to the midpoints of
     * its edges (one quad per polygon corner: centroid, midpoint before,
     * corner, midpoint after). A grain-boundary edge is split at its midpoint
     * on both sides, so both sides have the same end points, also after any
     * number of uniform refinements (straight edges, FlatManifold). Each piece
     * has its own vertices: no vertex is shared between grains (nor between
     * the two pieces of a grain cut by x = 0). Every quad line points from
     * the centroid or an edge midpoint towards a polygon corner, so the two
     * faces of a grain-boundary pair, and of a periodic pair on x = 0/L, have
     * the same orientation (the 2-D add_periodicity of deal.II 9.4 mishandles
     * reversed faces, dealii issue 16170).
     */
    struct PolycrystalMesh
    {
      std::vector<dealii::Point<2>>    vertices;
      std::vector<dealii::CellData<2>> cells;
      /// Boundary lines with their ids (left, right, bottom, top,
      /// grain_boundary_id); every boundary line is listed.
      dealii::SubCellData boundary;
      /// Grain id of each cell, in the order of cells (= coarse cell index).
      std::vector<unsigned int> grain_of_cell;
      unsigned int              n_grains = 0;

      /// Append a specimen cell of grain @p grain with vertex indices
      /// @p v (deal.II order); returns its vertices (for shape_quality()).
      std::array<dealii::Point<2>, 4>
      add_cell(const std::array<unsigned int, 4> &v, const unsigned int grain);
      /// Quality of the coarse cells.
      ShapeQuality quality;
      /// Uniform refinements after which no cell has h_k = P_k / 4 above
      /// h (each refinement halves h_k of every cell or more).
      unsigned int global_refinements = 0;
      /// Quality of the cells after global_refinements uniform refinements
      /// (computed from the bilinear maps of the coarse cells, which is what
      /// refinement with straight edges gives).
      ShapeQuality refined_quality;
    };

    /// Side of the triangles of the "split triangles" mesh over the element
    /// size h: a triangle of side a splits into three quads with mean edge
    /// length P / 4 = 0.394 a (equilateral), so 2.5 gives cells of mean
    /// size h, and area 0.90 h² each.
    constexpr double triangle_side_over_element_size = 2.5;

    /**
     * The coarse mesh of @p tessellation (material_id Body::specimen), its
     * quality, and the number of uniform refinements for the element size
     * (always 0 with Mesh algorithm = split triangles).
     * Throws, naming the parameter "Geometry/Polycrystal/Minimum shape
     * quality", if the smallest Q_shape is below it, and if any cell corner
     * has a non-positive Jacobian.
     */
    PolycrystalMesh
    make_polycrystal_mesh(const Tessellation          &tessellation,
                          const PolycrystalParameters &parameters);

    /// tria.create_triangulation(vertices, cells, boundary); works for a
    /// serial and a parallel::distributed::Triangulation.
    void
    create_polycrystal_triangulation(dealii::Triangulation<2> &tria,
                                     const PolycrystalMesh    &mesh);

    /// Q_shape = 16 A / P² of one quad, vertices in deal.II order.
    double
    quad_shape_quality(const std::array<dealii::Point<2>, 4> &quad);

    /// Q_shape and corner sines of a set of quads given by their vertices in
    /// deal.II order (0, 1, 2, 3 = lower left, lower right, upper left,
    /// upper right).
    ShapeQuality
    shape_quality(const std::vector<std::array<dealii::Point<2>, 4>> &quads);

    /// The same over the locally owned active cells of @p tria, reduced over
    /// its communicator.
    ShapeQuality
    shape_quality(const dealii::Triangulation<2> &tria);

    /// Seeds read from a file in the format of PolycrystalParameters, in µm
    /// in the specimen frame; throws naming the file and line on bad input.
    std::vector<dealii::Point<2>>
    read_seeds_file(const std::string &file_name);
  } // namespace Geometry
} // namespace GrainShear

#endif
