#include <deal.II/base/exceptions.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>

#include <grainshear/physics/exchange_volume.h>
#include <grainshear/physics/contact_interfaces.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      /// One boundary face of a contact surface, as gathered from all ranks.
      struct FaceRecord
      {
        unsigned int            surface; ///< index into the surface list
        types::material_id      body;
        Point<2>                center; ///< of the cell (reference)
        Point<2>                vertex[2];
        types::global_dof_index dof_x[2], dof_y[2]; ///< periodic masters
      };

      constexpr unsigned int record_size = 12;

      /// x taken into [−tol, L − tol) (so x = L and x = 0 coincide).
      double
      wrap(double x, const double L, const double tol)
      {
        if (L <= 0.)
          return x;
        x -= L * std::floor(x / L);
        if (x >= L - tol)
          x -= L;
        return x;
      }

      double
      minimum_image(double dx, const double L)
      {
        if (L > 0.)
          dx -= L * std::round(dx / L);
        return dx;
      }

      bool
      less_point(const Point<2> &a, const Point<2> &b)
      {
        return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
      }
    } // namespace

    std::vector<types::global_dof_index>
    ContactInterfaces::collect(const DofTables                  &dofs,
                               const std::vector<InterfaceSpec> &interfaces,
                               const double                      L,
                               const double                      sliding)
    {
      AssertThrow(L >= 0., ExcMessage("ContactInterfaces: period < 0."));
      specs  = interfaces;
      period = L;
      surfaces.clear();
      spec_surfaces.clear();
      spec_active.clear();
      node_reference.clear();
      member_start.assign(1, 0);
      member_dof_x.clear();
      member_dof_y.clear();
      kernel_active = false;
      band_mode     = false;
      communicator  = dofs.dof_handler.get_communicator();
      piece_surfaces.clear();
      surface_of_piece.clear();
      piece_pairs.clear();

      // The distinct surfaces, in order of first appearance.
      std::map<types::boundary_id, unsigned int> surface_of_id;
      for (const auto &spec : specs)
        {
          AssertThrow(spec.lower_surface != spec.upper_surface,
                      ExcMessage("ContactInterfaces: interface '" + spec.name +
                                 "' names the same surface twice."));
          std::array<unsigned int, 2> pair{};
          unsigned int                side = 0;
          for (const auto id : {spec.lower_surface, spec.upper_surface})
            {
              const auto it = surface_of_id.find(id);
              if (it == surface_of_id.end())
                {
                  surface_of_id[id] = surfaces.size();
                  Surface s;
                  s.boundary_id = id;
                  surfaces.push_back(s);
                }
              pair[side++] = surface_of_id[id];
            }
          spec_surfaces.push_back(pair);
        }

      // Local face records, flattened into doubles (DoF indices < 2^53).
      std::vector<double> local;
      for (const auto &cell : dofs.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                const auto it = surface_of_id.find(cell->face(f)->boundary_id());
                if (it == surface_of_id.end())
                  continue;
                const Point<2> c = cell->center();
                local.insert(local.end(),
                             {double(it->second),
                              double(cell->material_id()),
                              c[0],
                              c[1]});
                for (unsigned int v = 0; v < 2; ++v)
                  {
                    const unsigned int cv =
                      GeometryInfo<2>::face_to_cell_vertices(f, v);
                    const Point<2> X = cell->vertex(cv);
                    local.insert(
                      local.end(),
                      {X[0],
                       X[1],
                       double(dofs.master(cell->vertex_dof_index(cv, 0))),
                       double(dofs.master(cell->vertex_dof_index(cv, 1)))});
                  }
              }
      const auto gathered = Utilities::MPI::all_gather(
        dofs.dof_handler.get_communicator(), local);
      ExchangeVolume::count(gathered);

      std::vector<std::vector<FaceRecord>> faces(surfaces.size());
      for (const auto &chunk : gathered)
        for (std::size_t r = 0; r + record_size <= chunk.size();
             r += record_size)
          {
            const double *d = chunk.data() + r;
            FaceRecord    f;
            f.surface = static_cast<unsigned int>(d[0]);
            f.body    = static_cast<types::material_id>(d[1]);
            f.center  = Point<2>(d[2], d[3]);
            for (unsigned int v = 0; v < 2; ++v)
              {
                f.vertex[v] = Point<2>(d[4 + 4 * v], d[5 + 4 * v]);
                f.dof_x[v]  = static_cast<types::global_dof_index>(d[6 + 4 * v]);
                f.dof_y[v]  = static_cast<types::global_dof_index>(d[7 + 4 * v]);
              }
            faces[f.surface].push_back(f);
          }

      std::map<types::global_dof_index, unsigned int> surface_of_dof;
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        {
          auto &F = faces[i];
          auto &S = surfaces[i];
          S.kernel.nodes.clear();
          S.tributary_length.clear();
          S.length = 0.;
          if (F.empty())
            continue;
          // A rank-independent order: by cell centre, then face midpoint.
          std::sort(F.begin(), F.end(), [](const FaceRecord &a, const FaceRecord &b) {
            if (a.center != b.center)
              return less_point(a.center, b.center);
            return less_point(a.vertex[0] + a.vertex[1],
                              b.vertex[0] + b.vertex[1]);
          });
          S.body = F.front().body;

          double shortest = std::numeric_limits<double>::max();
          for (const auto &f : F)
            {
              Tensor<1, 2> d = f.vertex[1] - f.vertex[0];
              d[0]           = minimum_image(d[0], L);
              shortest       = std::min(shortest, d.norm());
            }
          AssertThrow(shortest > 0.,
                      ExcMessage("ContactInterfaces: a face of zero length."));
          const double tol = 1e-6 * shortest;

          // Distinct vertices (by master DoF), with a wrapped reference
          // position and a rank-independent key (smallest cell centre).
          struct Vertex
          {
            Point<2>                X, key;
            types::global_dof_index dof_x, dof_y;
          };
          std::map<types::global_dof_index, Vertex> by_dof;
          for (const auto &f : F)
            for (unsigned int v = 0; v < 2; ++v)
              {
                const Point<2> X(wrap(f.vertex[v][0], L, tol), f.vertex[v][1]);
                const auto     it = by_dof.find(f.dof_x[v]);
                if (it == by_dof.end())
                  by_dof[f.dof_x[v]] = {X, f.center, f.dof_x[v], f.dof_y[v]};
                else
                  {
                    AssertThrow(it->second.dof_y == f.dof_y[v] &&
                                  std::abs(minimum_image(it->second.X[0] - X[0], L)) < tol &&
                                  std::abs(it->second.X[1] - X[1]) < tol,
                                ExcMessage("ContactInterfaces: inconsistent "
                                           "vertex DoFs on a surface."));
                    if (less_point(f.center, it->second.key))
                      it->second.key = f.center;
                  }
              }
          std::vector<Vertex> vertices;
          for (const auto &p : by_dof)
            vertices.push_back(p.second);
          std::sort(vertices.begin(), vertices.end(), [](const Vertex &a, const Vertex &b) {
            if (a.X != b.X)
              return less_point(a.X, b.X);
            return less_point(a.key, b.key);
          });

          // Coincident vertices (grain boundaries meeting the surface,
          // unwelded x = 0 / L pairs) form one node: union by a sweep in x.
          const unsigned int        n_v = vertices.size();
          std::vector<unsigned int> root(n_v);
          std::iota(root.begin(), root.end(), 0u);
          const auto find = [&root](unsigned int a) {
            while (root[a] != a)
              a = root[a] = root[root[a]];
            return a;
          };
          for (unsigned int a = 0; a < n_v; ++a)
            for (unsigned int b = a + 1;
                 b < n_v && vertices[b].X[0] - vertices[a].X[0] < tol;
                 ++b)
              if (std::abs(vertices[b].X[1] - vertices[a].X[1]) < tol)
                {
                  const unsigned int ra = find(a), rb = find(b);
                  if (ra != rb)
                    root[std::max(ra, rb)] = std::min(ra, rb);
                }
          // Groups numbered by their first vertex in the sorted order.
          std::vector<int>                       group_of_root(n_v, -1);
          std::vector<unsigned int>              group_of(n_v);
          std::vector<std::vector<unsigned int>> group_members;
          for (unsigned int a = 0; a < n_v; ++a)
            {
              const unsigned int r = find(a);
              if (group_of_root[r] < 0)
                {
                  group_of_root[r] = group_members.size();
                  group_members.emplace_back();
                }
              group_of[a] = group_of_root[r];
              group_members[group_of[a]].push_back(a);
            }
          std::map<types::global_dof_index, unsigned int> vertex_of_dof;
          for (unsigned int a = 0; a < n_v; ++a)
            vertex_of_dof[vertices[a].dof_x] = a;

          // Graph of groups linked by faces.
          const unsigned int                     n_g = group_members.size();
          std::vector<std::vector<unsigned int>> next(n_g);
          std::vector<std::vector<unsigned int>> face_of(n_g);
          for (unsigned int e = 0; e < F.size(); ++e)
            {
              const unsigned int ga = group_of[vertex_of_dof[F[e].dof_x[0]]];
              const unsigned int gb = group_of[vertex_of_dof[F[e].dof_x[1]]];
              AssertThrow(ga != gb,
                          ExcMessage("ContactInterfaces: a face whose ends "
                                     "coincide."));
              next[ga].push_back(gb);
              next[gb].push_back(ga);
              face_of[ga].push_back(e);
              face_of[gb].push_back(e);
            }
          unsigned int n_ends = 0, start = 0;
          for (unsigned int g = 0; g < n_g; ++g)
            {
              AssertThrow(next[g].size() == 1 || next[g].size() == 2,
                          ExcMessage(
                            "ContactInterfaces: surface " +
                            std::to_string(S.boundary_id) +
                            " branches: a node with " +
                            std::to_string(next[g].size()) + " faces."));
              if (next[g].size() == 1)
                {
                  if (n_ends == 0)
                    start = g;
                  ++n_ends;
                }
            }
          AssertThrow(n_ends == 0 || n_ends == 2,
                      ExcMessage("ContactInterfaces: surface " +
                                 std::to_string(S.boundary_id) +
                                 " is not one chain."));
          S.kernel.periodic = (n_ends == 0);
          AssertThrow(!S.kernel.periodic || L > 0.,
                      ExcMessage("ContactInterfaces: surface " +
                                 std::to_string(S.boundary_id) +
                                 " is closed but there is no period."));
          const auto X_of = [&](const unsigned int g) {
            return vertices[group_members[g][0]].X;
          };
          // Walk: periodic from the group of smallest (x, y) towards +x.
          std::vector<unsigned int> chain{start};
          std::vector<unsigned int> chain_faces;
          {
            unsigned int g = start, k = 0;
            if (S.kernel.periodic)
              {
                const double d0 = minimum_image(X_of(next[g][0])[0] - X_of(g)[0], L);
                const double d1 = minimum_image(X_of(next[g][1])[0] - X_of(g)[0], L);
                k               = d1 > d0 ? 1 : 0;
              }
            while (true)
              {
                const unsigned int h = next[g][k];
                const unsigned int e = face_of[g][k];
                if (S.kernel.periodic && h == start)
                  {
                    chain_faces.push_back(e);
                    break;
                  }
                chain.push_back(h);
                chain_faces.push_back(e);
                AssertThrow(chain.size() <= n_g,
                            ExcMessage("ContactInterfaces: surface " +
                                       std::to_string(S.boundary_id) +
                                       " is not one chain."));
                g = h;
                if (next[g].size() == 1)
                  break;
                k = face_of[g][0] == e ? 1 : 0;
              }
          }
          AssertThrow(chain.size() == n_g,
                      ExcMessage("ContactInterfaces: surface " +
                                 std::to_string(S.boundary_id) +
                                 " has several pieces."));
          // Outward side: the body (cell centre) lies left or right of the
          // direction of travel; all faces must agree.
          unsigned int n_left = 0, n_right = 0;
          double       span   = 0.;
          for (unsigned int s = 0; s < chain_faces.size(); ++s)
            {
              const Point<2> a = X_of(chain[s]);
              const Point<2> b = X_of(chain[(s + 1) % chain.size()]);
              Tensor<1, 2>   d = b - a;
              d[0]             = minimum_image(d[0], L);
              span += d[0];
              const auto  &f = F[chain_faces[s]];
              Tensor<1, 2> r = f.center - a;
              r[0]           = minimum_image(r[0], L);
              const double z = d[0] * r[1] - d[1] * r[0];
              (z > 0. ? n_left : n_right) += 1;
            }
          AssertThrow(n_left == 0 || n_right == 0,
                      ExcMessage("ContactInterfaces: surface " +
                                 std::to_string(S.boundary_id) +
                                 " has its body on both sides."));
          AssertThrow(!S.kernel.periodic || std::abs(std::abs(span) - L) < 1e-6 * L,
                      ExcMessage("ContactInterfaces: closed surface " +
                                 std::to_string(S.boundary_id) +
                                 " does not span the period once."));
          // Body on the left of the travel direction: outward normal right.
          S.kernel.outward = n_left > 0 ? ContactSurface::Outward::right :
                                          ContactSurface::Outward::left;

          // Kernel nodes of this surface.
          const unsigned int n_nodes = chain.size();
          for (unsigned int k = 0; k < n_nodes; ++k)
            {
              const unsigned int g = chain[k];
              S.kernel.nodes.push_back(node_reference.size());
              node_reference.push_back(X_of(g));
              for (const unsigned int a : group_members[g])
                {
                  AssertThrow(surface_of_dof.emplace(vertices[a].dof_x, i).second,
                              ExcMessage("ContactInterfaces: a vertex on two "
                                         "contact surfaces."));
                  member_dof_x.push_back(vertices[a].dof_x);
                  member_dof_y.push_back(vertices[a].dof_y);
                }
              member_start.push_back(member_dof_x.size());
            }
          // Tributary reference lengths.
          S.tributary_length.assign(n_nodes, 0.);
          for (unsigned int s = 0; s < chain_faces.size(); ++s)
            {
              Tensor<1, 2> d =
                X_of(chain[(s + 1) % n_nodes]) - X_of(chain[s]);
              d[0]               = minimum_image(d[0], L);
              const double  half = 0.5 * d.norm();
              S.tributary_length[s] += half;
              S.tributary_length[(s + 1) % n_nodes] += half;
              S.length += 2. * half;
            }
        }

      for (unsigned int j = 0; j < specs.size(); ++j)
        spec_active.push_back(!surfaces[spec_surfaces[j][0]].kernel.nodes.empty() &&
                              !surfaces[spec_surfaces[j][1]].kernel.nodes.empty());

      std::vector<types::global_dof_index> extra;
      if (sliding > 0.)
        {
          const std::vector<char> in_band = select_band(dofs, sliding);
          if (band_mode)
            {
              for (unsigned int k = 0; k < in_band.size(); ++k)
                if (in_band[k])
                  for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
                    {
                      extra.push_back(member_dof_x[j]);
                      extra.push_back(member_dof_y[j]);
                    }
            }
        }
      if (!band_mode)
        {
          extra = member_dof_x;
          extra.insert(extra.end(), member_dof_y.begin(), member_dof_y.end());
        }
      std::sort(extra.begin(), extra.end());
      extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
      return extra;
    }

    std::vector<char>
    ContactInterfaces::select_band(const DofTables &dofs, const double sliding)
    {
      const unsigned int n = node_reference.size();
      const unsigned int n_members = member_dof_x.size();
      member_owned.assign(n_members, 0);
      for (unsigned int j = 0; j < n_members; ++j)
        member_owned[j] = dofs.locally_owned.is_element(member_dof_x[j]);
      node_counted.assign(n, 0);
      std::vector<char> has_owned(n, 0);
      for (unsigned int k = 0; k < n; ++k)
        {
          node_counted[k] = member_owned[member_start[k]];
          for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
            has_owned[k] |= member_owned[j];
        }
      const double L = period;

      // Per surface: which of its nodes are within the reach (reference x,
      // minimum image) of a node of its interface with an owned DoF.
      std::vector<std::vector<char>> selected(surfaces.size());
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        selected[i].assign(surfaces[i].kernel.nodes.size(), 0);
      for (unsigned int j = 0; j < specs.size(); ++j)
        {
          if (!spec_active[j])
            continue;
          double              h_max = 0.;
          std::vector<double> owned_x;
          for (const unsigned int i : spec_surfaces[j])
            {
              const auto        &nodes = surfaces[i].kernel.nodes;
              const unsigned int m     = nodes.size();
              const unsigned int n_seg = surfaces[i].kernel.periodic ? m : m - 1;
              for (unsigned int p = 0; p < n_seg; ++p)
                h_max = std::max(h_max,
                                 std::abs(minimum_image(node_reference[nodes[(p + 1) % m]][0] -
                                                          node_reference[nodes[p]][0],
                                                        L)));
              for (const unsigned int k : nodes)
                if (has_owned[k])
                  owned_x.push_back(node_reference[k][0]);
            }
          std::sort(owned_x.begin(), owned_x.end());
          const double reach = 6. * h_max + sliding;
          for (const unsigned int i : spec_surfaces[j])
            {
              surfaces[i].reach = std::max(surfaces[i].reach, 3. * h_max);
              if (owned_x.empty())
                continue;
              const auto &nodes = surfaces[i].kernel.nodes;
              for (unsigned int p = 0; p < nodes.size(); ++p)
                {
                  const double x  = node_reference[nodes[p]][0];
                  const auto   it = std::lower_bound(owned_x.begin(), owned_x.end(), x);
                  double       d  = std::numeric_limits<double>::max();
                  // The neighbours in the sorted list, and across the wrap.
                  for (const double y : {it != owned_x.end() ? *it : owned_x.front(),
                                         it != owned_x.begin() ? *(it - 1) : owned_x.back(),
                                         owned_x.front(),
                                         owned_x.back()})
                    d = std::min(d, std::abs(minimum_image(x - y, L)));
                  if (d <= reach)
                    selected[i][p] = 1;
                }
            }
        }

      // Pieces: the runs of selected nodes along each chain (cyclic for a
      // periodic surface), open surfaces with their end neighbours.
      std::vector<char> in_band(n, 0);
      bool              partial = false;
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        {
          Surface           &S     = surfaces[i];
          const auto        &nodes = S.kernel.nodes;
          const unsigned int m     = nodes.size();
          S.piece.assign(m, -1);
          S.position_in_piece.assign(m, -1);
          S.pieces.clear();
          const auto &sel = selected[i];
          unsigned int n_sel = std::count(sel.begin(), sel.end(), 1);
          if (n_sel == 0)
            {
              // A surface of an active interface this rank does not reach.
              for (unsigned int j = 0; j < specs.size(); ++j)
                if (spec_active[j] &&
                    (spec_surfaces[j][0] == i || spec_surfaces[j][1] == i))
                  partial = true;
              continue;
            }
          const auto add_piece = [&](const ContactSurface &c) {
            S.pieces.push_back(piece_surfaces.size());
            piece_surfaces.push_back(c);
            surface_of_piece.push_back(i);
          };
          if (n_sel == m)
            {
              for (unsigned int p = 0; p < m; ++p)
                {
                  S.piece[p]             = piece_surfaces.size();
                  S.position_in_piece[p] = p;
                  in_band[nodes[p]]      = 1;
                }
              add_piece(S.kernel);
              continue;
            }
          partial = true;
          // Start the walk after an unselected node (periodic) or at 0.
          unsigned int first = 0;
          if (S.kernel.periodic)
            while (sel[first])
              ++first;
          for (unsigned int q = 0; q < m;)
            {
              const unsigned int p = S.kernel.periodic ? (first + q) % m : q;
              if (!sel[p])
                {
                  ++q;
                  continue;
                }
              ContactSurface c;
              c.outward = S.kernel.outward;
              const unsigned int a = p;
              while (q < m && sel[S.kernel.periodic ? (first + q) % m : q])
                {
                  const unsigned int r = S.kernel.periodic ? (first + q) % m : q;
                  S.piece[r]             = piece_surfaces.size();
                  S.position_in_piece[r] = c.nodes.size();
                  c.nodes.push_back(nodes[r]);
                  in_band[nodes[r]] = 1;
                  ++q;
                }
              const unsigned int b = S.kernel.periodic ? (first + q - 1) % m : q - 1;
              if (S.kernel.periodic)
                {
                  c.before = nodes[(a + m - 1) % m];
                  c.after  = nodes[(b + 1) % m];
                }
              else
                {
                  c.before = a > 0 ? nodes[a - 1] : S.kernel.before;
                  c.after  = b + 1 < m ? nodes[b + 1] : S.kernel.after;
                }
              for (const unsigned int e : {c.before, c.after})
                if (e != ContactSurface::no_node)
                  in_band[e] = 1;
              add_piece(c);
            }
        }
      band_mode = Utilities::MPI::max(partial ? 1u : 0u, communicator) > 0;
      if (!band_mode)
        {
          for (auto &S : surfaces)
            {
              S.piece.clear();
              S.position_in_piece.clear();
              S.pieces.clear();
            }
          piece_surfaces.clear();
          surface_of_piece.clear();
          node_in_band.clear();
        }
      else
        {
          // Every pair of pieces of an interface's two surfaces.
          for (unsigned int j = 0; j < specs.size(); ++j)
            if (spec_active[j])
              for (const unsigned int a : surfaces[spec_surfaces[j][0]].pieces)
                for (const unsigned int b : surfaces[spec_surfaces[j][1]].pieces)
                  piece_pairs.push_back({a, b});
          node_in_band = in_band;
        }
      return in_band;
    }

    unsigned int
    ContactInterfaces::n_local_nodes() const
    {
      if (!band_mode)
        return node_reference.size();
      return std::count(node_in_band.begin(), node_in_band.end(), 1);
    }

    void
    ContactInterfaces::check_band() const
    {
      // The pieces' end nodes must stay beyond the contact distance of the
      // nodes with owned DoFs (current x, minimum image).
      for (unsigned int j = 0; j < specs.size(); ++j)
        {
          if (!spec_active[j])
            continue;
          for (const unsigned int i : spec_surfaces[j])
            for (const unsigned int c : surfaces[i].pieces)
              {
                const auto &piece = piece_surfaces[c];
                if (piece.periodic)
                  continue;
                for (const unsigned int e : {piece.nodes.front(), piece.nodes.back()})
                  for (const unsigned int t : spec_surfaces[j])
                    {
                      const Surface &T = surfaces[t];
                      for (unsigned int p = 0; p < T.kernel.nodes.size(); ++p)
                        {
                          const unsigned int k = T.kernel.nodes[p];
                          if (T.piece[p] < 0)
                            continue;
                          bool owned = false;
                          for (unsigned int m = member_start[k]; m < member_start[k + 1]; ++m)
                            owned |= member_owned[m];
                          if (!owned)
                            continue;
                          const double d = std::abs(minimum_image(
                            node_position[k][0] - node_position[e][0], period));
                          AssertThrow(
                            d >= T.reach,
                            ExcMessage(
                              "ContactInterfaces: the surfaces of interface '" +
                              specs[j].name + "' slid further than the ghost "
                              "band allows (a node at reference x = " +
                              std::to_string(1e6 * node_reference[k][0]) +
                              " um came within " + std::to_string(1e6 * d) +
                              " um of the end of the band); the band's "
                              "sliding allowance comes from the impact "
                              "velocity and the end time (doc/contact_kernel.md, "
                              "\"Ghost band\")."));
                        }
                    }
              }
        }
    }

    void
    ContactInterfaces::reduce_penetration(const MPI_Comm comm)
    {
      double local[2] = {0., kernel_result.converged ? 0. : 1.};
      if (kernel_active)
        for (const auto &S : surfaces)
          for (unsigned int p = 0; p < S.piece.size(); ++p)
            if (S.piece[p] >= 0 && node_counted[S.kernel.nodes[p]])
              {
                const double gap =
                  kernel_result.surfaces[S.piece[p]][S.position_in_piece[p]].gap;
                if (gap < 0.)
                  local[0] = std::max(local[0], -gap);
              }
      double global[2];
      Utilities::MPI::max(ArrayView<const double>(local, 2),
                          comm,
                          ArrayView<double>(global, 2));
      band_max_penetration = global[0];
      band_converged       = global[1] == 0.;
    }

    void
    ContactInterfaces::reinit(const DofTables         &dofs,
                              const ContactParameters &parameters,
                              const VectorType        &mass)
    {
      AssertThrow(mass.has_ghost_elements() ||
                    mass.get_partitioner()->n_ghost_indices() == 0,
                  ExcMessage("ContactInterfaces::reinit: update the ghost "
                             "values of the lumped mass first."));
      const unsigned int n_members = member_dof_x.size();
      member_local_x.resize(n_members);
      member_local_y.resize(n_members);
      member_mass.resize(n_members);
      const unsigned int n = node_reference.size();
      for (unsigned int k = 0; k < n; ++k)
        for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
          {
            if (band_mode && !node_in_band[k])
              {
                member_local_x[j] = member_local_y[j] =
                  numbers::invalid_unsigned_int;
                member_mass[j] = 0.;
                continue;
              }
            member_local_x[j] = dofs.local_index(member_dof_x[j]);
            member_local_y[j] = dofs.local_index(member_dof_y[j]);
            member_mass[j]    = mass.local_element(member_local_x[j]);
          }
      node_mass.assign(n, 0.);
      node_position.assign(n, Tensor<1, 2>());
      node_velocity.assign(n, Tensor<1, 2>());
      for (unsigned int k = 0; k < n; ++k)
        {
          if (band_mode && !node_in_band[k])
            continue;
          for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
            node_mass[k] += member_mass[j];
          AssertThrow(node_mass[k] > 0.,
                      ExcMessage("ContactInterfaces: a surface node without "
                                 "mass (assemble the lumped mass and update "
                                 "its ghosts before reinit())."));
        }

      std::vector<ContactSurface> kernel_surfaces;
      for (auto &s : surfaces)
        s.kernel_index = -1;
      std::vector<ContactPair> pairs;
      for (unsigned int j = 0; j < specs.size(); ++j)
        if (spec_active[j])
          {
            std::array<unsigned int, 2> k{};
            for (unsigned int side = 0; side < 2; ++side)
              {
                Surface &s = surfaces[spec_surfaces[j][side]];
                if (s.kernel_index < 0)
                  {
                    s.kernel_index = kernel_surfaces.size();
                    kernel_surfaces.push_back(s.kernel);
                  }
                k[side] = s.kernel_index;
              }
            pairs.push_back({k[0], k[1]});
          }
      if (band_mode)
        {
          kernel_surfaces = piece_surfaces;
          pairs           = piece_pairs;
        }
      kernel_active       = !pairs.empty();
      velocity_projection = parameters.velocity_projection;
      kernel_result       = ContactResult();
      if (kernel_active)
        kernel.reinit(parameters, kernel_surfaces, pairs, period, kernel_result);
      account              = ContactAccount();
      band_max_penetration = 0.;
      band_converged       = true;
    }

    double
    ContactInterfaces::correct(VectorType       &u,
                               VectorType       &v,
                               const VectorType &f,
                               const double      dt)
    {
      account.step_work = 0.;
      u.update_ghost_values();
      v.update_ghost_values();
      if (band_mode)
        return correct_band(u, v, f, dt);
      if (!kernel_active)
        return 0.;
      gather_nodes(u, v);
      kernel.correct({make_array_view(node_position),
                      make_array_view(node_velocity),
                      make_array_view(node_mass),
                      dt},
                     kernel_result);
      if (!kernel_result.converged)
        ++account.unconverged_steps;

      // Every rank applies the same increments to all its local entries
      // (owned and ghost): the ghosts stay equal to their owners' values.
      // Energy (doc/contact_kernel.md, "Energy"): the work m Δv · v' on
      // every member (the same sum on every rank), and the loss
      // ½ m |Δv|² + ½ Δt f^n · Δv + f^n · Δs, whose force terms are summed
      // over the owned members only (f holds owned values).
      const auto &ids = kernel_result.node_ids;
      for (unsigned int l = 0; l < ids.size(); ++l)
        {
          const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
          const Tensor<1, 2> &ds = kernel_result.position_increment[l];
          if (dv.norm_square() == 0. && ds.norm_square() == 0.)
            continue;
          const unsigned int k = ids[l];
          for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
            {
              const unsigned int ix = member_local_x[j], iy = member_local_y[j];
              double &vx = v.local_element(ix);
              double &vy = v.local_element(iy);
              vx += dv[0];
              vy += dv[1];
              account.step_work += member_mass[j] * (vx * dv[0] + vy * dv[1]);
              account.loss += 0.5 * member_mass[j] * dv.norm_square();
              if (ix < f.locally_owned_size())
                account.owned_loss +=
                  f.local_element(ix) * (0.5 * dt * dv[0] + ds[0]);
              if (iy < f.locally_owned_size())
                account.owned_loss +=
                  f.local_element(iy) * (0.5 * dt * dv[1] + ds[1]);
              u.local_element(ix) += dt * dv[0] + ds[0];
              u.local_element(iy) += dt * dv[1] + ds[1];
            }
        }
      account.work += account.step_work;
      return kernel_result.max_penetration;
    }

    double
    ContactInterfaces::correct_band(VectorType       &u,
                                    VectorType       &v,
                                    const VectorType &f,
                                    const double      dt)
    {
      // Each rank corrects its band and keeps the increments of the DoFs it
      // owns; the sums every rank used to make alike are reduced.
      double sums[2] = {0., 0.}; // work m Δv · v', loss ½ m |Δv|²
      if (kernel_active)
        {
          gather_nodes(u, v);
          check_band();
          kernel.correct({make_array_view(node_position),
                          make_array_view(node_velocity),
                          make_array_view(node_mass),
                          dt},
                         kernel_result);
          const auto &ids = kernel_result.node_ids;
          for (unsigned int l = 0; l < ids.size(); ++l)
            {
              const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
              const Tensor<1, 2> &ds = kernel_result.position_increment[l];
              if (dv.norm_square() == 0. && ds.norm_square() == 0.)
                continue;
              const unsigned int k = ids[l];
              for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
                {
                  if (!member_owned[j])
                    continue;
                  const unsigned int ix = member_local_x[j], iy = member_local_y[j];
                  double &vx = v.local_element(ix);
                  double &vy = v.local_element(iy);
                  vx += dv[0];
                  vy += dv[1];
                  sums[0] += member_mass[j] * (vx * dv[0] + vy * dv[1]);
                  sums[1] += 0.5 * member_mass[j] * dv.norm_square();
                  account.owned_loss +=
                    f.local_element(ix) * (0.5 * dt * dv[0] + ds[0]) +
                    f.local_element(iy) * (0.5 * dt * dv[1] + ds[1]);
                  u.local_element(ix) += dt * dv[0] + ds[0];
                  u.local_element(iy) += dt * dv[1] + ds[1];
                }
            }
        }
      reduce_penetration(communicator);
      if (!band_converged)
        ++account.unconverged_steps;
      Utilities::MPI::sum(ArrayView<const double>(sums, 2),
                          communicator,
                          ArrayView<double>(sums, 2));
      account.step_work = sums[0];
      account.loss += sums[1];
      account.work += account.step_work;
      u.update_ghost_values();
      v.update_ghost_values();
      return band_max_penetration;
    }

    void
    ContactInterfaces::gather_nodes(const VectorType &u, const VectorType &v)
    {
      const unsigned int n = node_reference.size();
      for (unsigned int k = 0; k < n; ++k)
        {
          if (band_mode && !node_in_band[k])
            continue;
          Tensor<1, 2> mu, mv;
          for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
            {
              const double m = member_mass[j];
              mu[0] += m * u.local_element(member_local_x[j]);
              mu[1] += m * u.local_element(member_local_y[j]);
              mv[0] += m * v.local_element(member_local_x[j]);
              mv[1] += m * v.local_element(member_local_y[j]);
            }
          node_position[k] = node_reference[k] + mu / node_mass[k];
          node_velocity[k] = mv / node_mass[k];
        }
    }

    void
    ContactInterfaces::project_velocities(const VectorType &u,
                                          VectorType       &v,
                                          const double      dt)
    {
      if (band_mode)
        {
          if (velocity_projection)
            project_velocities_band(u, v, dt);
          return;
        }
      if (!kernel_active || !velocity_projection)
        return;
      v.update_ghost_values();
      gather_nodes(u, v);
      kernel.project_velocities({make_array_view(node_position),
                                 make_array_view(node_velocity),
                                 make_array_view(node_mass),
                                 dt},
                                kernel_result);
      // The same Δv on every member, the same sums on every rank. Energy as
      // for correct() (no displacement, no force terms): work m Δv · v', the
      // impulse times the velocity after (the friction dissipation of the
      // projection; ~0 for its normal part, which stops the approach), and
      // loss ½ m |Δv|²; work − loss is the change of kinetic energy.
      double      work = 0.;
      account.last_projection_loss = 0.;
      const auto &ids  = kernel_result.node_ids;
      for (unsigned int l = 0; l < ids.size(); ++l)
        {
          const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
          if (dv.norm_square() == 0.)
            continue;
          const unsigned int k = ids[l];
          for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
            {
              double &vx = v.local_element(member_local_x[j]);
              double &vy = v.local_element(member_local_y[j]);
              vx += dv[0];
              vy += dv[1];
              work += member_mass[j] * (vx * dv[0] + vy * dv[1]);
              account.loss += 0.5 * member_mass[j] * dv.norm_square();
              account.last_projection_loss += 0.5 * member_mass[j] * dv.norm_square();
            }
        }
      account.step_work += work;
      account.work += work;
    }

    void
    ContactInterfaces::project_velocities_band(const VectorType &u,
                                               VectorType       &v,
                                               const double      dt)
    {
      v.update_ghost_values();
      double sums[2] = {0., 0.}; // work, ½ m |Δv|²
      if (kernel_active)
        {
          gather_nodes(u, v);
          kernel.project_velocities({make_array_view(node_position),
                                     make_array_view(node_velocity),
                                     make_array_view(node_mass),
                                     dt},
                                    kernel_result);
          const auto &ids = kernel_result.node_ids;
          for (unsigned int l = 0; l < ids.size(); ++l)
            {
              const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
              if (dv.norm_square() == 0.)
                continue;
              const unsigned int k = ids[l];
              for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
                {
                  if (!member_owned[j])
                    continue;
                  double &vx = v.local_element(member_local_x[j]);
                  double &vy = v.local_element(member_local_y[j]);
                  vx += dv[0];
                  vy += dv[1];
                  sums[0] += member_mass[j] * (vx * dv[0] + vy * dv[1]);
                  sums[1] += 0.5 * member_mass[j] * dv.norm_square();
                }
            }
        }
      Utilities::MPI::sum(ArrayView<const double>(sums, 2),
                          communicator,
                          ArrayView<double>(sums, 2));
      account.last_projection_loss = sums[1];
      account.loss += sums[1];
      account.step_work += sums[0];
      account.work += sums[0];
      v.update_ghost_values();
    }

    double
    ContactInterfaces::loss(const MPI_Comm comm) const
    {
      // The last projection's ½ m |Δv|² is the reversible ⅛ Δt² f²/m of the
      // nodes pressed now (doc/contact_kernel.md, "Energy"): the next step's
      // correction gives it back; what is left is lost.
      return account.loss - account.last_projection_loss +
             Utilities::MPI::sum(account.owned_loss, comm) -
             account.work;
    }

    void
    ContactInterfaces::write_log(std::ostream      &out,
                                 const unsigned int step,
                                 const double       time) const
    {
      for (const auto &e : kernel_result.log)
        {
          const Surface *surface = nullptr;
          if (band_mode)
            surface = &surfaces[surface_of_piece[e.slave_surface]];
          else
            for (const auto &t : surfaces)
              if (t.kernel_index == int(e.slave_surface))
                surface = &t;
          const unsigned int k =
            band_mode ? piece_surfaces[e.slave_surface].nodes[e.slave] :
                        surface->kernel.nodes[e.slave];
          out << step << ',' << 1e6 * time << ',' << int(surface->boundary_id)
              << ',' << 1e6 * node_reference[k][0] << ','
              << 1e6 * node_position[k][0] << ',' << e.master_a << ','
              << e.master_b << ',' << e.xi << ',' << 1e6 * e.start_gap << ','
              << 1e6 * e.depth << ',' << 1e6 * e.shift << ','
              << e.normal_impulse << ',' << e.tangential_impulse << ','
              << e.work << ',' << e.n_sweeps << '\n';
        }
    }

    std::vector<double>
    ContactInterfaces::node_tributary_lengths() const
    {
      std::vector<double> length(node_reference.size(), 0.);
      for (const Surface &s : surfaces)
        for (unsigned int p = 0; p < s.kernel.nodes.size(); ++p)
          length[s.kernel.nodes[p]] = s.tributary_length[p];
      return length;
    }

    std::vector<ContactInterfaces::InterfaceMeasures>
    ContactInterfaces::measure(const VectorType &u) const
    {
      if (band_mode)
        return measure_band(u);
      std::vector<InterfaceMeasures> out(specs.size());
      if (!kernel_active || kernel_result.surfaces.empty())
        return out;
      // Length-weighted mean x displacement of a surface.
      const auto mean_ux = [&](const Surface &s) {
        double sum = 0.;
        for (unsigned int p = 0; p < s.kernel.nodes.size(); ++p)
          {
            const unsigned int k  = s.kernel.nodes[p];
            double             mu = 0.;
            for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
              mu += member_mass[j] * u.local_element(member_local_x[j]);
            sum += s.tributary_length[p] * mu / node_mass[k];
          }
        return sum / s.length;
      };
      for (unsigned int j = 0; j < specs.size(); ++j)
        {
          if (!spec_active[j])
            continue;
          auto                 &m = out[j];
          Tensor<1, 2>          force[2];
          const Surface        *side[2];
          for (unsigned int t = 0; t < 2; ++t)
            {
              const Surface &s = surfaces[spec_surfaces[j][t]];
              side[t]          = &s;
              const auto &nodes = kernel_result.surfaces[s.kernel_index];
              double      in_contact = 0.;
              for (unsigned int p = 0; p < nodes.size(); ++p)
                {
                  force[t] += nodes[p].force;
                  if (nodes[p].status & (ContactStatus::slave | ContactStatus::master))
                    in_contact += s.tributary_length[p];
                  if (nodes[p].gap < 0.)
                    m.max_penetration = std::max(m.max_penetration, -nodes[p].gap);
                }
              m.contact_area_fraction += 0.5 * in_contact / s.length;
            }
          const double width = period > 0. ? period : side[0]->length;
          // The two sides' totals are opposite to round-off (Σ m Δv = 0):
          // take the mean of both readings.
          m.normal_traction = 0.5 * (force[1][1] - force[0][1]) / width;
          const unsigned int spec_side =
            side[0]->body == 1 && side[1]->body != 1 ? 0 : 1;
          m.shear_traction =
            0.5 * (force[spec_side][0] - force[1 - spec_side][0]) / width;
          m.friction_coefficient = m.normal_traction > 0. ?
                                     std::abs(m.shear_traction) / m.normal_traction :
                                     0.;
          m.sliding = mean_ux(*side[1]) - mean_ux(*side[0]);
        }
      return out;
    }

    std::vector<ContactInterfaces::InterfaceMeasures>
    ContactInterfaces::measure_band(const VectorType &u) const
    {
      // What measure() sums over whole surfaces, summed over the nodes each
      // rank counts: per interface and side the force (x, y), the length in
      // contact and the length-weighted x displacement; the penetration's
      // maximum.
      const unsigned int  n_specs = specs.size();
      std::vector<double> sums(8 * n_specs, 0.), maxima(n_specs, 0.);
      const bool have_result = kernel_active && !kernel_result.surfaces.empty();
      for (unsigned int j = 0; j < n_specs; ++j)
        {
          if (!spec_active[j] || !have_result)
            continue;
          for (unsigned int t = 0; t < 2; ++t)
            {
              const Surface &s = surfaces[spec_surfaces[j][t]];
              for (unsigned int p = 0; p < s.piece.size(); ++p)
                {
                  const unsigned int k = s.kernel.nodes[p];
                  if (s.piece[p] < 0 || !node_counted[k])
                    continue;
                  const auto &r =
                    kernel_result.surfaces[s.piece[p]][s.position_in_piece[p]];
                  sums[8 * j + 2 * t] += r.force[0];
                  sums[8 * j + 2 * t + 1] += r.force[1];
                  if (r.status & (ContactStatus::slave | ContactStatus::master))
                    sums[8 * j + 4 + t] += s.tributary_length[p];
                  if (r.gap < 0.)
                    maxima[j] = std::max(maxima[j], -r.gap);
                  double mu = 0.;
                  for (unsigned int m = member_start[k]; m < member_start[k + 1]; ++m)
                    mu += member_mass[m] * u.local_element(member_local_x[m]);
                  sums[8 * j + 6 + t] += s.tributary_length[p] * mu / node_mass[k];
                }
            }
        }
      Utilities::MPI::sum(ArrayView<const double>(sums), communicator, ArrayView<double>(sums));
      Utilities::MPI::max(ArrayView<const double>(maxima), communicator, ArrayView<double>(maxima));
      std::vector<InterfaceMeasures> out(n_specs);
      for (unsigned int j = 0; j < n_specs; ++j)
        {
          if (!spec_active[j])
            continue;
          auto          &m = out[j];
          const Surface *side[2] = {&surfaces[spec_surfaces[j][0]],
                                    &surfaces[spec_surfaces[j][1]]};
          const double  *q = &sums[8 * j];
          m.contact_area_fraction =
            0.5 * q[4] / side[0]->length + 0.5 * q[5] / side[1]->length;
          m.max_penetration     = maxima[j];
          const double width    = period > 0. ? period : side[0]->length;
          m.normal_traction     = 0.5 * (q[3] - q[1]) / width;
          const unsigned int ss = side[0]->body == 1 && side[1]->body != 1 ? 0 : 1;
          m.shear_traction      = 0.5 * (q[2 * ss] - q[2 * (1 - ss)]) / width;
          m.friction_coefficient = m.normal_traction > 0. ?
                                     std::abs(m.shear_traction) / m.normal_traction :
                                     0.;
          m.sliding = q[7] / side[1]->length - q[6] / side[0]->length;
        }
      return out;
    }

    bool
    ContactInterfaces::penetration_exceeded(const double tolerance) const
    {
      if (band_mode)
        return band_max_penetration > tolerance;
      return kernel_active && kernel_result.max_penetration > tolerance;
    }

    std::string
    ContactInterfaces::penetration_diagnostic() const
    {
      std::ostringstream s;
      if (band_mode)
        {
          // Collective: the rank that counts the deepest node says where.
          std::string here;
          for (unsigned int i = 0; i < surfaces.size() && here.empty(); ++i)
            {
              const Surface &S = surfaces[i];
              for (unsigned int p = 0; p < S.piece.size() && kernel_active; ++p)
                {
                  const unsigned int k = S.kernel.nodes[p];
                  if (S.piece[p] < 0 || !node_counted[k])
                    continue;
                  const double gap =
                    kernel_result.surfaces[S.piece[p]][S.position_in_piece[p]].gap;
                  if (gap < 0. && -gap >= band_max_penetration)
                    {
                      std::string name;
                      for (unsigned int j = 0; j < specs.size(); ++j)
                        if (spec_surfaces[j][0] == i || spec_surfaces[j][1] == i)
                          name = specs[j].name;
                      s << "contact penetration " << band_max_penetration
                        << " m on interface '" << name
                        << "', surface (boundary id) " << int(S.boundary_id)
                        << ", node at reference x = " << node_reference[k][0] * 1e6
                        << " um, y = " << node_reference[k][1] * 1e6
                        << " um (current x = " << node_position[k][0] * 1e6
                        << " um), after " << kernel_result.n_sweeps << " sweep(s)"
                        << (band_converged ? "" : ", not converged");
                      here = s.str();
                      break;
                    }
                }
            }
          for (const auto &r : Utilities::MPI::all_gather(communicator, here))
            if (!r.empty())
              return r;
          return "contact penetration " + std::to_string(band_max_penetration) + " m";
        }
      if (!kernel_active)
        return "no active contact interface";
      const unsigned int ks = kernel_result.max_penetration_surface;
      const unsigned int kn = kernel_result.max_penetration_node;
      const Surface     *surface = nullptr;
      for (const auto &t : surfaces)
        if (t.kernel_index == int(ks))
          surface = &t;
      std::string name;
      for (unsigned int j = 0; j < specs.size(); ++j)
        if (spec_active[j] &&
            (surfaces[spec_surfaces[j][0]].kernel_index == int(ks) ||
             surfaces[spec_surfaces[j][1]].kernel_index == int(ks)))
          name += (name.empty() ? "" : ", ") + specs[j].name;
      const unsigned int k = surface->kernel.nodes[kn];
      s << "contact penetration " << kernel_result.max_penetration
        << " m on interface '" << name << "', surface (boundary id) "
        << int(surface->boundary_id) << ", node at reference x = "
        << node_reference[k][0] * 1e6 << " um, y = " << node_reference[k][1] * 1e6
        << " um (current x = " << node_position[k][0] * 1e6 << " um), after "
        << kernel_result.n_sweeps << " sweep(s)"
        << (kernel_result.converged ? "" : ", not converged");
      return s.str();
    }

    void
    ContactInterfaces::status_field(VectorType &field) const
    {
      field = 0.;
      if (!kernel_active)
        return;
      if (band_mode)
        {
          for (const auto &s : surfaces)
            for (unsigned int p = 0; p < s.piece.size(); ++p)
              {
                if (s.piece[p] < 0)
                  continue;
                const auto &r =
                  kernel_result.surfaces[s.piece[p]][s.position_in_piece[p]];
                const unsigned int k = s.kernel.nodes[p];
                for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
                  {
                    field.local_element(member_local_x[j]) = r.status;
                    field.local_element(member_local_y[j]) =
                      r.normal_force / s.tributary_length[p];
                  }
              }
          return;
        }
      for (const auto &s : surfaces)
        {
          if (s.kernel_index < 0)
            continue;
          const auto &nodes = kernel_result.surfaces[s.kernel_index];
          for (unsigned int p = 0; p < nodes.size(); ++p)
            {
              const unsigned int k = s.kernel.nodes[p];
              for (unsigned int j = member_start[k]; j < member_start[k + 1]; ++j)
                {
                  field.local_element(member_local_x[j]) = nodes[p].status;
                  field.local_element(member_local_y[j]) =
                    nodes[p].normal_force / s.tributary_length[p];
                }
            }
        }
    }
  } // namespace Physics
} // namespace GrainShear
