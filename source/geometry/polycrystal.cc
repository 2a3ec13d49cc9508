#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <deal.II/grid/tria.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/polygon_triangulation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    void
    PolycrystalParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Geometry");
      prm.enter_subsection("Polycrystal");
      prm.add_parameter("Mean grain size",
                        mean_grain_size_um,
                        "d: mean grain size of the ceramic specimen, defined "
                        "as the square root of the mean grain area (µm); the "
                        "specimen of area L H gets N = round(L H / d^2) "
                        "grains. Sec. 3.3 (full-scale run): 2. Not used when "
                        "a seeds file is given.",
                        Patterns::Double(1e-3));
      prm.add_parameter("Seed",
                        seed,
                        "Seed of the std::mt19937_64 stream that places the "
                        "Voronoi seed points (reproducible on any platform).",
                        Patterns::Integer(0));
      prm.add_parameter("Lloyd iterations",
                        lloyd_iterations,
                        "Lloyd steps: each moves every seed to the centroid "
                        "of its Voronoi cell, making the grains more equiaxed "
                        "and removing most very short grain-boundary edges "
                        "(0: Poisson-Voronoi).",
                        Patterns::Integer(0, 1000));
      prm.add_parameter("Element size",
                        element_size_um,
                        "h: element size h_k = P_k / 4 (P_k the perimeter "
                        "of cell k, doc/polycrystal.md) of the specimen (µm). "
                        "Mesh algorithm = split triangles: the mean h_k (the "
                        "triangles have side 2.5 h; the largest cells reach "
                        "about 1.8 h); split grains: the largest h_k after "
                        "the uniform refinements it sets. Full-scale 7-1025 "
                        "specimen: 0.5.",
                        Patterns::Double(1e-4));
      prm.add_parameter("Minimum edge length",
                        min_edge_length_ratio,
                        "l_min / h: grain-boundary edges shorter than l_min "
                        "are collapsed to a point, and vertices closer than "
                        "l_min / 2 to x = 0 are moved onto it "
                        "(dimensionless, relative to Element size; 0: off).",
                        Patterns::Double(0., 10.));
      prm.add_parameter("Seeds file",
                        seeds_file,
                        "Optional text file of seed points, one 'x y' per "
                        "line in µm in the specimen frame (0 <= x < L, "
                        "0 < y < H from the specimen bottom), '#' starts a "
                        "comment. Empty: random seeds from Seed. The Lloyd "
                        "iterations apply to these seeds too.",
                        Patterns::Anything());
      prm.add_parameter("Minimum shape quality",
                        min_shape_quality,
                        "Smallest accepted Q_shape = 16 A / P^2 of a coarse "
                        "cell (Eq. 7 with C = 16, so 1 for a square); a mesh "
                        "with a worse cell is refused.",
                        Patterns::Double(0., 1.));
      prm.add_parameter(
        "Mesh algorithm",
        mesh_algorithm,
        "How the grains are meshed (doc/polycrystal.md). 'split triangles': "
        "each grain is triangulated with triangles of side 2.5 h (smoothed "
        "interior points, the grain-boundary edges split into equal segments "
        "seen alike from both sides) and each triangle is split into three "
        "quadrilaterals, so cells are close to the Element size h everywhere "
        "and the stable time step is that of cells of size h. 'split grains': "
        "each grain is split at its centroid into one quadrilateral per "
        "corner and the whole specimen is refined uniformly until its largest "
        "cell is below h, which leaves cells much smaller than h in small "
        "grains (time step several times shorter); kept for comparison.",
        Patterns::Selection("split triangles|split grains"));
      prm.add_parameter(
        "Microstructure file",
        microstructure_file,
        "Optional microstructure to use instead of Voronoi grains "
        "(doc/polycrystal.md, 'Microstructure files'). A name ending in .msh: "
        "gmsh's MSH 2.2 or 4.1 ASCII (Neper's output; gmsh writes 4.1 by "
        "default, -format msh22 or msh41 converts, binary files are refused), "
        "coordinates in µm in the specimen frame covering [0, L] x [0, H] "
        "(y = 0 the specimen's bottom face), periodic in x (the nodes on "
        "x = 0 and x = L at the same heights), triangles and/or "
        "quadrilaterals with one physical tag per grain (MSH 4.1: one "
        "physical surface per grain); each triangle is "
        "split into three quadrilaterals and each quadrilateral into four, so "
        "the file's elements should be about 2.5 times the wanted cell size. "
        "Any other name: a labelled image spanning the specimen with square "
        "pixels, one grain label (non-negative integer) per pixel, as text "
        "(one image row per line, the top row first) or as ASCII PGM (P2); "
        "each pixel is a cell, refined until no cell exceeds Element size. "
        "Empty: Voronoi grains from Seed or Seeds file (Mean grain size, "
        "Lloyd iterations, Minimum edge length and Mesh algorithm apply to "
        "those only).",
        Patterns::Anything());
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    PolycrystalParameters::check() const
    {
      AssertThrow(
        min_edge_length_ratio * element_size_um <= 0.5 * mean_grain_size_um ||
          !seeds_file.empty(),
        ExcMessage("Geometry/Polycrystal/Minimum edge length (" +
                   std::to_string(min_edge_length_ratio) +
                   ") times Element size (" + std::to_string(element_size_um) +
                   " µm) exceeds half the Mean grain size (" +
                   std::to_string(mean_grain_size_um) +
                   " µm): the collapse of short edges would remove grains."));
    }

    namespace
    {
      using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
      using VertexBase =
        CGAL::Triangulation_vertex_base_with_info_2<unsigned int, Kernel>;
      using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase>;
      using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;

      /// Uniform double in (0, 1) from 64 raw bits: ((b >> 11) + 1/2) 2^-53.
      double
      unit_open(const std::uint64_t bits)
      {
        return (static_cast<double>(bits >> 11) + 0.5) *
               (1. / 9007199254740992.);
      }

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
          a += cross(p[i] - p[0], p[(i + 1) % p.size()] - p[0]);
        return 0.5 * a;
      }

      Point<2>
      polygon_centroid(const std::vector<Point<2>> &p)
      {
        // Fan from p[0], relative coordinates against cancellation.
        double       a = 0;
        Tensor<1, 2> c;
        for (unsigned int i = 1; i + 1 < p.size(); ++i)
          {
            const Tensor<1, 2> u = p[i] - p[0], v = p[i + 1] - p[0];
            const double       t = 0.5 * cross(u, v);
            a += t;
            c += t * (u + v) / 3.;
          }
        return p[0] + c / a;
      }

      /// Smallest sine of the corner angles of a strictly convex,
      /// counter-clockwise polygon; -1 if it is not one (or has < 3 corners
      /// or a zero-length edge).
      double
      min_corner_sine(const std::vector<Point<2>> &p)
      {
        const unsigned int n = p.size();
        if (n < 3)
          return -1;
        double turning = 0, worst = 1;
        for (unsigned int i = 0; i < n; ++i)
          {
            const Tensor<1, 2> e1 = p[i] - p[(i + n - 1) % n];
            const Tensor<1, 2> e2 = p[(i + 1) % n] - p[i];
            const double       l  = e1.norm() * e2.norm();
            if (l == 0 || cross(e1, e2) <= 0)
              return -1;
            worst = std::min(worst, cross(e1, e2) / l);
            turning += std::atan2(cross(e1, e2), e1 * e2);
          }
        // All left turns and one full turn: a simple convex polygon.
        return std::abs(turning - 2. * M_PI) < 1e-6 ? worst : -1;
      }

      // ------------------------------------------------------------------
      // The tessellation as a planar map on the cylinder [0, L) x [y0, y1]:
      // vertices store x wrapped into [0, L); a face refers to a vertex with
      // an integer offset k, its position in the face's own frame being
      // (x + k L, y), so every face is an ordinary planar polygon.
      enum VertexFlag : unsigned int
      {
        on_bottom = 1,
        on_top    = 2,
        on_seam   = 4 // on x = 0 (= x = L)
      };

      struct MapVertex
      {
        Point<2>     p;
        unsigned int flags = 0;
        bool         alive = true;
      };

      struct Ref
      {
        unsigned int v;
        int          k;
        bool
        operator==(const Ref &o) const
        {
          return v == o.v && k == o.k;
        }
      };

      struct MapFace
      {
        unsigned int     grain;
        std::vector<Ref> v;
        bool             alive = true;
      };

      struct PlanarMap
      {
        double                 L = 0, y0 = 0, y1 = 0;
        std::vector<MapVertex> vertices;
        std::vector<MapFace>   faces;

        Point<2>
        position(const Ref &r) const
        {
          return Point<2>(vertices[r.v].p[0] + r.k * L, vertices[r.v].p[1]);
        }

        std::vector<Point<2>>
        polygon(const std::vector<Ref> &refs) const
        {
          std::vector<Point<2>> p;
          p.reserve(refs.size());
          for (const Ref &r : refs)
            p.push_back(position(r));
          return p;
        }

        /// Wrap x into [0, L): returns the wrapped x and sets the offset.
        double
        wrap(const double x, int &k) const
        {
          k        = static_cast<int>(std::floor(x / L));
          double w = x - k * L;
          if (w >= L)
            {
              w -= L;
              ++k;
            }
          if (w < 0)
            w = 0;
          return w;
        }
      };

      /// Merges points that coincide to a tolerance, periodic in x.
      class VertexMerger
      {
      public:
        VertexMerger(PlanarMap &map, const double tolerance)
          : map(map)
          , tol(tolerance)
          , n_x(std::max<long>(1, static_cast<long>(std::ceil(map.L / tol))))
        {}

        /// Id of the vertex at (x, y), x in [0, L); new if none is near.
        unsigned int
        find_or_add(const Point<2> &p, const unsigned int flags)
        {
          const long ix = std::min<long>(n_x - 1, std::floor(p[0] / tol));
          const long iy = std::floor((p[1] - map.y0) / tol);
          for (long dx = -1; dx <= 1; ++dx)
            for (long dy = -1; dy <= 1; ++dy)
              {
                const auto it = bins.find(key((ix + dx + n_x) % n_x, iy + dy));
                if (it == bins.end())
                  continue;
                for (const unsigned int v : it->second)
                  {
                    double ddx = std::abs(map.vertices[v].p[0] - p[0]);
                    ddx        = std::min(ddx, map.L - ddx);
                    if (ddx <= tol &&
                        std::abs(map.vertices[v].p[1] - p[1]) <= tol)
                      {
                        map.vertices[v].flags |= flags;
                        return v;
                      }
                  }
              }
          map.vertices.push_back({p, flags, true});
          bins[key(ix, iy)].push_back(map.vertices.size() - 1);
          return map.vertices.size() - 1;
        }

      private:
        static std::uint64_t
        key(const long ix, const long iy)
        {
          return (static_cast<std::uint64_t>(ix) << 32) ^
                 static_cast<std::uint64_t>(iy + (1L << 31));
        }

        PlanarMap                                                   &map;
        const double                                                 tol;
        const long                                                   n_x;
        std::unordered_map<std::uint64_t, std::vector<unsigned int>> bins;
      };

      /**
       * Clipped periodic Voronoi cells of @p seeds (x in [0, L),
       * y in (y0, y1)): Delaunay triangulation of the seeds, their copies at
       * x ± L and the mirror images of all of them in y = y0 and y = y1
       * (see Tessellation). Face i is the cell of seed i, in the seed's frame.
       */
      PlanarMap
      clipped_periodic_voronoi(const std::vector<Point<2>> &seeds,
                               const double                 L,
                               const double                 y0,
                               const double                 y1,
                               const double                 tol,
                               const double                 band,
                               bool                        &complete)
      {
        // Copies only of the seeds within `band` of the line they are
        // copied across: enough for the cells of the seeds if band is a few
        // grain sizes; checked below (complete = false otherwise).
        const unsigned int                                    n = seeds.size();
        std::vector<std::pair<Kernel::Point_2, unsigned int>> points;
        for (unsigned int mirror = 0; mirror < 3; ++mirror)
          for (unsigned int shift = 0; shift < 3; ++shift)
            for (unsigned int i = 0; i < n; ++i)
              {
                const Point<2> &s = seeds[i];
                if ((shift == 1 && s[0] < L - band) ||
                    (shift == 2 && s[0] > band) ||
                    (mirror == 1 && s[1] > y0 + band) ||
                    (mirror == 2 && s[1] < y1 - band))
                  continue;
                const double x = s[0] + (shift == 0 ? 0. : shift == 1 ? -L : L);
                const double y = mirror == 0 ? s[1] :
                                 mirror == 1 ? 2. * y0 - s[1] :
                                               2. * y1 - s[1];
                points.emplace_back(Kernel::Point_2(x, y),
                                    (3 * mirror + shift) * n + i);
              }
        complete = true;
        Delaunay dt;
        dt.insert(points.begin(), points.end());
        AssertThrow(dt.number_of_vertices() == points.size(),
                    ExcMessage(
                      "Polycrystal: two seed points coincide (" +
                      std::to_string(points.size() - dt.number_of_vertices()) +
                      " duplicates among the seeds and their "
                      "periodic and mirror copies)."));
        std::vector<Delaunay::Vertex_handle> central(n);
        for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end();
             ++v)
          if (v->info() < n)
            central[v->info()] = v;

        PlanarMap map;
        map.L  = L;
        map.y0 = y0;
        map.y1 = y1;
        map.faces.resize(n);
        VertexMerger merger(map, tol);
        for (unsigned int i = 0; i < n; ++i)
          {
            MapFace &face = map.faces[i];
            face.grain    = i;
            auto       fc = dt.incident_faces(central[i]);
            const auto done(fc);
            do
              {
                if (dt.is_infinite(fc))
                  {
                    complete = false;
                    return map;
                  }
                const Kernel::Point_2 c = dt.circumcenter(fc);
                double                x = c.x(), y = c.y();
                unsigned int          flags = 0;
                if (std::abs(y - y0) <= tol)
                  {
                    y = y0;
                    flags |= on_bottom;
                  }
                else if (std::abs(y - y1) <= tol)
                  {
                    y = y1;
                    flags |= on_top;
                  }
                int    k;
                double w = map.wrap(x, k);
                if (w <= tol || L - w <= tol)
                  {
                    if (w > 0.5 * L)
                      ++k;
                    w = 0;
                    flags |= on_seam;
                  }
                const Ref r{merger.find_or_add(Point<2>(w, y), flags), k};
                if (face.v.empty() || !(face.v.back() == r))
                  face.v.push_back(r);
              }
            while (++fc != done);
            while (face.v.size() > 1 && face.v.front() == face.v.back())
              face.v.pop_back();
          }

        // The cells must tile the specimen: a missing periodic or mirror
        // copy would show as overlapping cells.
        double area = 0;
        for (const MapFace &f : map.faces)
          area += polygon_area(map.polygon(f.v));
        complete = std::abs(area - L * (y1 - y0)) <= 1e-9 * L * (y1 - y0);
        return map;
      }

      /**
       * Edge collapses and vertex moves on a PlanarMap that keep every
       * changed face strictly convex, with no corner sine below sin_tol
       * unless it already was; refused otherwise. Vertices on y0, y1
       * or the seam stay on them; two vertices on different lines are not
       * merged (except into a vertex already on both).
       */
      class MapEditor
      {
      public:
        MapEditor(PlanarMap &map, const double sin_tolerance)
          : map(map)
          , sin_tol(sin_tolerance)
        {
          rebuild();
        }

        void
        rebuild()
        {
          faces_of.assign(map.vertices.size(), {});
          pieces_of_grain.clear();
          for (unsigned int f = 0; f < map.faces.size(); ++f)
            if (map.faces[f].alive)
              {
                for (const Ref &r : map.faces[f].v)
                  if (faces_of[r.v].empty() || faces_of[r.v].back() != f)
                    faces_of[r.v].push_back(f);
                ++pieces_of_grain[map.faces[f].grain];
              }
        }

        /**
         * Collapse all edges shorter than @p l_min, shortest first, until
         * none can be collapsed. A face may vanish only if
         * @p allow_vanishing and its grain keeps another piece.
         * Returns {collapsed edges, vanished faces}.
         */
        std::pair<unsigned int, unsigned int>
        collapse_short_edges(const double l_min, const bool allow_vanishing)
        {
          unsigned int n_collapsed = 0, n_vanished = 0;
          for (bool changed = true; changed;)
            {
              changed = false;
              struct Candidate
              {
                double       length;
                unsigned int face, i;
              };
              std::vector<Candidate> candidates;
              for (unsigned int f = 0; f < map.faces.size(); ++f)
                if (map.faces[f].alive)
                  {
                    const auto &v = map.faces[f].v;
                    for (unsigned int i = 0; i < v.size(); ++i)
                      {
                        const double l = map.position(v[i]).distance(
                          map.position(v[(i + 1) % v.size()]));
                        if (l < l_min)
                          candidates.push_back({l, f, i});
                      }
                  }
              std::sort(candidates.begin(),
                        candidates.end(),
                        [](const Candidate &a, const Candidate &b) {
                          return a.length < b.length ||
                                 (a.length == b.length &&
                                  (a.face < b.face ||
                                   (a.face == b.face && a.i < b.i)));
                        });
              std::vector<bool> touched(map.vertices.size(), false);
              for (const Candidate &c : candidates)
                {
                  const MapFace &f = map.faces[c.face];
                  if (!f.alive || c.i >= f.v.size())
                    continue;
                  const Ref a = f.v[c.i], b = f.v[(c.i + 1) % f.v.size()];
                  if (touched[a.v] || touched[b.v])
                    continue; // re-examined in the next sweep
                  unsigned int vanished = 0;
                  if (collapse(a, b, allow_vanishing, vanished))
                    {
                      touched[a.v] = touched[b.v] = true;
                      ++n_collapsed;
                      n_vanished += vanished;
                      changed = true;
                    }
                }
            }
          return {n_collapsed, n_vanished};
        }

        /**
         * Move vertex @p v to the seam x = 0 if it lies closer than
         * @p distance to it and has a neighbour strictly on the other side.
         */
        bool
        snap_to_seam(const unsigned int v, const double distance)
        {
          MapVertex &vertex = map.vertices[v];
          if (!vertex.alive || (vertex.flags & on_seam))
            return false;
          const double x      = vertex.p[0];
          const bool   near_0 = x < distance, near_L = map.L - x < distance;
          if (!near_0 && !near_L)
            return false;
          // In a face frame where v has offset k, the seam line is at k L
          // (near_0) or (k + 1) L (near_L). Candidate targets on the line:
          // the horizontal projection, and where the line through v and a
          // neighbour meets it (moving v along that edge leaves the corner
          // at the neighbour unchanged).
          bool                crossing = false;
          std::vector<double> targets  = {vertex.p[1]};
          for (const unsigned int f : faces_of[v])
            {
              const auto &refs = map.faces[f].v;
              for (unsigned int i = 0; i < refs.size(); ++i)
                if (refs[i].v == v)
                  {
                    const double line = (refs[i].k + (near_L ? 1 : 0)) * map.L;
                    const Point<2> pv = map.position(refs[i]);
                    for (const Ref &nb :
                         {refs[(i + 1) % refs.size()],
                          refs[(i + refs.size() - 1) % refs.size()]})
                      {
                        const Point<2> pn = map.position(nb);
                        if (near_0 ? pn[0] < line : pn[0] > line)
                          crossing = true;
                        if (pn[0] != pv[0])
                          {
                            const double y = pv[1] + (line - pv[0]) *
                                                       (pn[1] - pv[1]) /
                                                       (pn[0] - pv[0]);
                            if (std::abs(y - pv[1]) < 2 * distance)
                              targets.push_back(y);
                          }
                      }
                  }
            }
          if (!crossing)
            return false;
          std::vector<std::vector<Ref>> new_faces;
          for (const unsigned int f : faces_of[v])
            {
              std::vector<Ref> refs = map.faces[f].v;
              for (Ref &r : refs)
                if (r.v == v && near_L)
                  ++r.k;
              new_faces.push_back(refs);
            }
          double before = 1;
          for (const unsigned int f : faces_of[v])
            before =
              std::min(before, min_corner_sine(map.polygon(map.faces[f].v)));
          const Point<2> old_p = vertex.p;
          double         best  = -2;
          Point<2>       best_p;
          for (const double y : targets)
            {
              if ((vertex.flags & on_bottom && y != map.y0) ||
                  (vertex.flags & on_top && y != map.y1) || y < map.y0 ||
                  y > map.y1)
                continue;
              vertex.p     = Point<2>(0., y);
              double after = 1;
              for (const auto &refs : new_faces)
                after = std::min(after, min_corner_sine(map.polygon(refs)));
              if (acceptable(before, after) && after > best)
                {
                  best   = after;
                  best_p = vertex.p;
                }
            }
          if (best == -2)
            {
              vertex.p = old_p;
              return false;
            }
          vertex.p = best_p;
          vertex.flags |= on_seam;
          for (unsigned int j = 0; j < faces_of[v].size(); ++j)
            map.faces[faces_of[v][j]].v = new_faces[j];
          return true;
        }

      private:
        /// A change is accepted if the changed faces stay strictly convex and
        /// their worst corner does not get worse than sin_tol, or than it was.
        bool
        acceptable(const double before, const double after) const
        {
          return after > 0 && after >= std::min(before, sin_tol);
        }

        /// Merge the end points of edge (a, b), offsets in one face's frame,
        /// into b's id.
        bool
        collapse(const Ref     a,
                 const Ref     b,
                 const bool    allow_vanishing,
                 unsigned int &n_vanished)
        {
          const unsigned int u = a.v, v = b.v;
          const unsigned int fu = map.vertices[u].flags,
                             fv = map.vertices[v].flags;
          const Point<2> pu = map.position(a), pv = map.position(b);
          Point<2>       p;
          if (fu == fv)
            {
              if ((fu & on_seam) && (fu & (on_bottom | on_top)))
                return false; // two distinct corners
              p = Point<2>(0.5 * (pu[0] + pv[0]), 0.5 * (pu[1] + pv[1]));
              if (fu & on_bottom)
                p[1] = map.y0;
              if (fu & on_top)
                p[1] = map.y1;
              if (fu & on_seam)
                p[0] = pu[0];
            }
          else if ((fu & fv) == fu)
            p = pv;
          else if ((fu & fv) == fv)
            p = pu;
          else
            return false;
          int          n0;
          const double w = (fu | fv) & on_seam ? 0. : map.wrap(p[0], n0);
          if ((fu | fv) & on_seam)
            n0 = static_cast<int>(std::lround(p[0] / map.L));

          // The merged vertex keeps id v; in a face frame shifted by s from
          // f0's, u had offset a.k + s and v had b.k + s.
          std::vector<unsigned int> changed = faces_of[u];
          for (const unsigned int f : faces_of[v])
            if (std::find(changed.begin(), changed.end(), f) == changed.end())
              changed.push_back(f);
          std::vector<std::vector<Ref>>        new_faces;
          std::vector<bool>                    vanishes;
          std::map<unsigned int, unsigned int> lost_pieces;
          double                               before = 1, after = 1;
          for (const unsigned int f : changed)
            before =
              std::min(before, min_corner_sine(map.polygon(map.faces[f].v)));
          const MapVertex old_v = map.vertices[v];
          map.vertices[v].p     = Point<2>(w, p[1]);
          bool ok               = true;
          for (const unsigned int f : changed)
            {
              std::vector<Ref> refs;
              for (const Ref &r : map.faces[f].v)
                {
                  Ref nr = r;
                  if (r.v == u)
                    nr = {v, r.k - a.k + n0};
                  else if (r.v == v)
                    nr = {v, r.k - b.k + n0};
                  if (refs.empty() || !(refs.back() == nr))
                    refs.push_back(nr);
                }
              while (refs.size() > 1 && refs.front() == refs.back())
                refs.pop_back();
              unsigned int count = 0;
              for (const Ref &r : refs)
                count += (r.v == v);
              if (refs.size() < 3)
                {
                  vanishes.push_back(true);
                  ++lost_pieces[map.faces[f].grain];
                }
              else
                {
                  vanishes.push_back(false);
                  ok    = ok && count == 1;
                  after = std::min(after, min_corner_sine(map.polygon(refs)));
                }
              new_faces.push_back(refs);
            }
          for (const auto &[grain, lost] : lost_pieces)
            ok = ok && allow_vanishing && pieces_of_grain[grain] > lost;
          if (!ok || !acceptable(before, after))
            {
              map.vertices[v] = old_v;
              return false;
            }
          map.vertices[v].flags |= map.vertices[u].flags;
          map.vertices[u].alive = false;
          std::vector<unsigned int> faces_of_v;
          for (unsigned int j = 0; j < changed.size(); ++j)
            {
              MapFace &f = map.faces[changed[j]];
              if (vanishes[j])
                {
                  // Its other vertex loses the face.
                  for (const Ref &r : new_faces[j])
                    if (r.v != v)
                      {
                        auto &list = faces_of[r.v];
                        list.erase(std::remove(list.begin(),
                                               list.end(),
                                               changed[j]),
                                   list.end());
                      }
                  f.alive = false;
                  f.v.clear();
                  --pieces_of_grain[f.grain];
                  ++n_vanished;
                }
              else
                {
                  f.v = new_faces[j];
                  faces_of_v.push_back(changed[j]);
                }
            }
          faces_of[v] = faces_of_v;
          faces_of[u].clear();
          return true;
        }

        PlanarMap                             &map;
        const double                           sin_tol;
        std::vector<std::vector<unsigned int>> faces_of;
        std::map<unsigned int, unsigned int>   pieces_of_grain;
      };

      /**
       * Split every face that crosses a seam line x = j L of its frame into
       * the part left and the part right of it, with a new vertex where an
       * edge crosses (computed once per edge, so both faces of the edge get
       * the same point), and shift every face's frame so it lies in [0, L].
       */
      void
      cut_at_seam(PlanarMap &map)
      {
        const double L = map.L;
        std::map<std::tuple<unsigned int, unsigned int, int>, unsigned int>
                             crossing;
        std::vector<MapFace> result;
        for (const MapFace &face : map.faces)
          {
            if (!face.alive)
              continue;
            const auto p    = map.polygon(face.v);
            double     xmin = p[0][0], xmax = p[0][0];
            for (const auto &q : p)
              {
                xmin = std::min(xmin, q[0]);
                xmax = std::max(xmax, q[0]);
              }
            std::vector<int> lines;
            for (int j = static_cast<int>(std::ceil(xmin / L));
                 j <= static_cast<int>(std::floor(xmax / L));
                 ++j)
              if (xmin < j * L && j * L < xmax)
                lines.push_back(j);
            AssertThrow(lines.size() <= 1,
                        ExcMessage("Polycrystal: a grain is wider than the "
                                   "periodic cell; increase Geometry/Stack/"
                                   "Width or decrease the grain size."));
            if (lines.empty())
              {
                MapFace   f = face;
                const int j =
                  static_cast<int>(std::floor(0.5 * (xmin + xmax) / L));
                for (Ref &r : f.v)
                  r.k -= j;
                result.push_back(f);
                continue;
              }
            const int    j = lines[0];
            const double X = j * L;
            MapFace left{face.grain, {}, true}, right{face.grain, {}, true};
            const unsigned n    = face.v.size();
            auto           side = [&](const unsigned int i) {
              return p[i][0] < X ? -1 : (p[i][0] > X ? 1 : 0);
            };
            for (unsigned int i = 0; i < n; ++i)
              {
                const int si = side(i), sn = side((i + 1) % n);
                if (si <= 0)
                  left.v.push_back(face.v[i]);
                if (si >= 0)
                  right.v.push_back(face.v[i]);
                if (si * sn < 0)
                  {
                    Ref a = face.v[i], b = face.v[(i + 1) % n];
                    if (b.v < a.v)
                      std::swap(a, b);
                    const int  dk  = b.k - a.k;
                    const auto key = std::make_tuple(a.v, b.v, dk);
                    auto       it  = crossing.find(key);
                    if (it == crossing.end())
                      {
                        // canonical frame: a at offset 0
                        const Point<2>     pa = map.vertices[a.v].p;
                        const Point<2>     pb(map.vertices[b.v].p[0] + dk * L,
                                          map.vertices[b.v].p[1]);
                        const double       line = (j - a.k) * L;
                        const unsigned int common =
                          map.vertices[a.v].flags & map.vertices[b.v].flags;
                        double y = pa[1] + (line - pa[0]) * (pb[1] - pa[1]) /
                                             (pb[0] - pa[0]);
                        if (common & on_bottom)
                          y = map.y0;
                        if (common & on_top)
                          y = map.y1;
                        map.vertices.push_back(
                          {Point<2>(0., y),
                           on_seam | (common & (on_bottom | on_top)),
                           true});
                        it =
                          crossing.emplace(key, map.vertices.size() - 1).first;
                      }
                    left.v.push_back({it->second, j});
                    right.v.push_back({it->second, j});
                  }
              }
            for (Ref &r : left.v)
              r.k -= j - 1;
            for (Ref &r : right.v)
              r.k -= j;
            for (MapFace *piece : {&left, &right})
              if (piece->v.size() >= 3 &&
                  polygon_area(map.polygon(piece->v)) > 0)
                result.push_back(*piece);
          }
        map.faces = result;
      }

      /**
       * Boundary points of the centroid split of a convex polygon: every
       * corner, and the midpoint of each edge with no spoke corner at either
       * end. Spoke corners and midpoints are "shared" (joined to the
       * centroid), the other corners are quad corners; segment_edge[j] is the
       * polygon edge that holds (b_j, b_j+1).
       */
      void
      star_boundary(const std::vector<Point<2>> &polygon,
                    const std::vector<bool>     &spoke,
                    std::vector<Point<2>>       &points,
                    std::vector<bool>           &shared,
                    std::vector<unsigned int>   &segment_edge)
      {
        const unsigned int n = polygon.size();
        points.clear();
        shared.clear();
        segment_edge.clear();
        for (unsigned int i = 0; i < n; ++i)
          {
            const Point<2> &a = polygon[i], &b = polygon[(i + 1) % n];
            points.push_back(a);
            shared.push_back(spoke[i]);
            segment_edge.push_back(i);
            if (!spoke[i] && !spoke[(i + 1) % n])
              {
                // a + b = b + a bitwise: both sides get the same point
                points.emplace_back(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
                shared.push_back(true);
                segment_edge.push_back(i);
              }
          }
      }

      /// Smallest corner sine of the quads of the centroid split of
      /// @p polygon with spoke corners @p spoke.
      double
      star_min_corner_sine(const std::vector<Point<2>> &polygon,
                           const std::vector<bool>     &spoke)
      {
        std::vector<Point<2>>     b;
        std::vector<bool>         shared;
        std::vector<unsigned int> segment_edge;
        star_boundary(polygon, spoke, b, shared, segment_edge);
        const Point<2>     c     = polygon_centroid(polygon);
        const unsigned int m     = b.size();
        double             worst = 1;
        for (unsigned int j = 0; j < m; ++j)
          if (!shared[j])
            {
              const std::array<Point<2>, 4> q = {
                {c, b[(j + m - 1) % m], b[j], b[(j + 1) % m]}};
              for (unsigned int k = 0; k < 4; ++k)
                {
                  const Tensor<1, 2> e0 = q[k] - q[(k + 3) % 4];
                  const Tensor<1, 2> e1 = q[(k + 1) % 4] - q[k];
                  const double       l  = e0.norm() * e1.norm();
                  worst = std::min(worst, l > 0 ? cross(e0, e1) / l : -1.);
                }
            }
        return worst;
      }

      /**
       * Vertices at which some face has an interior angle above 180° minus
       * @p max_turn (radians): the quads of the centroid split would have
       * that angle as a corner. Such a vertex gets no edge midpoints on its
       * edges, so that it becomes an end of a spoke in every face around it
       * and its angle is split in two (see make_polycrystal_mesh). Two
       * vertices joined by an edge cannot both be marked (the boundary
       * points of a face must alternate between spoke ends and quad
       * corners); the straightest go first.
       */
      std::vector<bool>
      mark_spoke_vertices(const PlanarMap &map, const double max_turn)
      {
        const unsigned int  n = map.vertices.size();
        std::vector<double> turn(n, std::numeric_limits<double>::max());
        std::vector<std::vector<unsigned int>> neighbours(n);
        for (const MapFace &f : map.faces)
          if (f.alive)
            {
              const auto         p = map.polygon(f.v);
              const unsigned int m = p.size();
              for (unsigned int i = 0; i < m; ++i)
                {
                  const Tensor<1, 2> e0 = p[i] - p[(i + m - 1) % m];
                  const Tensor<1, 2> e1 = p[(i + 1) % m] - p[i];
                  const unsigned int v  = f.v[i].v;
                  turn[v] =
                    std::min(turn[v], std::atan2(cross(e0, e1), e0 * e1));
                  neighbours[v].push_back(f.v[(i + 1) % m].v);
                  neighbours[f.v[(i + 1) % m].v].push_back(v);
                }
            }
        std::vector<unsigned int> candidates;
        for (unsigned int v = 0; v < n; ++v)
          if (map.vertices[v].alive && turn[v] < max_turn)
            candidates.push_back(v);
        std::sort(candidates.begin(),
                  candidates.end(),
                  [&](const unsigned int a, const unsigned int b) {
                    return turn[a] < turn[b] || (turn[a] == turn[b] && a < b);
                  });
        std::vector<std::vector<unsigned int>> faces_of(n);
        for (unsigned int f = 0; f < map.faces.size(); ++f)
          if (map.faces[f].alive)
            for (const Ref &r : map.faces[f].v)
              faces_of[r.v].push_back(f);
        std::vector<bool> marked(n, false);
        const auto        face_sine = [&](const unsigned int f) {
          std::vector<bool> spoke;
          for (const Ref &r : map.faces[f].v)
            spoke.push_back(marked[r.v]);
          return star_min_corner_sine(map.polygon(map.faces[f].v), spoke);
        };
        for (const unsigned int v : candidates)
          if (std::none_of(neighbours[v].begin(),
                           neighbours[v].end(),
                           [&](const unsigned int w) { return marked[w]; }))
            {
              // keep the mark only if it makes the worst quad around v better
              double before = 1, after = 1;
              for (const unsigned int f : faces_of[v])
                before = std::min(before, face_sine(f));
              marked[v] = true;
              for (const unsigned int f : faces_of[v])
                after = std::min(after, face_sine(f));
              marked[v] = after > before;
            }
        return marked;
      }

      /// Position of (x, y) in [0,1)^2 along a Hilbert curve of order 16.
      std::uint64_t
      hilbert_index(double x, double y)
      {
        const std::uint32_t n  = 1u << 16;
        std::uint32_t       ix = std::min<std::uint32_t>(n - 1, x * n),
                      iy       = std::min<std::uint32_t>(n - 1, y * n);
        std::uint64_t d        = 0;
        for (std::uint32_t s = n / 2; s > 0; s /= 2)
          {
            const std::uint32_t rx = (ix & s) > 0, ry = (iy & s) > 0;
            d += static_cast<std::uint64_t>(s) * s * ((3 * rx) ^ ry);
            if (ry == 0)
              {
                if (rx == 1)
                  {
                    ix = n - 1 - ix;
                    iy = n - 1 - iy;
                  }
                std::swap(ix, iy);
              }
          }
        return d;
      }

      /// The "split triangles" mesh of the tessellation (doc/polycrystal.md):
      /// every edge of a piece split into segments of about @p side
      /// (split_segment, the same points on both sides of a grain boundary
      /// and of x = 0/L), the piece triangulated with triangles of that
      /// side, and each triangle (p, q, r) split into three quads by its
      /// centroid c and edge midpoints: the quad of corner p is c, m_rp, p,
      /// m_pq counter-clockwise, deal.II order {c, m_rp, m_pq, p}. Every line
      /// then points from the centroid to a midpoint or from a midpoint to a
      /// corner, in both cells that share it, so the two faces of a
      /// grain-boundary or periodic pair have the same orientation (as in
      /// the split-grains mesh).
      void
      split_triangles(const Tessellation                   &tessellation,
                      const double                          side,
                      PolycrystalMesh                      &mesh,
                      std::vector<std::array<Point<2>, 4>> &quads)
      {
        for (const Tessellation::Piece &piece : tessellation.pieces)
          {
            std::vector<Point<2>>           boundary;
            std::vector<types::boundary_id> segment_id;
            const unsigned int              m = piece.polygon.size();
            for (unsigned int i = 0; i < m; ++i)
              for (const Point<2> &p : split_segment(piece.polygon[i],
                                                     piece.polygon[(i + 1) % m],
                                                     side))
                {
                  boundary.push_back(p);
                  segment_id.push_back(piece.edge_id[i]);
                }
            const PolygonTriangulation t =
              triangulate_convex_polygon(boundary, side);
            const unsigned int nb   = boundary.size();
            const unsigned int base = mesh.vertices.size();
            mesh.vertices.insert(mesh.vertices.end(),
                                 t.points.begin(),
                                 t.points.end());
            // One midpoint vertex per triangle edge of the piece.
            std::map<std::pair<unsigned int, unsigned int>, unsigned int> mid;
            const auto midpoint = [&](const unsigned int i, const unsigned int j) {
              const auto key = std::minmax(i, j);
              const auto it  = mid.find(key);
              if (it != mid.end())
                return it->second;
              const unsigned int v = mesh.vertices.size();
              mesh.vertices.push_back(0.5 * (t.points[i] + t.points[j]));
              mid.emplace(key, v);
              return v;
            };
            for (const auto &tri : t.triangles)
              {
                const unsigned int c = mesh.vertices.size();
                mesh.vertices.push_back(
                  (1. / 3.) *
                  (t.points[tri[0]] + t.points[tri[1]] + t.points[tri[2]]));
                for (unsigned int k = 0; k < 3; ++k)
                  {
                    const unsigned int p = tri[k], q = tri[(k + 1) % 3],
                                       r = tri[(k + 2) % 3];
                    const unsigned int m_pq = midpoint(p, q),
                                       m_rp = midpoint(r, p);
                    quads.push_back(
                      mesh.add_cell({c, m_rp, m_pq, base + p}, piece.grain));
                    // The boundary segment p → q (boundary points are
                    // consecutive counter-clockwise) gives two lines, each
                    // from the midpoint to its corner.
                    if (p < nb && q < nb && q == (p + 1) % nb)
                      for (const unsigned int corner : {p, q})
                        {
                          CellData<1> line;
                          line.vertices    = {m_pq, base + corner};
                          line.boundary_id = segment_id[p];
                          mesh.boundary.boundary_lines.push_back(line);
                        }
                  }
              }
          }
      }
    } // namespace

    std::vector<Point<2>>
    read_seeds_file(const std::string &file_name)
    {
      std::ifstream in(file_name);
      AssertThrow(in,
                  ExcMessage("Geometry/Polycrystal/Seeds file: cannot open '" +
                             file_name + "'."));
      std::vector<Point<2>> seeds;
      std::string           line;
      for (unsigned int number = 1; std::getline(in, line); ++number)
        {
          line = line.substr(0, line.find('#'));
          std::istringstream s(line);
          double             x, y;
          if (!(s >> x))
            {
              AssertThrow(line.find_first_not_of(" \t\r") == std::string::npos,
                          ExcMessage(
                            "Geometry/Polycrystal/Seeds file '" + file_name +
                            "', line " + std::to_string(number) +
                            ": expected 'x y' in µm, got '" + line + "'."));
              continue;
            }
          std::string rest;
          AssertThrow((s >> y) && !(s >> rest),
                      ExcMessage(
                        "Geometry/Polycrystal/Seeds file '" + file_name +
                        "', line " + std::to_string(number) +
                        ": expected 'x y' in µm, got '" + line + "'."));
          seeds.emplace_back(x, y);
        }
      AssertThrow(!seeds.empty(),
                  ExcMessage("Geometry/Polycrystal/Seeds file '" + file_name +
                             "' holds no seed."));
      return seeds;
    }

    Tessellation
    make_tessellation(const PolycrystalParameters &prm,
                      const double                 L,
                      const double                 y0,
                      const double                 H)
    {
      prm.check();
      const double y1 = y0 + H;
      Tessellation result;
      result.width  = L;
      result.bottom = y0;
      result.height = H;

      std::vector<Point<2>> seeds;
      if (prm.seeds_file.empty())
        {
          const double       d = 1e-6 * prm.mean_grain_size_um;
          const unsigned int n = std::max(1., std::round(L * H / (d * d)));
          result.requested_grain_size = d;
          std::mt19937_64 generator(prm.seed);
          for (unsigned int i = 0; i < n; ++i)
            {
              const double u = unit_open(generator());
              const double v = unit_open(generator());
              seeds.emplace_back(L * u, y0 + H * v);
            }
        }
      else
        for (const Point<2> &s : read_seeds_file(prm.seeds_file))
          {
            AssertThrow(s[0] >= 0 && 1e-6 * s[0] < L && s[1] > 0 &&
                          1e-6 * s[1] < H,
                        ExcMessage("Geometry/Polycrystal/Seeds file '" +
                                   prm.seeds_file + "': the seed (" +
                                   std::to_string(s[0]) + ", " +
                                   std::to_string(s[1]) +
                                   ") µm lies outside the specimen [0, L) x "
                                   "(0, H)."));
            seeds.emplace_back(1e-6 * s[0], y0 + 1e-6 * s[1]);
          }
      const unsigned int n         = seeds.size();
      const double       d_nominal = std::sqrt(L * H / n);
      // Voronoi vertices closer than this are one vertex (cocircular seeds
      // and the mirror images give such duplicates at round-off distance);
      // not a tuning parameter.
      const double tol = 1e-9 * d_nominal;

      PlanarMap map;
      // Periodic and mirror copies only within 8 d of their line: a cell's
      // Delaunay neighbours are a few d away; if not, the tiling check fails
      // and all copies are used. Only a matter of speed.
      double band = 8. * d_nominal;
      // Lloyd steps; a seed whose cell crosses x = 0 is held on that line
      // (moved to the projection of its centroid, the constrained Lloyd
      // step), so that the line cuts such grains through their middle and
      // leaves no thin sliver on either side. After the requested steps,
      // up to as many more are made while some cell crosses x = 0 with its
      // seed off the line.
      for (unsigned int it = 0;; ++it)
        {
          bool complete;
          map = clipped_periodic_voronoi(seeds, L, y0, y1, tol, band, complete);
          if (!complete)
            {
              band = std::numeric_limits<double>::infinity();
              map =
                clipped_periodic_voronoi(seeds, L, y0, y1, tol, band, complete);
              AssertThrow(complete,
                          ExcMessage("Polycrystal: the Voronoi cells do not "
                                     "tile the specimen (internal error)."));
            }
          std::vector<Point<2>> next(n);
          bool                  consistent = true;
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto     polygon = map.polygon(map.faces[i].v);
              const Point<2> c       = polygon_centroid(polygon);
              double         xmin = c[0], xmax = c[0];
              for (const Point<2> &p : polygon)
                {
                  xmin = std::min(xmin, p[0]);
                  xmax = std::max(xmax, p[0]);
                }
              const double line    = std::round(c[0] / L) * L;
              const bool   crosses = xmin < line && line < xmax;
              consistent = consistent && (!crosses || seeds[i][0] == 0);
              int k;
              next[i] = Point<2>(crosses ? 0. : map.wrap(c[0], k), c[1]);
            }
          if (it >= prm.lloyd_iterations &&
              (prm.lloyd_iterations == 0 || consistent ||
               it == 2 * prm.lloyd_iterations))
            break;
          if (it >= prm.lloyd_iterations)
            ++result.n_extra_lloyd_iterations;
          seeds = next;
        }

      // Regularization: short edges, then the seam, then the seam's edges.
      const double l_min =
        prm.min_edge_length_ratio * 1e-6 * prm.element_size_um;
      // Collapses and moves may not turn a grain corner beyond 178.9°
      // (sine 0.02) unless it already was: the spoke corners of step 5 split
      // such corners, only a straight corner cannot be split.
      const double sin_tol = 0.02;
      if (l_min > 0)
        {
          MapEditor editor(map, sin_tol);
          const auto [collapsed, vanished] =
            editor.collapse_short_edges(l_min, false);
          result.n_collapsed_edges += collapsed;
          result.n_vanished_pieces += vanished;
          for (unsigned int v = 0; v < map.vertices.size(); ++v)
            result.n_snapped_vertices += editor.snap_to_seam(v, 0.5 * l_min);
        }
      cut_at_seam(map);
      if (l_min > 0)
        {
          MapEditor editor(map, sin_tol);
          const auto [collapsed, vanished] =
            editor.collapse_short_edges(l_min, true);
          result.n_collapsed_edges += collapsed;
          result.n_vanished_pieces += vanished;
        }

      const std::vector<bool> spoke =
        mark_spoke_vertices(map, 20. * M_PI / 180.); // corners above 160°

      // Pieces in Hilbert order of their centroids; grains numbered in order
      // of first appearance.
      struct Ordered
      {
        std::uint64_t key;
        unsigned int  face;
      };
      std::vector<Ordered> order;
      for (unsigned int f = 0; f < map.faces.size(); ++f)
        if (map.faces[f].alive)
          {
            const Point<2> c = polygon_centroid(map.polygon(map.faces[f].v));
            order.push_back({hilbert_index(c[0] / L, (c[1] - y0) / H), f});
          }
      std::sort(order.begin(),
                order.end(),
                [](const Ordered &a, const Ordered &b) {
                  return a.key < b.key || (a.key == b.key && a.face < b.face);
                });
      std::vector<unsigned int> new_id(n, numbers::invalid_unsigned_int);
      unsigned int              n_grains = 0;
      for (const Ordered &o : order)
        {
          const unsigned int g = map.faces[o.face].grain;
          if (new_id[g] == numbers::invalid_unsigned_int)
            {
              new_id[g] = n_grains++;
              result.seeds.push_back(seeds[g]);
            }
        }
      result.n_grains = n_grains;

      // Edges lying on x = 0 / x = L, by their two vertex ids, to find the
      // grains on either side.
      std::map<std::pair<unsigned int, unsigned int>, std::vector<unsigned int>>
             seam_edges;
      double shortest = std::numeric_limits<double>::max(), gb_twice = 0;
      for (const Ordered &o : order)
        {
          const MapFace      &f = map.faces[o.face];
          Tessellation::Piece piece;
          piece.grain          = new_id[f.grain];
          piece.polygon        = map.polygon(f.v);
          const unsigned int m = f.v.size();
          for (unsigned int i = 0; i < m; ++i)
            {
              const Ref         &a = f.v[i], &b = f.v[(i + 1) % m];
              const unsigned int common =
                map.vertices[a.v].flags & map.vertices[b.v].flags;
              const Point<2> pa     = piece.polygon[i],
                             pb     = piece.polygon[(i + 1) % m];
              types::boundary_id id = grain_boundary_id;
              if ((common & on_seam) && pa[0] == pb[0])
                {
                  id = pa[0] == 0 ? BoundaryId::left : BoundaryId::right;
                  seam_edges[std::minmax(a.v, b.v)].push_back(piece.grain);
                }
              else if (common & on_bottom)
                id = BoundaryId::bottom;
              else if (common & on_top)
                id = BoundaryId::top;
              else
                gb_twice += pa.distance(pb);
              piece.edge_id.push_back(id);
              piece.spoke_corner.push_back(spoke[a.v]);
              result.n_spoke_vertices += spoke[a.v];
              shortest = std::min(shortest, pa.distance(pb));
            }
          result.pieces.push_back(piece);
        }
      double gb_on_seam = 0;
      for (const auto &[edge, grains] : seam_edges)
        {
          AssertThrow(grains.size() == 2, ExcInternalError());
          if (grains[0] != grains[1])
            gb_on_seam +=
              map.vertices[edge.first].p.distance(map.vertices[edge.second].p);
        }
      result.grain_boundary_length = 0.5 * gb_twice + gb_on_seam;
      result.shortest_edge         = shortest;
      result.measured_grain_size   = std::sqrt(L * H / n_grains);
      result.mean_intercept_length =
        M_PI * L * H / (2. * result.grain_boundary_length);
      return result;
    }

    std::array<Point<2>, 4>
    PolycrystalMesh::add_cell(const std::array<unsigned int, 4> &v,
                              const unsigned int                 grain)
    {
      CellData<2> cell;
      cell.vertices    = {v[0], v[1], v[2], v[3]};
      cell.material_id = Body::specimen;
      cells.push_back(cell);
      grain_of_cell.push_back(grain);
      return {{vertices[v[0]], vertices[v[1]], vertices[v[2]], vertices[v[3]]}};
    }

    double
    quad_shape_quality(const std::array<Point<2>, 4> &c)
    {
      // counter-clockwise: 0, 1, 3, 2
      const std::array<Point<2>, 4> p    = {{c[0], c[1], c[3], c[2]}};
      double                        area = 0, perimeter = 0;
      for (unsigned int i = 0; i < 4; ++i)
        {
          area += 0.5 * cross(p[i] - p[0], p[(i + 1) % 4] - p[0]);
          perimeter += (p[(i + 1) % 4] - p[i]).norm();
        }
      return perimeter > 0 ? 16. * area / (perimeter * perimeter) : 0.;
    }

    ShapeQuality
    shape_quality(const std::vector<std::array<Point<2>, 4>> &quads)
    {
      ShapeQuality q;
      q.n_cells         = quads.size();
      q.min             = std::numeric_limits<double>::max();
      q.min_corner_sine = std::numeric_limits<double>::max();
      q.min_edge        = std::numeric_limits<double>::max();
      double sum = 0, sum_h = 0;
      for (const auto &c : quads)
        {
          // counter-clockwise: 0, 1, 3, 2
          const std::array<Point<2>, 4> p         = {{c[0], c[1], c[3], c[2]}};
          double                        perimeter = 0;
          for (unsigned int i = 0; i < 4; ++i)
            {
              const Tensor<1, 2> e1 = p[(i + 1) % 4] - p[i];
              const Tensor<1, 2> e0 = p[i] - p[(i + 3) % 4];
              perimeter += e1.norm();
              q.min_edge = std::min(q.min_edge, e1.norm());
              q.max_edge = std::max(q.max_edge, e1.norm());
              // Jacobian determinant at corner i over the edge lengths.
              const double l = e1.norm() * e0.norm();
              q.min_corner_sine =
                std::min(q.min_corner_sine, l > 0 ? cross(e0, e1) / l : 0.);
            }
          const double qs = quad_shape_quality(c);
          q.min           = std::min(q.min, qs);
          sum += qs;
          sum_h += perimeter / 4.;
          q.max_h = std::max(q.max_h, perimeter / 4.);
        }
      if (q.n_cells > 0)
        {
          q.mean   = sum / q.n_cells;
          q.mean_h = sum_h / q.n_cells;
        }
      return q;
    }

    ShapeQuality
    shape_quality(const Triangulation<2> &tria)
    {
      std::vector<std::array<Point<2>, 4>> quads;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          quads.push_back({{cell->vertex(0),
                            cell->vertex(1),
                            cell->vertex(2),
                            cell->vertex(3)}});
      ShapeQuality   q    = shape_quality(quads);
      const MPI_Comm comm = tria.get_communicator();
      if (Utilities::MPI::n_mpi_processes(comm) > 1)
        {
          const double sum   = Utilities::MPI::sum(q.mean * q.n_cells, comm);
          const double sum_h = Utilities::MPI::sum(q.mean_h * q.n_cells, comm);
          q.n_cells          = Utilities::MPI::sum(q.n_cells, comm);
          q.min              = Utilities::MPI::min(q.min, comm);
          q.min_corner_sine  = Utilities::MPI::min(q.min_corner_sine, comm);
          q.min_edge         = Utilities::MPI::min(q.min_edge, comm);
          q.max_edge         = Utilities::MPI::max(q.max_edge, comm);
          q.max_h            = Utilities::MPI::max(q.max_h, comm);
          q.mean             = sum / q.n_cells;
          q.mean_h           = sum_h / q.n_cells;
        }
      return q;
    }

    PolycrystalMesh
    make_polycrystal_mesh(const Tessellation          &tessellation,
                          const PolycrystalParameters &prm)
    {
      PolycrystalMesh mesh;
      mesh.n_grains = tessellation.n_grains;
      std::vector<std::array<Point<2>, 4>> quads;
      if (prm.mesh_algorithm == "split triangles")
        split_triangles(tessellation,
                        triangle_side_over_element_size * 1e-6 *
                          prm.element_size_um,
                        mesh,
                        quads);
      else
      for (const Tessellation::Piece &piece : tessellation.pieces)
        {
          // Boundary points (star_boundary): spoke ends ("shared": joined to
          // the centroid) and quad corners alternate, so each quad is
          // centroid, shared point, corner, shared point, counter-clockwise.
          const unsigned int        base = mesh.vertices.size();
          std::vector<Point<2>>     b;
          std::vector<bool>         shared;
          std::vector<unsigned int> segment_edge;
          star_boundary(
            piece.polygon, piece.spoke_corner, b, shared, segment_edge);
          mesh.vertices.push_back(polygon_centroid(piece.polygon));
          mesh.vertices.insert(mesh.vertices.end(), b.begin(), b.end());
          const unsigned int m = shared.size();
          for (unsigned int j = 0; j < m; ++j)
            AssertThrow(shared[j] != shared[(j + 1) % m], ExcInternalError());
          for (unsigned int j = 0; j < m; ++j)
            if (!shared[j])
              {
                const unsigned int prev = (j + m - 1) % m, next = (j + 1) % m;
                // counter-clockwise C, b_prev, b_j, b_next; deal.II order
                // 0 = C, 1 = b_prev, 2 = b_next, 3 = b_j
                quads.push_back(mesh.add_cell(
                  {base, base + 1 + prev, base + 1 + next, base + 1 + j},
                  piece.grain));
                // lines 1 = (b_prev, b_j) and 3 = (b_next, b_j): both point
                // to the quad corner, on whichever side of the edge
                for (const auto &[from, edge] :
                     {std::make_pair(prev, segment_edge[prev]),
                      std::make_pair(next, segment_edge[j])})
                  {
                    CellData<1> line;
                    line.vertices    = {base + 1 + from, base + 1 + j};
                    line.boundary_id = piece.edge_id[edge];
                    mesh.boundary.boundary_lines.push_back(line);
                  }
              }
        }
      mesh.quality   = shape_quality(quads);
      const double h = 1e-6 * prm.element_size_um;
      // The split-triangles cells are already at their size (mean h_k ≈ h,
      // a few above it); the split-grains cells are refined until none is.
      while (prm.mesh_algorithm == "split grains" &&
             mesh.quality.max_h / std::pow(2., mesh.global_refinements) > h)
        ++mesh.global_refinements;

      // The cells after global_refinements uniform refinements: with straight
      // edges (FlatManifold) the children are the images of the dyadic
      // sub-squares under the bilinear map of the coarse cell.
      {
        const unsigned int                   s = 1u << mesh.global_refinements;
        std::vector<std::array<Point<2>, 4>> children;
        children.reserve(quads.size() * s * s);
        for (const auto &q : quads)
          {
            const auto X = [&](const double u, const double v) {
              return Point<2>((1 - u) * (1 - v) * q[0][0] +
                                u * (1 - v) * q[1][0] + (1 - u) * v * q[2][0] +
                                u * v * q[3][0],
                              (1 - u) * (1 - v) * q[0][1] +
                                u * (1 - v) * q[1][1] + (1 - u) * v * q[2][1] +
                                u * v * q[3][1]);
            };
            for (unsigned int i = 0; i < s; ++i)
              for (unsigned int j = 0; j < s; ++j)
                children.push_back({{X(double(i) / s, double(j) / s),
                                     X(double(i + 1) / s, double(j) / s),
                                     X(double(i) / s, double(j + 1) / s),
                                     X(double(i + 1) / s, double(j + 1) / s)}});
          }
        mesh.refined_quality = shape_quality(children);
      }

      AssertThrow(mesh.quality.min_corner_sine > 0,
                  ExcMessage("Polycrystal mesh: a cell has a non-positive "
                             "Jacobian at a vertex (smallest corner sine " +
                             std::to_string(mesh.quality.min_corner_sine) +
                             "); the grains are not convex."));
      const double worst = std::min(mesh.quality.min, mesh.refined_quality.min);
      AssertThrow(worst >= prm.min_shape_quality,
                  ExcMessage(
                    "Geometry/Polycrystal/Minimum shape quality = " +
                    std::to_string(prm.min_shape_quality) +
                    ": the polycrystal mesh has cells down to Q_shape = " +
                    std::to_string(worst) + " (Eq. 7 with C = 16; coarse min " +
                    std::to_string(mesh.quality.min) + ", mean " +
                    std::to_string(mesh.quality.mean) + "; after " +
                    std::to_string(mesh.global_refinements) +
                    " refinements min " +
                    std::to_string(mesh.refined_quality.min) + ", mean " +
                    std::to_string(mesh.refined_quality.mean) +
                    "). Lower the threshold or regularize the grains more "
                    "(Lloyd iterations, Minimum edge length)."));
      return mesh;
    }

    void
    create_polycrystal_triangulation(Triangulation<2>      &tria,
                                     const PolycrystalMesh &mesh)
    {
      tria.create_triangulation(mesh.vertices, mesh.cells, mesh.boundary);
    }
  } // namespace Geometry
} // namespace GrainShear
