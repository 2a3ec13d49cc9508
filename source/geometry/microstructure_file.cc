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

      struct Element
      {
        std::vector<unsigned int> node; // counter-clockwise
        unsigned int              grain;
      };
    } // namespace

    namespace
    {
    /// The MSH 2.2 reader (read_microstructure_file()).
    PolycrystalMesh
    read_msh(const std::string          &file_name,
             const double                L,
             const double                y0,
             const double                H,
             std::vector<std::uint64_t> &labels)
    {
      LineReader reader(file_name);
      std::map<unsigned long, unsigned int> node_of_id;
      std::vector<Point<2>>                 nodes;
      std::vector<Element>                  elements;
      std::map<unsigned long, unsigned int> grain_of_tag;
      labels.clear();
      bool have_format = false, have_nodes = false, have_elements = false;
      // Nodes within this of a side of the specimen are put on it, so that
      // the boundary and the periodic pairs are exact.
      const double tol = 1e-6 * std::max(L, H);

      while (reader.more())
        {
          const std::string section = reader.next("a section");
          if (section.empty())
            continue;
          if (section == "$MeshFormat")
            {
              std::istringstream s(reader.next("the format line"));
              std::string        version;
              int                binary = -1;
              s >> version >> binary;
              AssertThrow(version == "2.2" && binary == 0,
                          ExcMessage(reader.where() + ": MSH version '" +
                                     version + (binary == 1 ? "' binary" : "'") +
                                     "; only MSH 2.2 ASCII is read (gmsh "
                                     "-format msh22 converts)."));
              AssertThrow(reader.next("$EndMeshFormat") == "$EndMeshFormat",
                          ExcMessage(reader.where() +
                                     ": expected $EndMeshFormat."));
              have_format = true;
            }
          else if (section == "$Nodes")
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
                  x *= 1e-6;
                  y *= 1e-6;
                  AssertThrow(x > -tol && x < L + tol && y > -tol &&
                                y < H + tol,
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
                                         std::to_string(id) +
                                         " is defined twice."));
                  nodes.emplace_back(x, y);
                }
              AssertThrow(reader.next("$EndNodes") == "$EndNodes",
                          ExcMessage(reader.where() + ": expected $EndNodes."));
              have_nodes = true;
            }
          else if (section == "$Elements")
            {
              AssertThrow(have_nodes,
                          ExcMessage(reader.where() +
                                     ": $Elements before $Nodes."));
              unsigned long n = 0;
              AssertThrow(std::istringstream(reader.next("the element count")) >>
                            n,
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
                  Element e;
                  for (unsigned int v = 0; v < (type == 2 ? 3u : 4u); ++v)
                    {
                      unsigned long node;
                      AssertThrow(s >> node,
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
                                         std::to_string(id) +
                                         " has zero area."));
                  if (area < 0)
                    std::reverse(e.node.begin(), e.node.end());
                  const auto g = grain_of_tag.emplace(tags[0], labels.size());
                  if (g.second)
                    labels.push_back(tags[0]);
                  e.grain = g.first->second;
                  elements.push_back(e);
                }
              AssertThrow(reader.next("$EndElements") == "$EndElements",
                          ExcMessage(reader.where() +
                                     ": expected $EndElements."));
              have_elements = true;
            }
          else if (section[0] == '$')
            {
              // Another section ($PhysicalNames, ...): skip to its end.
              const std::string end = "$End" + section.substr(1);
              while (reader.next(end) != end)
                ;
            }
        }
      const std::string file = "Microstructure file '" + file_name + "'";
      AssertThrow(have_format && have_nodes && have_elements,
                  ExcMessage(file + ": needs $MeshFormat, $Nodes and "
                             "$Elements sections."));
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
