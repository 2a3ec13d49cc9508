#include <deal.II/base/exceptions.h>

#include <grainshear/geometry/microstructure_file.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <cstdlib>
#include <sstream>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    namespace
    {
      /// Lines of a text file with their numbers, for messages.
      class LineReader
      {
      public:
        explicit LineReader(const std::string &file_name)
          : name(file_name)
          , in(file_name)
        {
          AssertThrow(in,
                      ExcMessage("Geometry/Polycrystal/Microstructure file: "
                                 "cannot open '" + file_name + "'."));
        }

        /// The next line; throws naming @p what at the end of the file.
        std::string
        next(const std::string &what)
        {
          std::string line;
          AssertThrow(std::getline(in, line),
                      ExcMessage(where() + ": the file ends before " + what +
                                 "."));
          ++number;
          if (!line.empty() && line.back() == '\r')
            line.pop_back();
          return line;
        }

        bool
        more()
        {
          return in.peek() != EOF;
        }

        unsigned int
        line() const
        {
          return number;
        }

        std::string
        where() const
        {
          return "Microstructure file '" + name + "', line " +
                 std::to_string(number);
        }

      private:
        const std::string name;
        std::ifstream     in;
        unsigned int      number = 0;
      };

      double
      cross(const Tensor<1, 2> &a, const Tensor<1, 2> &b)
      {
        return a[0] * b[1] - a[1] * b[0];
      }

      /// A triangle or quadrilateral of an MSH file.
      struct Element
      {
        std::vector<unsigned int> node; // counter-clockwise
        unsigned int              grain;
      };

      /**
       * What the MSH 2.2 and 4.1 readers collect, and the mesh made of it:
       * the nodes (m; within a tolerance of a side of the specimen put on
       * it, so that the boundary and the periodic pairs are exact) and the
       * triangles and quadrilaterals with their grains, numbered in order of
       * first appearance (@p labels: each grain's physical tag). The two
       * readers differ only in how they find a node's coordinates and an
       * element's nodes and physical tag in the file.
       */
      class MshGrains
      {
      public:
        MshGrains(const double                L,
                  const double                H,
                  std::vector<std::uint64_t> &labels)
          : L(L)
          , H(H)
          , tol(1e-6 * std::max(L, H))
          , labels(labels)
        {
          labels.clear();
        }

        /// Node @p id at (@p x, @p y) µm, read in the reader's current line.
        void
        add_node(const LineReader &reader,
                 const unsigned long id,
                 double              x,
                 double              y)
        {
          x *= 1e-6;
          y *= 1e-6;
          AssertThrow(x > -tol && x < L + tol && y > -tol && y < H + tol,
                      ExcMessage(reader.where() + ": node " +
                                 std::to_string(id) + " at (" +
                                 std::to_string(1e6 * x) + ", " +
                                 std::to_string(1e6 * y) +
                                 ") µm lies outside the specimen "
                                 "[0, L] x [0, H] = [0, " +
                                 std::to_string(1e6 * L) + "] x [0, " +
                                 std::to_string(1e6 * H) + "] µm."));
          for (double *c : {&x, &y})
            {
              const double side = c == &x ? L : H;
              if (std::abs(*c) <= tol)
                *c = 0;
              else if (std::abs(*c - side) <= tol)
                *c = side;
            }
          AssertThrow(node_of_id.emplace(id, nodes.size()).second,
                      ExcMessage(reader.where() + ": node " +
                                 std::to_string(id) + " is defined twice."));
          nodes.emplace_back(x, y);
        }

        /// Element @p id of @p n_vertices nodes (3: a triangle, 4: a
        /// quadrilateral), their ids read from @p node_ids, in the grain of
        /// the physical tag @p tag; read in the reader's current line.
        void
        add_element(const LineReader   &reader,
                    const unsigned long id,
                    const unsigned int  n_vertices,
                    std::istream       &node_ids,
                    const std::uint64_t tag)
        {
          Element e;
          for (unsigned int v = 0; v < n_vertices; ++v)
            {
              unsigned long node;
              AssertThrow(node_ids >> node,
                          ExcMessage(reader.where() + ": element " +
                                     std::to_string(id) +
                                     " has too few nodes."));
              const auto it = node_of_id.find(node);
              AssertThrow(it != node_of_id.end(),
                          ExcMessage(reader.where() + ": element " +
                                     std::to_string(id) +
                                     " uses the unknown node " +
                                     std::to_string(node) + "."));
              e.node.push_back(it->second);
            }
          double area = 0;
          for (unsigned int v = 0; v < e.node.size(); ++v)
            area += 0.5 * cross(nodes[e.node[v]],
                                nodes[e.node[(v + 1) % e.node.size()]]);
          AssertThrow(area != 0,
                      ExcMessage(reader.where() + ": element " +
                                 std::to_string(id) + " has zero area."));
          if (area < 0)
            std::reverse(e.node.begin(), e.node.end());
          const auto g = grain_of_tag.emplace(tag, labels.size());
          if (g.second)
            labels.push_back(tag);
          e.grain = g.first->second;
          elements.push_back(e);
        }

        /// The specimen's cells, the specimen's bottom at y = @p y0; checks
        /// the coverage, the conformity and the periodicity.
        PolycrystalMesh
        make_mesh(const std::string &file_name, const double y0) const;

      private:
        const double                          L, H, tol;
        std::vector<std::uint64_t>           &labels;
        std::map<unsigned long, unsigned int> node_of_id;
        std::vector<Point<2>>                 nodes;
        std::vector<Element>                  elements;
        std::map<std::uint64_t, unsigned int> grain_of_tag;
      };

      PolycrystalMesh
      MshGrains::make_mesh(const std::string &file_name, const double y0) const
      {
        const std::string file = "Microstructure file '" + file_name + "'";
        AssertThrow(!elements.empty(),
                    ExcMessage(file + ": no triangle or quadrilateral."));

        // Element edges: between two grains a grain boundary, on one
        // element a side of the specimen.
        std::map<std::pair<unsigned int, unsigned int>, std::vector<unsigned int>>
               users;
        double area = 0;
        for (unsigned int k = 0; k < elements.size(); ++k)
          {
            const auto &e = elements[k];
            for (unsigned int v = 0; v < e.node.size(); ++v)
              {
                users[std::minmax(e.node[v], e.node[(v + 1) % e.node.size()])]
                  .push_back(k);
                area += 0.5 * cross(nodes[e.node[v]],
                                    nodes[e.node[(v + 1) % e.node.size()]]);
              }
          }
        AssertThrow(std::abs(area - L * H) <= 1e-9 * L * H,
                    ExcMessage(file + ": the elements cover " +
                               std::to_string(1e12 * area) + " µm² instead of "
                               "L H = " + std::to_string(1e12 * L * H) +
                               " µm² (holes or overlaps)."));
        std::map<std::pair<unsigned int, unsigned int>, types::boundary_id> edge_id;
        for (const auto &[edge, k] : users)
          {
            const Point<2> &a = nodes[edge.first], &b = nodes[edge.second];
            const auto      at = [&]() {
              const Point<2> mid = 0.5 * (a + b);
              return " at (" + std::to_string(1e6 * mid[0]) + ", " +
                     std::to_string(1e6 * mid[1]) + ") µm";
            };
            AssertThrow(k.size() <= 2,
                        ExcMessage(file + ": an edge" + at() + " belongs to " +
                                   std::to_string(k.size()) +
                                   " elements (the mesh is not conforming)."));
            if (k.size() == 2)
              {
                if (elements[k[0]].grain != elements[k[1]].grain)
                  edge_id[edge] = grain_boundary_id;
                continue;
              }
            types::boundary_id id;
            if (a[0] == 0 && b[0] == 0)
              id = BoundaryId::left;
            else if (a[0] == L && b[0] == L)
              id = BoundaryId::right;
            else if (a[1] == 0 && b[1] == 0)
              id = BoundaryId::bottom;
            else if (a[1] == H && b[1] == H)
              id = BoundaryId::top;
            else
              AssertThrow(false,
                          ExcMessage(file + ": the edge" + at() + " of grain " +
                                     std::to_string(labels[elements[k[0]].grain]) +
                                     " has no neighbour but is not on a side of "
                                     "the specimen (a hole, or a mesh that is "
                                     "not conforming)."));
            edge_id[edge] = id;
          }
        // Periodic in x: the nodes on x = 0 and x = L at the same heights.
        std::vector<double> left, right;
        for (const auto &[edge, id] : edge_id)
          for (const unsigned int n : {edge.first, edge.second})
            if (id == BoundaryId::left)
              left.push_back(nodes[n][1]);
            else if (id == BoundaryId::right)
              right.push_back(nodes[n][1]);
        for (auto *side : {&left, &right})
          {
            std::sort(side->begin(), side->end());
            side->erase(std::unique(side->begin(), side->end()), side->end());
          }
        for (unsigned int i = 0; i < std::max(left.size(), right.size()); ++i)
          {
            const bool pair = i < left.size() && i < right.size() &&
                              std::abs(left[i] - right[i]) <= tol;
            AssertThrow(pair,
                        ExcMessage(file + ": not periodic in x: the node at y = " +
                                   std::to_string(1e6 * (i < left.size() ?
                                                           left[i] :
                                                           right[i])) +
                                   " µm on x = " +
                                   (i < left.size() ? "0" : "L") +
                                   " has no partner at the same height on the "
                                   "other side."));
          }

        // Cells: each element split by its centre and edge midpoints, every
        // grain with its own vertices.
        PolycrystalMesh mesh;
        mesh.n_grains = labels.size();
        std::map<std::pair<unsigned int, unsigned int>, unsigned int> corner;
        std::map<std::tuple<unsigned int, unsigned int, unsigned int>, unsigned int>
                                             midpoint;
        std::vector<std::array<Point<2>, 4>> quads;
        const Tensor<1, 2>                   shift({0., y0});
        for (const Element &e : elements)
          {
            const auto vertex = [&](const unsigned int n) {
              const auto it = corner.emplace(std::make_pair(e.grain, n),
                                             mesh.vertices.size());
              if (it.second)
                mesh.vertices.push_back(nodes[n] + shift);
              return it.first->second;
            };
            const auto middle = [&](const unsigned int a, const unsigned int b) {
              const auto key = std::make_tuple(e.grain, std::min(a, b), std::max(a, b));
              const auto it  = midpoint.emplace(key, mesh.vertices.size());
              if (it.second)
                mesh.vertices.push_back(0.5 * (nodes[a] + nodes[b]) + shift);
              return it.first->second;
            };
            const unsigned int m = e.node.size();
            Point<2>           centre;
            for (const unsigned int n : e.node)
              centre += nodes[n] / m;
            const unsigned int c = mesh.vertices.size();
            mesh.vertices.push_back(centre + shift);
            for (unsigned int k = 0; k < m; ++k)
              {
                const unsigned int p = e.node[k], next = e.node[(k + 1) % m],
                                   prev = e.node[(k + m - 1) % m];
                const unsigned int before = middle(prev, p), after = middle(p, next);
                quads.push_back(mesh.add_cell({c, before, after, vertex(p)}, e.grain));
                const auto id = edge_id.find(std::minmax(p, next));
                if (id != edge_id.end())
                  for (const unsigned int end : {p, next})
                    {
                      CellData<1> line;
                      line.vertices    = {middle(p, next), vertex(end)};
                      line.boundary_id = id->second;
                      mesh.boundary.boundary_lines.push_back(line);
                    }
              }
          }
        mesh.quality         = shape_quality(quads);
        mesh.refined_quality = mesh.quality;
        AssertThrow(mesh.quality.min_corner_sine > 0,
                    ExcMessage(file + ": a cell has a non-positive Jacobian "
                               "(an element is not convex)."));
        return mesh;
      }

      /// The values of @p line, into @p values; false if one is missing or
      /// malformed, or if more follows.
      template <typename... T>
      bool
      parse_exactly(const std::string &line, T &...values)
      {
        std::istringstream s(line);
        std::string        rest;
        return static_cast<bool>((s >> ... >> values)) && !(s >> rest);
      }

      /// $MeshFormat, after its first line: "2.2" or "4.1" (ASCII); throws
      /// for anything else.
      std::string
      read_mesh_format(LineReader &reader)
      {
        std::istringstream s(reader.next("the format line"));
        std::string        version;
        int                binary = -1;
        s >> version >> binary;
        const std::string convert =
          "; only MSH 2.2 and 4.1 ASCII are read: convert it with gmsh "
          "(gmsh FILE.msh -save -format msh41 -o NEW.msh, or msh22 for "
          "MSH 2.2; both write ASCII).";
        AssertThrow(binary != 1,
                    ExcMessage(reader.where() + ": MSH version '" + version +
                               "' binary" + convert));
        AssertThrow((version == "2.2" || version == "4.1") && binary == 0,
                    ExcMessage(reader.where() + ": MSH version '" + version +
                               "'" +
                               (version == "4" || version == "4.0" ?
                                  " (its $Nodes and $Elements differ from "
                                  "4.1's)" :
                                  "") +
                               convert));
        AssertThrow(reader.next("$EndMeshFormat") == "$EndMeshFormat",
                    ExcMessage(reader.where() + ": expected $EndMeshFormat."));
        return version;
      }

      /// MSH 2.2 $Nodes, after its first line: the count, then "id x y z".
      void
      read_nodes_22(LineReader &reader, MshGrains &grains)
      {
        unsigned long n = 0;
        AssertThrow(std::istringstream(reader.next("the node count")) >> n,
                    ExcMessage(reader.where() + ": expected the number "
                               "of nodes."));
        for (unsigned long k = 0; k < n; ++k)
          {
            std::istringstream s(reader.next("the nodes"));
            unsigned long      id;
            double             x, y;
            AssertThrow(s >> id >> x >> y,
                        ExcMessage(reader.where() +
                                   ": expected 'id x y z' (µm)."));
            grains.add_node(reader, id, x, y);
          }
        AssertThrow(reader.next("$EndNodes") == "$EndNodes",
                    ExcMessage(reader.where() + ": expected $EndNodes."));
      }

      /// MSH 2.2 $Elements, after its first line: the count, then "id type
      /// n_tags tags... nodes..." with the physical tag first; triangles
      /// (type 2) and quadrilaterals (type 3) are grains' elements, the other
      /// types (lines, points, ...) are ignored.
      void
      read_elements_22(LineReader &reader, MshGrains &grains)
      {
        unsigned long n = 0;
        AssertThrow(std::istringstream(reader.next("the element count")) >> n,
                    ExcMessage(reader.where() + ": expected the number "
                               "of elements."));
        for (unsigned long k = 0; k < n; ++k)
          {
            std::istringstream s(reader.next("the elements"));
            unsigned long      id, type, n_tags;
            AssertThrow(s >> id >> type >> n_tags,
                        ExcMessage(reader.where() +
                                   ": expected 'id type n_tags tags... "
                                   "nodes...'."));
            std::vector<unsigned long> tags(n_tags);
            for (auto &t : tags)
              AssertThrow(s >> t,
                          ExcMessage(reader.where() +
                                     ": fewer tags than announced."));
            if (type != 2 && type != 3) // lines, points: not grains
              continue;
            AssertThrow(n_tags >= 1 && tags[0] > 0,
                        ExcMessage(reader.where() + ": element " +
                                   std::to_string(id) +
                                   " has no physical tag (its grain)."));
            grains.add_element(reader, id, type == 2 ? 3 : 4, s, tags[0]);
          }
        AssertThrow(reader.next("$EndElements") == "$EndElements",
                    ExcMessage(reader.where() + ": expected $EndElements."));
      }

      /// The MSH 4.1 entities by dimension.
      const char *const entity_kind[4] = {"point", "curve", "surface",
                                          "volume"};

      /// A surface of an MSH 4.1 $Entities section: the line that declares
      /// it and its physical tags.
      struct Surface41
      {
        unsigned int      line;
        std::vector<long> physical_tags;
      };

      /// The next line of a counted block of an MSH 4.1 section, @p what;
      /// throws at a section's end (a truncated block or a count too large).
      std::string
      block_line(LineReader &reader, const std::string &what)
      {
        const std::string line = reader.next(what);
        AssertThrow(line.empty() || line[0] != '$',
                    ExcMessage(reader.where() + ": '" + line +
                               "' instead of " + what +
                               " (a truncated block, or a count that is too "
                               "large)."));
        return line;
      }

      /// The end line of an MSH 4.1 section whose first line (line
      /// @p header_line) announced @p n_blocks blocks of @p announced items
      /// in all, which held @p found.
      void
      end_of_section_41(LineReader        &reader,
                        const std::string &section,
                        const std::string &items,
                        const unsigned int header_line,
                        const long         n_blocks,
                        const long         announced,
                        const long         found)
      {
        const std::string end  = "$End" + section.substr(1);
        const std::string line = reader.next(end);
        AssertThrow(line == end,
                    ExcMessage(reader.where() + ": '" + line +
                               "' instead of " + end + " after the " +
                               std::to_string(n_blocks) +
                               " blocks that line " +
                               std::to_string(header_line) +
                               " announces (a count that is too small)."));
        AssertThrow(found == announced,
                    ExcMessage(reader.where() + ": the blocks of " + section +
                               " hold " + std::to_string(found) + " " + items +
                               ", its first line (line " +
                               std::to_string(header_line) + ") announces " +
                               std::to_string(announced) + "."));
      }

      /// MSH 4.1 $Entities, after its first line: the surfaces' physical
      /// tags (points, curves and volumes are skipped).
      void
      read_entities_41(LineReader &reader, std::map<int, Surface41> &surfaces)
      {
        long n[4];
        AssertThrow(parse_exactly(reader.next("the entity counts"),
                                  n[0], n[1], n[2], n[3]) &&
                      n[0] >= 0 && n[1] >= 0 && n[2] >= 0 && n[3] >= 0,
                    ExcMessage(reader.where() +
                               ": expected 'numPoints numCurves numSurfaces "
                               "numVolumes'."));
        for (unsigned int dim = 0; dim < 4; ++dim)
          for (long k = 0; k < n[dim]; ++k)
            {
              const std::string line =
                block_line(reader, std::string("the ") + entity_kind[dim] + " " +
                                     std::to_string(k + 1) + " of " +
                                     std::to_string(n[dim]));
              if (dim != 2)
                continue;
              std::istringstream s(line);
              int                tag;
              double             box[6];
              long               n_physical = -1;
              s >> tag;
              for (double &b : box)
                s >> b;
              s >> n_physical;
              Surface41 surface{reader.line(), {}};
              for (long p = 0; s && p < n_physical; ++p)
                s >> surface.physical_tags.emplace_back();
              AssertThrow(s && n_physical >= 0,
                          ExcMessage(reader.where() +
                                     ": expected 'surfaceTag minX minY minZ "
                                     "maxX maxY maxZ numPhysicalTags "
                                     "physicalTag... numBoundingCurves "
                                     "curveTag...'."));
              AssertThrow(surfaces.emplace(tag, surface).second,
                          ExcMessage(reader.where() + ": surface " +
                                     std::to_string(tag) +
                                     " is declared twice."));
            }
        AssertThrow(reader.next("$EndEntities") == "$EndEntities",
                    ExcMessage(reader.where() + ": expected $EndEntities."));
      }

      /// MSH 4.1 $Nodes, after its first line: "numEntityBlocks numNodes
      /// minNodeTag maxNodeTag", then per block "entityDim entityTag
      /// parametric numNodesInBlock", the node tags (one a line) and their
      /// coordinates "x y z [u v w]".
      void
      read_nodes_41(LineReader &reader, MshGrains &grains)
      {
        long n_blocks, n_nodes, min_tag, max_tag;
        AssertThrow(parse_exactly(reader.next("the node counts"), n_blocks,
                                  n_nodes, min_tag, max_tag) &&
                      n_blocks >= 0 && n_nodes >= 0,
                    ExcMessage(reader.where() +
                               ": expected 'numEntityBlocks numNodes "
                               "minNodeTag maxNodeTag'."));
        const unsigned int header = reader.line();
        long               found  = 0;
        for (long b = 0; b < n_blocks; ++b)
          {
            const std::string block = "node block " + std::to_string(b + 1) +
                                      " of " + std::to_string(n_blocks);
            int  dim, entity, parametric;
            long n;
            AssertThrow(parse_exactly(block_line(reader, "the header of " +
                                                           block),
                                      dim, entity, parametric, n) &&
                          dim >= 0 && dim <= 3 &&
                          (parametric == 0 || parametric == 1) && n >= 0,
                        ExcMessage(reader.where() + ": expected 'entityDim "
                                   "entityTag parametric numNodesInBlock' "
                                   "(the header of " + block + ")."));
            const std::string of_block = " of the " + std::to_string(n) +
                                         " of the " + block + " (line " +
                                         std::to_string(reader.line()) + ")";
            std::vector<long> tags;
            for (long k = 0; k < n; ++k)
              AssertThrow(parse_exactly(block_line(reader,
                                                   "the tag of node " +
                                                     std::to_string(k + 1) +
                                                     of_block),
                                        tags.emplace_back()) &&
                            tags.back() > 0,
                          ExcMessage(reader.where() + ": expected the tag of "
                                     "node " + std::to_string(k + 1) +
                                     of_block + ", one positive integer a "
                                     "line."));
            for (long k = 0; k < n; ++k)
              {
                std::istringstream s(block_line(
                  reader, "the coordinates of node " + std::to_string(k + 1) +
                            of_block));
                double x, y, z;
                AssertThrow(s >> x >> y >> z,
                            ExcMessage(reader.where() + ": expected 'x y z' "
                                       "(µm) of node " +
                                       std::to_string(tags[k]) + "."));
                grains.add_node(reader, tags[k], x, y);
              }
            found += n;
          }
        end_of_section_41(reader, "$Nodes", "nodes", header, n_blocks, n_nodes,
                          found);
      }

      /// MSH 4.1 $Elements, after its first line: "numEntityBlocks
      /// numElements minElementTag maxElementTag", then per block
      /// "entityDim entityTag elementType numElementsInBlock" and lines
      /// "elementTag node...". A surface's block holds triangles (type 2) or
      /// quadrilaterals (type 3) of the grain of the surface's physical tag
      /// (@p surfaces, from $Entities; null if there was no $Entities); the
      /// blocks of points, curves and volumes are ignored.
      void
      read_elements_41(LineReader                     &reader,
                       const std::map<int, Surface41> *surfaces,
                       MshGrains                      &grains)
      {
        long n_blocks, n_elements, min_tag, max_tag;
        AssertThrow(parse_exactly(reader.next("the element counts"), n_blocks,
                                  n_elements, min_tag, max_tag) &&
                      n_blocks >= 0 && n_elements >= 0,
                    ExcMessage(reader.where() +
                               ": expected 'numEntityBlocks numElements "
                               "minElementTag maxElementTag'."));
        const unsigned int header = reader.line();
        long               found  = 0;
        for (long b = 0; b < n_blocks; ++b)
          {
            const std::string block = "element block " +
                                      std::to_string(b + 1) + " of " +
                                      std::to_string(n_blocks);
            int  dim, entity, type;
            long n;
            AssertThrow(parse_exactly(block_line(reader, "the header of " +
                                                           block),
                                      dim, entity, type, n) &&
                          dim >= 0 && dim <= 3 && n >= 0,
                        ExcMessage(reader.where() + ": expected 'entityDim "
                                   "entityTag elementType "
                                   "numElementsInBlock' (the header of " +
                                   block + ")."));
            const std::string entity_where = reader.where() + ": " +
                                        entity_kind[dim] + " " +
                                        std::to_string(entity) + " (" + block +
                                        ")";
            AssertThrow(dim == 2 || (type != 2 && type != 3),
                        ExcMessage(entity_where + " holds " +
                                   (type == 2 ? "triangles" :
                                                "quadrilaterals") +
                                   ", which belong to surfaces only."));
            AssertThrow(dim != 2 || type == 2 || type == 3,
                        ExcMessage(entity_where + " holds elements of type " +
                                   std::to_string(type) +
                                   "; a grain's surface must hold 3-node "
                                   "triangles (type 2) and 4-node "
                                   "quadrilaterals (type 3) only (first-order "
                                   "elements: gmsh -order 1)."));
            std::uint64_t tag = 0;
            if (dim == 2)
              {
                AssertThrow(surfaces != nullptr,
                            ExcMessage(entity_where + ": no $Entities section "
                                       "before $Elements gives its physical "
                                       "tag (its grain)."));
                const auto it = surfaces->find(entity);
                AssertThrow(it != surfaces->end(),
                            ExcMessage(entity_where + " is not in $Entities."));
                const std::vector<long> &p = it->second.physical_tags;
                AssertThrow(p.size() == 1 && p[0] > 0,
                            ExcMessage(
                              entity_where + ", declared in line " +
                              std::to_string(it->second.line) + ", has " +
                              (p.empty()      ? std::string("no physical tag") :
                               p.size() == 1 ? "the physical tag " +
                                                 std::to_string(p[0]) :
                                               std::to_string(p.size()) +
                                                 " physical tags") +
                              "; a surface with elements needs exactly one "
                              "positive physical tag, its grain (make every "
                              "grain one physical surface of its own)."));
                tag = p[0];
              }
            const std::string of_block = " of the " + std::to_string(n) +
                                         " of the " + block + " (line " +
                                         std::to_string(reader.line()) + ")";
            for (long k = 0; k < n; ++k)
              {
                std::istringstream s(block_line(
                  reader,
                  "element " + std::to_string(k + 1) + of_block));
                if (dim != 2) // points, lines, volumes: not grains
                  continue;
                long id;
                AssertThrow(s >> id && id > 0,
                            ExcMessage(reader.where() + ": expected "
                                       "'elementTag node...' (element " +
                                       std::to_string(k + 1) + of_block +
                                       ")."));
                const unsigned int n_vertices = type == 2 ? 3 : 4;
                grains.add_element(reader, id, n_vertices, s, tag);
                std::string more;
                AssertThrow(!(s >> more),
                            ExcMessage(reader.where() + ": element " +
                                       std::to_string(id) + " has more than " +
                                       std::to_string(n_vertices) +
                                       " nodes (type " + std::to_string(type) +
                                       ")."));
              }
            found += n;
          }
        end_of_section_41(reader, "$Elements", "elements", header, n_blocks,
                          n_elements, found);
      }

    /// The MSH reader (read_microstructure_file()): $MeshFormat decides how
    /// $Nodes and $Elements (and, in MSH 4.1, $Entities) are read; MshGrains
    /// does the rest for both versions.
    PolycrystalMesh
    read_msh(const std::string          &file_name,
             const double                L,
             const double                y0,
             const double                H,
             std::vector<std::uint64_t> &labels)
    {
      LineReader               reader(file_name);
      MshGrains                grains(L, H, labels);
      std::string              version; // set by $MeshFormat
      std::map<int, Surface41> surfaces;
      bool have_nodes = false, have_elements = false, have_entities = false;

      while (reader.more())
        {
          const std::string section = reader.next("a section");
          if (section.empty())
            continue;
          const bool data = section == "$Nodes" || section == "$Elements" ||
                            (section == "$Entities" ||
                             section == "$PartitionedEntities");
          AssertThrow(!data || !version.empty(),
                      ExcMessage(reader.where() + ": " + section +
                                 " before $MeshFormat."));
          if (section == "$MeshFormat")
            version = read_mesh_format(reader);
          else if (section == "$Nodes")
            {
              if (version == "2.2")
                read_nodes_22(reader, grains);
              else
                read_nodes_41(reader, grains);
              have_nodes = true;
            }
          else if (section == "$Elements")
            {
              AssertThrow(have_nodes,
                          ExcMessage(reader.where() +
                                     ": $Elements before $Nodes."));
              if (version == "2.2")
                read_elements_22(reader, grains);
              else
                read_elements_41(reader,
                                 have_entities ? &surfaces : nullptr,
                                 grains);
              have_elements = true;
            }
          else if (section == "$Entities" && version == "4.1")
            {
              read_entities_41(reader, surfaces);
              have_entities = true;
            }
          else if (section == "$PartitionedEntities" && version == "4.1")
            {
              AssertThrow(false,
                          ExcMessage(reader.where() + ": a partitioned mesh "
                                     "is not read; save it unpartitioned."));
            }
          else if (section[0] == '$')
            {
              // Another section ($PhysicalNames, ...): skip to its end.
              const std::string end = "$End" + section.substr(1);
              while (reader.next(end) != end)
                ;
            }
        }
      AssertThrow(!version.empty() && have_nodes && have_elements,
                  ExcMessage("Microstructure file '" + file_name +
                             "': needs $MeshFormat, $Nodes and $Elements "
                             "sections."));
      return grains.make_mesh(file_name, y0);
    }

    /// The labelled-image reader (read_microstructure_file()).
    PolycrystalMesh
    read_label_image(const std::string          &file_name,
                     const double                L,
                     const double                y0,
                     const double                H,
                     const double                element_size,
                     std::vector<std::uint64_t> &labels)
    {
      LineReader reader(file_name);
      const std::string file = "Microstructure file '" + file_name + "'";
      // Tokens after the PGM header or the whole text; '#' starts a comment.
      std::vector<std::vector<unsigned long>> rows;
      bool         pgm = false;
      unsigned int width = 0, height = 0, header = 0;
      while (reader.more())
        {
          std::string line = reader.next("the pixels");
          line             = line.substr(0, line.find('#'));
          std::istringstream s(line);
          std::string        token;
          std::vector<unsigned long> row;
          while (s >> token)
            {
              if (rows.empty() && row.empty() && header == 0 && token == "P2")
                {
                  pgm    = true;
                  header = 1;
                  continue;
                }
              char         *end;
              const unsigned long v = std::strtoul(token.c_str(), &end, 10);
              AssertThrow(*end == 0 && token[0] != '-',
                          ExcMessage(reader.where() + ": '" + token +
                                     "' is not a grain label (a non-negative "
                                     "integer)."));
              if (pgm && header < 4) // width, height, maxval
                {
                  if (header == 1)
                    width = v;
                  else if (header == 2)
                    height = v; // header 3: the maximum gray value, unused
                  ++header;
                  continue;
                }
              row.push_back(v);
            }
          if (!row.empty())
            rows.push_back(row);
        }
      if (pgm)
        {
          // PGM rows may wrap: regroup the values by the image width.
          std::vector<unsigned long> all;
          for (const auto &r : rows)
            all.insert(all.end(), r.begin(), r.end());
          AssertThrow(header == 4 && width > 0 &&
                        all.size() == std::size_t(width) * height,
                      ExcMessage(file + ": a PGM (P2) image of " +
                                 std::to_string(width) + " x " +
                                 std::to_string(height) + " pixels needs as "
                                 "many values; it has " +
                                 std::to_string(all.size()) + "."));
          rows.assign(height, {});
          for (unsigned int j = 0; j < height; ++j)
            rows[j].assign(all.begin() + j * width, all.begin() + (j + 1) * width);
        }
      AssertThrow(!rows.empty(), ExcMessage(file + ": no pixels."));
      const unsigned int nx = rows[0].size(), ny = rows.size();
      for (unsigned int j = 0; j < ny; ++j)
        AssertThrow(rows[j].size() == nx,
                    ExcMessage(file + ": image row " + std::to_string(j + 1) +
                               " has " + std::to_string(rows[j].size()) +
                               " pixels, the first row " + std::to_string(nx) +
                               "."));
      const double dx = L / nx, dy = H / ny;
      AssertThrow(std::abs(dx / dy - 1) < 1e-6,
                  ExcMessage(file + ": " + std::to_string(nx) + " x " +
                             std::to_string(ny) + " pixels on a " +
                             std::to_string(1e6 * L) + " x " +
                             std::to_string(1e6 * H) +
                             " µm specimen are not square (pixel " +
                             std::to_string(1e6 * dx) + " x " +
                             std::to_string(1e6 * dy) + " µm)."));

      // Grain of pixel (i, j), j counted from the bottom (image rows run
      // from the top).
      std::map<unsigned long, unsigned int> grain_of_label;
      labels.clear();
      std::vector<unsigned int> grain(nx * ny);
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          {
            const unsigned long label = rows[ny - 1 - j][i];
            const auto g = grain_of_label.emplace(label, labels.size());
            if (g.second)
              labels.push_back(label);
            grain[j * nx + i] = g.first->second;
          }

      PolycrystalMesh mesh;
      mesh.n_grains = labels.size();
      std::map<std::tuple<unsigned int, unsigned int, unsigned int>, unsigned int>
           vertex_of;
      const auto vertex = [&](const unsigned int g, const unsigned int i,
                              const unsigned int j) {
        const auto it = vertex_of.emplace(std::make_tuple(g, i, j),
                                          mesh.vertices.size());
        if (it.second)
          mesh.vertices.emplace_back(i * dx, y0 + j * dy);
        return it.first->second;
      };
      std::vector<std::array<Point<2>, 4>> quads;
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          {
            const unsigned int g = grain[j * nx + i];
            const unsigned int v0 = vertex(g, i, j), v1 = vertex(g, i + 1, j),
                               v2 = vertex(g, i, j + 1), v3 = vertex(g, i + 1, j + 1);
            quads.push_back(mesh.add_cell({v0, v1, v2, v3}, g));
            // Left and bottom edges of the pixel: a side of the specimen, or
            // a grain boundary to the neighbour (the left neighbour of the
            // first column is the last one, across x = 0 = L).
            const auto line = [&](const unsigned int a, const unsigned int b,
                                  const types::boundary_id id) {
              CellData<1> l;
              l.vertices    = {a, b};
              l.boundary_id = id;
              mesh.boundary.boundary_lines.push_back(l);
            };
            const unsigned int west = grain[j * nx + (i + nx - 1) % nx];
            if (i == 0)
              line(v0, v2, BoundaryId::left);
            else if (west != g)
              line(v0, v2, grain_boundary_id);
            if (i == nx - 1)
              line(v1, v3, BoundaryId::right);
            else if (grain[j * nx + i + 1] != g)
              line(v1, v3, grain_boundary_id);
            if (j == 0)
              line(v0, v1, BoundaryId::bottom);
            else if (grain[(j - 1) * nx + i] != g)
              line(v0, v1, grain_boundary_id);
            if (j == ny - 1)
              line(v2, v3, BoundaryId::top);
            else if (grain[(j + 1) * nx + i] != g)
              line(v2, v3, grain_boundary_id);
          }
      mesh.quality = shape_quality(quads);
      // Square pixels refined uniformly until no cell exceeds the element
      // size (every refinement keeps Q_shape = 1).
      while (element_size > 0 &&
             dx / std::pow(2., mesh.global_refinements) > element_size * (1 + 1e-9))
        ++mesh.global_refinements;
      mesh.refined_quality = mesh.quality;
      return mesh;
    }
    } // namespace

    PolycrystalMesh
    read_microstructure_file(const std::string          &file_name,
                             const double                L,
                             const double                y0,
                             const double                H,
                             const double                element_size,
                             std::vector<std::uint64_t> &labels)
    {
      const bool msh = file_name.size() >= 4 &&
                       file_name.compare(file_name.size() - 4, 4, ".msh") == 0;
      return msh ? read_msh(file_name, L, y0, H, labels) :
                   read_label_image(file_name, L, y0, H, element_size, labels);
    }
  } // namespace Geometry
} // namespace GrainShear
