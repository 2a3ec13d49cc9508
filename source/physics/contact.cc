#include <deal.II/base/exceptions.h>

#include <grainshear/physics/contact.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace GrainShear
{
  namespace Physics
  {
    using namespace dealii;

    namespace
    {
      constexpr double infinity = std::numeric_limits<double>::infinity();

      /// Gauss-Seidel iterations over the contacts per sweep at most (not a
      /// physical parameter: a cap; they stop on iteration_tolerance).
      constexpr unsigned int max_iterations = 500;
      /// They stop when no contact penetrates, nor pushes with its gap open,
      /// by more than this share of the penetration tolerance (and no
      /// friction impulse changes by more than the same in gap units).
      constexpr double iteration_tolerance = 1e-3;
      /// Gauss-Seidel passes before ContactKernel::solve_coupled() is first
      /// tried, and between two tries, and the largest set it solves.
      constexpr unsigned int coupled_solve_after    = 19;
      constexpr unsigned int coupled_solve_interval = 40;
      constexpr unsigned int max_coupled_contacts   = 64;

      /// Projection parameters a hair outside [0, 1] still count as on the
      /// segment, so a node exactly above a master node is not lost to
      /// round-off between its two segments.
      constexpr double xi_slack = 1e-12;

      /**
       * One row of a coupled set of contact constraints: the value to bring
       * to zero (a gap or a normal velocity), how it is measured on its
       * nodes (Σ_p measure(p) y_p · measure_normal), how an impulse λ of the
       * row moves them (Δy_p = scale push(p) λ push_normal / m_p), and the
       * row's impulse so far.
       */
      struct CoupledRow
      {
        std::array<unsigned int, 3> node;
        std::array<double, 3>       measure, push;
        Tensor<1, 2>                measure_normal, push_normal;
        double                      value  = 0.;
        double                      lambda = 0.;
      };

      /**
       * Complete @p cluster (the slow constraints, numbers below @p n)
       * with the constraints from @p first on that share a node with one of
       * them (@p nodes_of: a constraint's three nodes); false if it would
       * exceed max_coupled_contacts.
       */
      template <typename NodesOf>
      bool
      add_neighbours(std::vector<std::size_t> &cluster,
                     const std::size_t         n,
                     const NodesOf            &nodes_of,
                     const std::size_t         first = 0)
      {
        const std::size_t n_slow = cluster.size();
        if (n_slow > max_coupled_contacts)
          return false;
        std::vector<bool> in(n, false);
        for (const std::size_t k : cluster)
          in[k] = true;
        for (std::size_t k = first; k < n; ++k)
          {
            if (in[k])
              continue;
            bool shares = false;
            for (std::size_t i = 0; i < n_slow && !shares; ++i)
              for (const unsigned int p : nodes_of(cluster[i]))
                for (const unsigned int q : nodes_of(k))
                  shares = shares || p == q;
            if (shares)
              cluster.push_back(k);
            if (cluster.size() > max_coupled_contacts)
              return false;
          }
        return true;
      }

      /**
       * The impulse changes @p delta that bring every row's value to zero at
       * once on the linear coupling A_jk = ∂value_j/∂λ_k with λ + Δλ ≥ 0: an
       * active set from all rows, in which the row whose impulse would turn
       * most tensile leaves (Δλ = −λ) and the rest is solved again. Returns
       * false (and changes nothing) if the set is singular or empty.
       */
      bool
      coupled_impulses(const std::vector<CoupledRow> &rows,
                       const std::vector<double>     &m,
                       const double                   scale,
                       std::vector<double>           &delta)
      {
        const unsigned int n = rows.size();
        if (n == 0)
          return false;
        std::vector<double> A(n * n, 0.);
        for (unsigned int j = 0; j < n; ++j)
          for (unsigned int k = 0; k < n; ++k)
            {
              const double nn = rows[j].measure_normal * rows[k].push_normal;
              for (unsigned int p = 0; p < 3; ++p)
                for (unsigned int q = 0; q < 3; ++q)
                  if (rows[j].node[p] == rows[k].node[q])
                    A[j * n + k] += scale * rows[j].measure[p] * rows[k].push[q] *
                                    nn / m[rows[j].node[p]];
            }

        // Active set: solve A Δλ = −value on the rows that keep pushing; a
        // row whose impulse would turn tensile leaves with λ = 0.
        std::vector<bool>   acting(n, true);
        delta.assign(n, 0.);
        for (unsigned int round = 0; round <= n; ++round)
          {
            std::vector<unsigned int> in;
            for (unsigned int j = 0; j < n; ++j)
              if (acting[j])
                in.push_back(j);
            const unsigned int  n_in = in.size();
            std::vector<double> M(n_in * n_in), b(n_in);
            for (unsigned int i = 0; i < n_in; ++i)
              {
                b[i] = -rows[in[i]].value;
                for (unsigned int j = 0; j < n; ++j)
                  if (!acting[j])
                    b[i] += A[in[i] * n + j] * rows[j].lambda;
                for (unsigned int l = 0; l < n_in; ++l)
                  M[i * n_in + l] = A[in[i] * n + in[l]];
              }
            // Gaussian elimination with partial pivoting.
            double largest = 0.;
            for (unsigned int i = 0; i < n_in; ++i)
              largest = std::max(largest, std::abs(M[i * n_in + i]));
            for (unsigned int col = 0; col < n_in; ++col)
              {
                unsigned int pivot = col;
                for (unsigned int i = col + 1; i < n_in; ++i)
                  if (std::abs(M[i * n_in + col]) > std::abs(M[pivot * n_in + col]))
                    pivot = i;
                if (!(std::abs(M[pivot * n_in + col]) > 1e-12 * largest))
                  return false; // singular: leave it to the iteration
                if (pivot != col)
                  {
                    for (unsigned int l = 0; l < n_in; ++l)
                      std::swap(M[col * n_in + l], M[pivot * n_in + l]);
                    std::swap(b[col], b[pivot]);
                  }
                for (unsigned int i = col + 1; i < n_in; ++i)
                  {
                    const double f = M[i * n_in + col] / M[col * n_in + col];
                    for (unsigned int l = col; l < n_in; ++l)
                      M[i * n_in + l] -= f * M[col * n_in + l];
                    b[i] -= f * b[col];
                  }
              }
            for (unsigned int i = n_in; i-- > 0;)
              {
                double s = b[i];
                for (unsigned int l = i + 1; l < n_in; ++l)
                  s -= M[i * n_in + l] * b[l];
                b[i] = s / M[i * n_in + i];
              }
            // The most tensile leaves, and the rest is solved again.
            unsigned int worst    = n;
            double       worst_lambda = 0.;
            for (unsigned int i = 0; i < n_in; ++i)
              {
                const double lambda = rows[in[i]].lambda + b[i];
                if (lambda < worst_lambda)
                  {
                    worst        = in[i];
                    worst_lambda = lambda;
                  }
              }
            if (worst == n)
              {
                for (unsigned int j = 0; j < n; ++j)
                  delta[j] = -rows[j].lambda;
                for (unsigned int i = 0; i < n_in; ++i)
                  delta[in[i]] = b[i];
                break;
              }
            acting[worst] = false;
            if (round == n)
              return false;
          }
        return true;
      }
    } // namespace

    void
    ContactAccount::save(StateRecords &records) const
    {
      records.put_value("work", work);
      records.put_value("step work", step_work);
      records.put_value("loss", loss);
      records.put_sum("owned loss", owned_loss);
      records.put_value("last projection loss", last_projection_loss);
      records.put_value("unconverged steps", unconverged_steps);
    }

    void
    ContactAccount::load(const StateRecords &records)
    {
      work                 = records.get_value<double>("work");
      step_work            = records.get_value<double>("step work");
      loss                 = records.get_value<double>("loss");
      owned_loss           = records.get_sum("owned loss");
      last_projection_loss = records.get_value<double>("last projection loss");
      unconverged_steps    = records.get_value<unsigned int>("unconverged steps");
    }

    void
    ContactParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Physics");
      prm.enter_subsection("Contact");
      prm.add_parameter("Friction coefficient",
                        friction_coefficient,
                        "Coulomb mu of the contact law (Sec. 2.4); the "
                        "paper uses 0 (Sec. 3.1): friction then emerges "
                        "from roughness and plasticity.",
                        Patterns::Double(0., 10.));
      prm.add_parameter("Symmetric",
                        symmetric,
                        "Two passes per sweep, each surface of a pair slave "
                        "once, so neither penetrates the other (Sec. 2.4).",
                        Patterns::Bool());
      prm.add_parameter("Maximum sweeps",
                        max_sweeps,
                        "Sweeps (one or two passes) at most per time step; "
                        "repeated while a node still penetrates by more "
                        "than the tolerance. The penetration left is "
                        "reported.",
                        Patterns::Integer(1, 100));
      prm.add_parameter("Penetration tolerance",
                        penetration_tolerance,
                        "Penetration left that ends the sweeps, relative to "
                        "the shortest contact segment (numerical, not "
                        "physical).",
                        Patterns::Double(0., 1.));
      prm.add_parameter("Capture depth",
                        capture_depth,
                        "How far behind a master segment, relative to its "
                        "length, a node still counts as penetrating it "
                        "(numerical, not physical; must exceed the largest "
                        "penetration in one step).",
                        Patterns::Double(1e-3, 1.));
      prm.add_parameter("Penetration stop",
                        penetration_stop,
                        "A run stops (after writing its fields) when a node "
                        "is left deeper than this in the other surface after "
                        "the correction, relative to Geometry/Stack/Element "
                        "size for the contact interfaces and to Geometry/"
                        "Polycrystal/Element size for the crack faces "
                        "(dimensionless).",
                        Patterns::Double(0., 10.));
      prm.add_parameter("Debug log",
                        debug_log,
                        "Write every contact update of every step to "
                        "contact_log.csv in the output directory: start-of-"
                        "step gap g0 and predicted depth (um), the depth "
                        "removed by position only (um), normal and "
                        "tangential impulse (N s/m) and the work of the "
                        "impulses (J/m). For diagnosing a contact; large "
                        "files, slow.",
                        Patterns::Bool());
      prm.add_parameter("Velocity projection",
                        velocity_projection,
                        "At the end of each step, remove the approaching "
                        "normal velocity that the second half kick of the "
                        "bulk forces gives the nodes pressed together "
                        "(RATTLE; doc/contact_kernel.md). Without it the "
                        "full-step kinetic energy of pressed nodes exceeds "
                        "the true one by dt^2 f^2/(8 m). A switch for "
                        "comparisons; keep it on.",
                        Patterns::Bool());
      prm.leave_subsection();
      prm.leave_subsection();
    }

    bool
    ContactKernel::is_slave(const unsigned int surface, const unsigned int k) const
    {
      // An end node that goes on into a geometry-only neighbour is held by
      // what that neighbour stands for (a bonded facet), not by contact.
      const ContactSurface &S = surfaces[surface];
      return !((k == 0 && S.before != ContactSurface::no_node) ||
               (k + 1 == S.nodes.size() && S.after != ContactSurface::no_node));
    }

    Tensor<1, 2>
    ContactKernel::minimum_image(Tensor<1, 2> d) const
    {
      // Fast path for the usual |d_x| <= L/2; std::round only beyond.
      if (period > 0. && std::abs(d[0]) > 0.5 * period)
        d[0] -= period * std::round(d[0] / period);
      return d;
    }

    Tensor<1, 2>
    ContactKernel::outward_normal(const unsigned int  surface,
                                  const Tensor<1, 2> &d) const
    {
      const double length = d.norm();
      Tensor<1, 2> n;
      if (surfaces[surface].outward == ContactSurface::Outward::left)
        {
          n[0] = -d[1] / length;
          n[1] = d[0] / length;
        }
      else
        {
          n[0] = d[1] / length;
          n[1] = -d[0] / length;
        }
      return n;
    }

    void
    ContactKernel::reinit(const ContactParameters           &parameters,
                          const std::vector<ContactSurface> &surface_list,
                          const std::vector<ContactPair>    &pair_list,
                          const double                       L,
                          ContactResult                     &result)
    {
      AssertThrow(parameters.capture_depth > 0. &&
                    parameters.capture_depth <= 1. &&
                    parameters.max_sweeps >= 1 &&
                    parameters.friction_coefficient >= 0.,
                  ExcMessage("ContactKernel: capture depth must be in (0, 1], "
                             "max sweeps >= 1, friction coefficient >= 0."));
      AssertThrow(L >= 0., ExcMessage("ContactKernel: period < 0."));
      prm      = parameters;
      period   = L;
      surfaces = surface_list;
      pairs    = pair_list;
      for (const auto &p : pairs)
        AssertThrow(p.first < surfaces.size() && p.second < surfaces.size() &&
                      p.first != p.second,
                    ExcMessage("ContactKernel: a pair must name two "
                               "different surfaces of the list."));

      // Local numbering: every surface node once, in increasing id order.
      result.node_ids.clear();
      for (const auto &s : surfaces)
        {
          AssertThrow(!s.nodes.empty(),
                      ExcMessage("ContactKernel: a surface without nodes."));
          AssertThrow(!s.periodic || period > 0.,
                      ExcMessage("ContactKernel: a periodic surface needs a "
                                 "period L > 0."));
          AssertThrow(!(s.periodic || s.closed) || s.nodes.size() >= 3,
                      ExcMessage("ContactKernel: a periodic or closed surface "
                                 "needs at least three nodes."));
          AssertThrow(!(s.periodic && s.closed),
                      ExcMessage("ContactKernel: a surface is periodic or "
                                 "closed, not both."));
          result.node_ids.insert(result.node_ids.end(),
                                 s.nodes.begin(),
                                 s.nodes.end());
          AssertThrow((s.before == ContactSurface::no_node &&
                       s.after == ContactSurface::no_node) ||
                        (!s.periodic && !s.closed && s.nodes.size() >= 2),
                      ExcMessage("ContactKernel: end neighbours need an open "
                                 "surface of two nodes or more."));
          for (const unsigned int g : {s.before, s.after})
            if (g != ContactSurface::no_node)
              {
                AssertThrow(std::find(s.nodes.begin(), s.nodes.end(), g) ==
                              s.nodes.end(),
                            ExcMessage("ContactKernel: an end neighbour is a "
                                       "node of its own surface."));
                result.node_ids.push_back(g);
              }
        }
      std::sort(result.node_ids.begin(), result.node_ids.end());
      result.node_ids.erase(std::unique(result.node_ids.begin(),
                                        result.node_ids.end()),
                            result.node_ids.end());
      const unsigned int n_local = result.node_ids.size();

      local.assign(surfaces.size(), {});
      position_in.assign(surfaces.size(), std::vector<int>(n_local, -1));
      seg_a.assign(surfaces.size(), {});
      n_contact_segments.clear();
      seg_b.assign(surfaces.size(), {});
      seg_prev.assign(surfaces.size(), {});
      seg_next.assign(surfaces.size(), {});
      unsigned int max_segments = 0, max_nodes = 0;
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        {
          const auto &nodes = surfaces[i].nodes;
          for (unsigned int k = 0; k < nodes.size(); ++k)
            {
              const unsigned int l = std::lower_bound(result.node_ids.begin(),
                                                      result.node_ids.end(),
                                                      nodes[k]) -
                                     result.node_ids.begin();
              AssertThrow(position_in[i][l] < 0,
                          ExcMessage("ContactKernel: surface " +
                                     std::to_string(i) + " lists node " +
                                     std::to_string(nodes[k]) + " twice."));
              local[i].push_back(l);
              position_in[i][l] = k;
            }
          const unsigned int n_nodes = nodes.size();
          const bool loop = surfaces[i].periodic || surfaces[i].closed;
          const unsigned int n_seg = loop ? n_nodes : n_nodes - 1;
          for (unsigned int e = 0; e < n_seg; ++e)
            {
              seg_a[i].push_back(local[i][e]);
              seg_b[i].push_back(local[i][(e + 1) % n_nodes]);
              seg_prev[i].push_back(e > 0 ? int(e) - 1 : (loop ? n_seg - 1 : -1));
              seg_next[i].push_back(e + 1 < n_seg ? int(e) + 1 : (loop ? 0 : -1));
            }
          // Geometry-only segments to the end neighbours, after the
          // contact segments: linked as neighbours, never hashed.
          n_contact_segments.push_back(n_seg);
          const auto local_of = [&](const unsigned int id) {
            return static_cast<unsigned int>(
              std::lower_bound(result.node_ids.begin(),
                               result.node_ids.end(),
                               id) -
              result.node_ids.begin());
          };
          if (surfaces[i].before != ContactSurface::no_node)
            {
              seg_prev[i][0] = seg_a[i].size();
              seg_a[i].push_back(local_of(surfaces[i].before));
              seg_b[i].push_back(local[i][0]);
              seg_prev[i].push_back(-1);
              seg_next[i].push_back(-1);
            }
          if (surfaces[i].after != ContactSurface::no_node)
            {
              seg_next[i][n_seg - 1] = seg_a[i].size();
              seg_a[i].push_back(local[i][n_nodes - 1]);
              seg_b[i].push_back(local_of(surfaces[i].after));
              seg_prev[i].push_back(-1);
              seg_next[i].push_back(-1);
            }
          max_segments = std::max<unsigned int>(max_segments, seg_a[i].size());
          max_nodes    = std::max(max_nodes, n_nodes);
        }

      x.assign(n_local, Tensor<1, 2>());
      v.assign(n_local, Tensor<1, 2>());
      m.assign(n_local, 0.);
      shift.assign(n_local, Tensor<1, 2>());
      contacts.clear();
      contacts.reserve(max_nodes);

      // Hash table: a segment enters at most 2 x 2 cells.
      std::uint64_t size = 16;
      while (size < 4ull * max_segments)
        size *= 2;
      hash_mask = size - 1;
      bucket_start.assign(size + 1, 0);
      bucket_fill.assign(size, 0);
      bucket_entries.assign(4 * max_segments, 0);
      capture.assign(max_segments, 0.);
      seg_d.assign(max_segments, Tensor<1, 2>());
      seg_n.assign(max_segments, Tensor<1, 2>());
      seg_inv_len2.assign(max_segments, 0.);
      seg_keys.assign(4 * max_segments, 0);
      seg_n_keys.assign(max_segments, 0);

      result.velocity_increment.assign(n_local, Tensor<1, 2>());
      result.position_increment.assign(n_local, Tensor<1, 2>());
      result.surfaces.resize(surfaces.size());
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        result.surfaces[i].assign(surfaces[i].nodes.size(),
                                  ContactNodeResult());
    }

    void
    ContactKernel::build_hash(const unsigned int master)
    {
      hashed_surface      = master;
      const auto  &a      = seg_a[master];
      const auto  &b      = seg_b[master];
      const size_t n_all  = a.size();
      const size_t n_seg  = n_contact_segments[master];
      double       extent = 0.;
      for (size_t e = 0; e < n_all; ++e)
        {
          seg_d[e]            = minimum_image(x[b[e]] - x[a[e]]);
          const double length = seg_d[e].norm();
          seg_n[e]            = outward_normal(master, seg_d[e]);
          seg_inv_len2[e]     = 1. / (length * length);
          capture[e]          = prm.capture_depth * length;
          if (e < n_seg)
            extent = std::max(extent, length + 2. * capture[e]);
        }
      AssertThrow(extent > 0.,
                  ExcMessage("ContactKernel: all segments of a surface have "
                             "zero length."));
      cell_size = extent;
      if (period > 0.)
        {
          n_cells_x    = std::max(1L, long(std::floor(period / cell_size)));
          cell_width_x = period / n_cells_x;
        }
      else
        {
          n_cells_x    = 0;
          cell_width_x = cell_size;
        }

      // Cells (ix range, iy range) of the segment's box grown by its capture.
      auto cells = [&](const size_t e, long ix[2], long iy[2], int &nx) {
        Tensor<1, 2> p = x[a[e]];
        if (period > 0.)
          p[0] -= period * std::floor(p[0] / period);
        const Tensor<1, 2> q = p + seg_d[e];
        const double       c = capture[e];
        ix[0] = long(std::floor((std::min(p[0], q[0]) - c) / cell_width_x));
        ix[1] = long(std::floor((std::max(p[0], q[0]) + c) / cell_width_x));
        iy[0] = long(std::floor((std::min(p[1], q[1]) - c) / cell_size));
        iy[1] = long(std::floor((std::max(p[1], q[1]) + c) / cell_size));
        nx    = int(ix[1] - ix[0]) + 1;
        if (n_cells_x > 0)
          {
            ix[0] = ((ix[0] % n_cells_x) + n_cells_x) % n_cells_x;
            ix[1] = ((ix[1] % n_cells_x) + n_cells_x) % n_cells_x;
            if (ix[0] == ix[1])
              nx = 1;
          }
      };
      auto key = [&](const long ix, const long iy) {
        return ((std::uint64_t(ix) * 73856093ull) ^
                (std::uint64_t(iy) * 19349663ull)) &
               hash_mask;
      };

      // Counting sort of (bucket, segment) entries; the keys of each
      // segment (at most four cells) are kept for the second sweep.
      std::fill(bucket_start.begin(), bucket_start.end(), 0);
      long ix[2], iy[2];
      int  nx;
      for (size_t e = 0; e < n_seg; ++e)
        {
          cells(e, ix, iy, nx);
          unsigned int count = 0;
          for (int i = 0; i < nx; ++i)
            for (long j = iy[0]; j <= iy[1]; ++j)
              {
                const std::uint64_t h     = key(ix[i], j);
                seg_keys[4 * e + count++] = h;
                ++bucket_start[h + 1];
              }
          seg_n_keys[e] = count;
        }
      for (size_t k = 1; k < bucket_start.size(); ++k)
        bucket_start[k] += bucket_start[k - 1];
      std::copy(bucket_start.begin(),
                bucket_start.end() - 1,
                bucket_fill.begin());
      for (size_t e = 0; e < n_seg; ++e)
        {
          for (unsigned int i = 0; i < seg_n_keys[e]; ++i)
            bucket_entries[bucket_fill[seg_keys[4 * e + i]]++] = e;
        }
    }

    bool
    ContactKernel::find_contact(const unsigned int s,
                                const unsigned int master,
                                Contact           &contact,
                                double            *gap) const
    {
      Assert(hashed_surface == master, ExcInternalError());
      const auto &a    = seg_a[master];
      const auto &b    = seg_b[master];
      const auto &prev = seg_prev[master];
      const auto &next = seg_next[master];

      Tensor<1, 2> p = x[s];
      if (period > 0.)
        p[0] -= period * std::floor(p[0] / period);
      long ix = long(std::floor(p[0] / cell_width_x));
      if (n_cells_x > 0)
        ix = ((ix % n_cells_x) + n_cells_x) % n_cells_x;
      const long          iy = long(std::floor(p[1] / cell_size));
      const std::uint64_t k  = ((std::uint64_t(ix) * 73856093ull) ^
                               (std::uint64_t(iy) * 19349663ull)) &
                              hash_mask;

      // Geometry of segment e relative to the node: direction d, unit
      // outward normal n, node offset r from the segment start (nearest
      // periodic image), projection ξ and signed distance g.
      struct Local
      {
        Tensor<1, 2> d, n, r;
        double       xi, g;
      };
      auto geometry = [&](const int e) {
        Local l;
        l.d                  = seg_d[e];
        const Tensor<1, 2> c = x[a[e]] + 0.5 * l.d;
        l.r                  = minimum_image(x[s] - c) + 0.5 * l.d;
        l.n                  = seg_n[e];
        l.xi                 = (l.r * l.d) * seg_inv_len2[e];
        l.g                  = l.r * l.n;
        return l;
      };

      bool   found        = false;
      double best_depth   = infinity;
      double best_outside = infinity;
      for (unsigned int q = bucket_start[k]; q < bucket_start[k + 1]; ++q)
        {
          const int    e = bucket_entries[q];
          const Local  l = geometry(e);
          const double c = capture[e];
          if (!(std::abs(l.g) < c))
            continue;
          if (l.xi >= -xi_slack && l.xi <= 1. + xi_slack)
            {
              // At a convex end vertex the body is locally the intersection
              // of the two half-planes: a node in front of the neighbour's
              // line is outside, whatever this segment says.
              bool outside = l.g >= 0.;
              for (const int f : {prev[e], next[e]})
                if (f >= 0 && !outside)
                  {
                    const Local nb = geometry(f);
                    const bool  convex =
                      (f == prev[e]) ? (nb.n * l.d < 0.) : (l.n * nb.d < 0.);
                    if (convex && nb.g > 0.)
                      outside = true;
                    // Behind both lines of a convex end vertex and nearer
                    // to the end neighbour's (a facet that is no contact
                    // surface, ContactSurface::before/after): the nearest
                    // face decides, and it carries no contact. The node's
                    // depth into the body is its distance to that line,
                    // not to this segment's: a crack-face node wedged into
                    // the mouth of a released, not yet failed facet at a
                    // four-grain point of fig5-polycrystal was 6 nm behind
                    // the facet and 60 nm behind the failed face's line,
                    // taken for 60 nm deep the step it slid into the face's
                    // span, and the run stopped (doc/cohesive.md, "Crack
                    // faces", "End of a chain").
                    else if (convex && f >= int(n_contact_segments[master]) &&
                             nb.g > l.g)
                      outside = true;
                  }
              if (outside)
                {
                  if (l.g >= 0.)
                    best_outside = std::min(best_outside, l.g);
                  continue;
                }
              if (-l.g < best_depth)
                {
                  best_depth      = -l.g;
                  found           = true;
                  const double xi = std::clamp(l.xi, 0., 1.);
                  contact.a       = a[e];
                  contact.b       = b[e];
                  contact.w_a     = 1. - xi;
                  contact.w_b     = xi;
                  contact.normal  = l.n;
                  contact.depth   = -l.g;
                }
            }
          else if (l.g < 0.)
            {
              // Behind this segment's line but beyond one of its ends: in
              // the wedge behind the vertex it shares with its neighbour if
              // the node is behind the neighbour's line and before its start
              // (or after its end) too. Push out along the vertex normal.
              const bool beyond_end = l.xi > 1.;
              const int  f          = beyond_end ? next[e] : prev[e];
              // (No vertex contact with an end neighbour's segment: it
              // carries no contact.)
              if (f < 0 || f >= int(n_contact_segments[master]))
                continue;
              const Local nb = geometry(f);
              if (!(nb.g < 0.) || (beyond_end ? !(nb.xi < 0.) : !(nb.xi > 1.)))
                continue;
              const unsigned int vertex = beyond_end ? b[e] : a[e];
              Tensor<1, 2>       nv     = l.n + nb.n;
              const double       length = nv.norm();
              if (!(length > 0.))
                continue;
              nv /= length;
              const double depth = -(minimum_image(x[s] - x[vertex]) * nv);
              if (depth > 0. && depth < c && depth < best_depth)
                {
                  best_depth     = depth;
                  found          = true;
                  contact.a      = vertex;
                  contact.b      = vertex;
                  contact.w_a    = 1.;
                  contact.w_b    = 0.;
                  contact.normal = nv;
                  contact.depth  = depth;
                  // The vertex's neighbours along the surface, for its
                  // normal at the step's start.
                  contact.before = beyond_end ? a[e] : a[f];
                  contact.after  = beyond_end ? b[f] : b[e];
                }
            }
        }
      // The nearest face decides: a node closer to a segment it is in front
      // of than to the one it is behind is outside (a wedge: a node on one
      // face of a grain's corner lies behind the other face's line, within
      // its span, by the corner's width there).
      if (found && best_outside < best_depth)
        found = false;
      if (gap != nullptr)
        *gap = found ? -best_depth : best_outside;
      contact.slave = s;
      return found && best_depth > 0.;
    }

    void
    ContactKernel::search(const unsigned int slave_surface,
                          const unsigned int master_surface,
                          const double       dt)
    {
      if (n_contact_segments[master_surface] == 0)
        return; // a surface of one node is slave only
      build_hash(master_surface);
      const unsigned int n_known = contacts.size();
      for (const unsigned int s : local[slave_surface])
        {
          if (position_in[master_surface][s] >= 0)
            continue; // a node of both surfaces is never its own slave
          if (!is_slave(slave_surface, position_in[slave_surface][s]))
            continue;
          Contact c;
          if (!find_contact(s, master_surface, c, nullptr))
            continue;
          bool known = false;
          for (unsigned int k = 0; k < n_known && !known; ++k)
            known = contacts[k].slave == s && contacts[k].a == c.a &&
                    contacts[k].b == c.b;
          if (known)
            continue;
          c.slave_surface  = slave_surface;
          c.master_surface = master_surface;
          start_geometry(c, dt);
          c.start_shift_gap = shift_gap(c);
          contacts.push_back(c);
        }
    }

    void
    ContactKernel::start_geometry(Contact &c, const double dt) const
    {
      // Positions at the step's start, x^n = x̃ − Δt v (the corrections
      // move x̃ and v together, so this is fixed through the sweeps); the
      // gap there against the segment as it was, not as predicted: the
      // predicted segment's rotation times the sliding is no depth.
      const Tensor<1, 2> xs = x[c.slave] - dt * v[c.slave];
      const Tensor<1, 2> xa = x[c.a] - dt * v[c.a];
      c.start_w_b    = c.w_b;
      c.start_normal = c.normal;
      if (c.a == c.b)
        {
          // Vertex: the mean of its two segments' normals at the start.
          const Tensor<1, 2> x0 = x[c.before] - dt * v[c.before];
          const Tensor<1, 2> x1 = x[c.after] - dt * v[c.after];
          Tensor<1, 2>       n  = outward_normal(c.master_surface,
                                            minimum_image(xa - x0)) +
                           outward_normal(c.master_surface,
                                          minimum_image(x1 - xa));
          if (n.norm() > 0.)
            c.start_normal = n / n.norm();
          c.start_gap = minimum_image(xs - xa) * c.start_normal;
          return;
        }
      const Tensor<1, 2> xb = x[c.b] - dt * v[c.b];
      const Tensor<1, 2> d  = minimum_image(xb - xa);
      const Tensor<1, 2> r  = minimum_image(xs - xa);
      const double       xi = (r * d) / d.norm_square();
      c.start_w_b    = std::clamp(xi, 0., 1.);
      c.start_normal = outward_normal(c.master_surface, d);
      c.start_gap    = (r - c.start_w_b * d) * c.start_normal;
      // Off the segment's end at the step's start: at a convex vertex the
      // body is bounded there by the neighbour segment too, and a slave in
      // front of the neighbour's line was outside (sliding over a ridge),
      // not behind this segment's extended line. Without this the depth
      // of every ridge crossing counted as depth the step began with.
      if (xi >= 0. && xi <= 1.)
        return;
      const unsigned int ms = c.master_surface;
      const int          e  = position_in[ms][c.a];
      const int          f  = xi < 0. ? seg_prev[ms][e] : seg_next[ms][e];
      if (f < 0)
        return;
      const Tensor<1, 2> xf =
        x[seg_a[ms][f]] - dt * v[seg_a[ms][f]];
      const Tensor<1, 2> df =
        minimum_image(x[seg_b[ms][f]] - dt * v[seg_b[ms][f]] - xf);
      const Tensor<1, 2> nf = outward_normal(ms, df);
      const bool convex = xi < 0. ? (nf * d < 0.) : (c.start_normal * df < 0.);
      if (convex)
        c.start_gap = std::max(c.start_gap, minimum_image(xs - xf) * nf);
    }

    double
    ContactKernel::shift_gap(const Contact &c) const
    {
      const double w_b = c.a == c.b ? 0. : c.start_w_b;
      return (shift[c.slave] - (1. - w_b) * shift[c.a] - w_b * shift[c.b]) *
             c.start_normal;
    }

    double
    ContactKernel::resolve(Contact &c, const double dt)
    {
      const unsigned int s      = c.slave;
      const bool         vertex = c.a == c.b;
      // The predicted gap on the current state (other contacts may have
      // moved the segment): the slave's distance to the segment's line.
      Tensor<1, 2> r = minimum_image(x[s] - x[c.a]);
      double       g;
      if (vertex)
        g = r * c.start_normal; // along the direction it is pushed in
      else
        {
          const Tensor<1, 2> d = minimum_image(x[c.b] - x[c.a]);
          c.w_b                = std::clamp((r * d) / d.norm_square(), 0., 1.);
          c.w_a                = 1. - c.w_b;
          c.normal             = outward_normal(c.master_surface, d);
          g                    = (r - c.w_b * d) * c.normal;
        }
      // The impulse acts along the gap's gradient at the step's start, its
      // size closing the predicted gap (SHAKE, Ryckaert et al. 1977): with
      // the predicted segment instead, the impulse does work f Δs Δθ in
      // every step a slave slides (Δs) along a segment that rotates (Δθ),
      // of one sign for a slave that carries a dimple along
      // (doc/contact_kernel.md, "Energy").
      const Tensor<1, 2> n   = c.start_normal;
      const double       w_b = vertex ? 0. : c.start_w_b;
      const double       w_a = 1. - w_b;
      Tensor<1, 2> t;
      t[0] = n[1];
      t[1] = -n[0];
      const double K = 1. / m[s] + w_a * w_a / m[c.a] +
                       (vertex ? 0. : w_b * w_b / m[c.b]);
      // Push along the gradient: +P/m_s on the slave, −N_i P/m_i on the
      // masters (Σ = 0: momentum and centre of mass are kept).
      const auto push = [&](const Tensor<1, 2> &P, std::vector<Tensor<1, 2>> &y) {
        y[s] += P / m[s];
        y[c.a] -= w_a * P / m[c.a];
        if (!vertex)
          y[c.b] -= w_b * P / m[c.b];
      };
      const auto relative_velocity = [&]() {
        return v[s] - w_a * v[c.a] - w_b * v[c.b];
      };
      // Without position correction the depth the step began with stays:
      // the gap is only kept from falling below min(g0, 0).
      const double g0 = c.start_gap + shift_gap(c) - c.start_shift_gap;
      if (!prm.position_correction && g0 < 0.)
        g -= g0;
      if (!(g < 0.) && !(c.lambda_n > 0.))
        return 0.;
      // The contact's residual: penetration, or a gap left open while it
      // still pushes.
      const double residual = std::abs(g);

      // Depth already there at the step's start (g0 = g − Δt ġ < 0) goes
      // by position only (Cirak & West 2005): no velocity kick for depth
      // this step's motion did not make. g0 follows the position-only
      // shifts of every contact, this one's and the others': depth a
      // neighbour's shift pushes a slave into (two segments at a vertex,
      // a triple junction of crack faces) is no motion either, and a kick
      // for it would pump energy in.
      if (g < 0. && g0 < 0. && prm.position_correction)
        {
          const double positional = std::min(-g0, -g);
          const Tensor<1, 2> P = (positional / K) * n;
          push(P, x);
          push(P, shift);
          c.shift += positional;
          g += positional;
        }

      // Normal impulse to close the predicted gap, accumulated over the
      // iterations and never tensile (projected Gauss-Seidel): a contact
      // that other pushes have opened gives its impulse back, down to 0.
      double lambda_n = std::max(0., c.lambda_n - g / (dt * K));
      // Without position correction the impulse at most stops the
      // approach along its own direction (Cirak & West 2005): depth the
      // approach did not make (a clamped projection past a segment's end,
      // a segment that rotated) is left, not kicked out, and a single
      // contact's impulse never does positive work.
      if (!prm.position_correction)
        lambda_n = std::min(lambda_n,
                            c.lambda_n +
                              std::max(0., -(relative_velocity() * n)) / K);
      const double d_n      = lambda_n - c.lambda_n;
      c.lambda_n            = lambda_n;
      Tensor<1, 2> impulse  = d_n * n;
      double       d_t      = 0.;
      const double mu       = prm.friction_coefficient;
      if (mu > 0.)
        {
          // Coulomb: stop the relative tangential velocity (after the
          // normal impulse), within |λ_t| ≤ μ λ_n.
          // (The normal impulse along n leaves the tangential part alone.)
          const double s_dot    = relative_velocity() * t;
          const double lambda_t = std::clamp(c.lambda_t - s_dot / K,
                                             -mu * lambda_n,
                                             mu * lambda_n);
          impulse += (lambda_t - c.lambda_t) * t;
          d_t        = std::abs(lambda_t - c.lambda_t);
          c.lambda_t = lambda_t;
        }
      if (impulse.norm_square() > 0.)
        {
          push(impulse, v);
          push(dt * impulse, x); // the predicted positions move with v
        }
      // Without position correction the depth left is by design: the
      // contact has converged when its impulses stop changing.
      if (!prm.position_correction)
        return (std::abs(d_n) + d_t) * dt * K;
      return residual + d_t * dt * K;
    }

    void
    ContactKernel::iterate(const double       dt,
                           const double       tolerance,
                           const std::size_t first)
    {
      const double threshold = iteration_tolerance * tolerance;
      last_residual.resize(contacts.size());
      for (unsigned int iteration = 0; iteration < max_iterations; ++iteration)
        {
          double residual = 0.;
          for (std::size_t k = first; k < contacts.size(); ++k)
            {
              last_residual[k] = resolve(contacts[k], dt);
              residual         = std::max(residual, last_residual[k]);
            }
          if (residual <= threshold)
            return;
          // Creeping: solve the slow contacts' coupling directly, then go
          // on iterating (the linearization is exact up to the change of
          // the segments' normals and weights, which the iteration mends).
          if (iteration >= coupled_solve_after &&
              (iteration - coupled_solve_after) % coupled_solve_interval == 0)
            solve_coupled(dt, first, threshold);
        }
    }

    bool
    ContactKernel::solve_coupled(const double      dt,
                                 const std::size_t first,
                                 const double      threshold)
    {
      if (prm.friction_coefficient > 0.)
        return false;
      // The slow contacts and their neighbours through shared nodes.
      const auto nodes = [&](const Contact &c) {
        return std::array<unsigned int, 3>{{c.slave, c.a, c.b}};
      };
      std::vector<std::size_t> cluster;
      for (std::size_t k = first; k < contacts.size(); ++k)
        if (last_residual[k] > threshold)
          cluster.push_back(k);
      if (!add_neighbours(
            cluster,
            contacts.size(),
            [&](const std::size_t k) { return nodes(contacts[k]); },
            first))
        return false;

      // Each acting contact's gap g_j on the current state, measured as
      // resolve() measures it, g_j = (x_s − w_a x_a − w_b x_b)·n_j, and the
      // push of its impulse λ_k along its start normal N_k on its nodes,
      // Δx_p = Δt c_k(p) N_k λ_k/m_p (c = 1, −(1 − w_b), −w_b at the start
      // weights).
      std::vector<CoupledRow>  rows;
      std::vector<std::size_t> row_contact;
      for (const std::size_t k : cluster)
        {
          const Contact &c      = contacts[k];
          const bool     vertex = c.a == c.b;
          CoupledRow     row;
          row.node              = nodes(c);
          const Tensor<1, 2> r  = minimum_image(x[c.slave] - x[c.a]);
          double             wb = 0.;
          row.measure_normal    = c.start_normal;
          if (vertex)
            row.value = r * c.start_normal;
          else
            {
              const Tensor<1, 2> d = minimum_image(x[c.b] - x[c.a]);
              wb                 = std::clamp((r * d) / d.norm_square(), 0., 1.);
              row.measure_normal = outward_normal(c.master_surface, d);
              row.value          = (r - wb * d) * row.measure_normal;
            }
          const double g0 = c.start_gap + shift_gap(c) - c.start_shift_gap;
          if (!prm.position_correction && g0 < 0.)
            row.value -= g0;
          if (!(row.value < 0.) && !(c.lambda_n > 0.))
            continue; // open and not pushing: not acting
          if (prm.position_correction && row.value < 0. && g0 < 0.)
            return false; // depth for a position-only shift: resolve()'s
          const double sb = vertex ? 0. : c.start_w_b;
          row.measure = {{1., vertex ? -1. : -(1. - wb), vertex ? 0. : -wb}};
          row.push    = {{1., vertex ? -1. : -(1. - sb), vertex ? 0. : -sb}};
          row.push_normal = c.start_normal;
          row.lambda      = c.lambda_n;
          rows.push_back(row);
          row_contact.push_back(k);
        }
      std::vector<double> delta;
      if (!coupled_impulses(rows, m, dt, delta))
        return false;

      // The impulses, as resolve() applies them.
      for (unsigned int j = 0; j < rows.size(); ++j)
        {
          Contact           &c       = contacts[row_contact[j]];
          const bool         vertex  = c.a == c.b;
          const double       w_b     = vertex ? 0. : c.start_w_b;
          const Tensor<1, 2> impulse = delta[j] * c.start_normal;
          c.lambda_n += delta[j];
          for (const auto y : {&v, &x})
            {
              const double scale = y == &x ? dt : 1.;
              (*y)[c.slave] += scale * impulse / m[c.slave];
              (*y)[c.a] -= scale * (1. - w_b) * impulse / m[c.a];
              if (!vertex)
                (*y)[c.b] -= scale * w_b * impulse / m[c.b];
            }
        }
      return true;
    }

    double
    ContactKernel::measure(ContactResult &result)
    {
      for (auto &s : result.surfaces)
        for (auto &node : s)
          node.gap = infinity;
      double largest                 = 0.;
      result.max_penetration_surface = 0;
      result.max_penetration_node    = 0;
      for (const auto &pair : pairs)
        for (unsigned int side = 0; side < (prm.symmetric ? 2u : 1u); ++side)
          {
            const unsigned int slave  = side == 0 ? pair.first : pair.second;
            const unsigned int master = side == 0 ? pair.second : pair.first;
            if (n_contact_segments[master] == 0)
              continue;
            build_hash(master);
            for (unsigned int k = 0; k < local[slave].size(); ++k)
              {
                const unsigned int s = local[slave][k];
                if (position_in[master][s] >= 0 || !is_slave(slave, k))
                  continue;
                Contact c;
                double  gap;
                find_contact(s, master, c, &gap);
                auto &node = result.surfaces[slave][k];
                node.gap   = std::min(node.gap, gap);
                if (-gap > largest)
                  {
                    largest                        = -gap;
                    result.max_penetration_surface = slave;
                    result.max_penetration_node    = k;
                  }
              }
          }
      return largest;
    }

    void
    ContactKernel::correct(const ContactInput &input, ContactResult &result)
    {
      const double dt = input.time_step;
      AssertThrow(dt > 0., ExcMessage("ContactKernel: time step <= 0."));
      const unsigned int n_local = result.node_ids.size();
      Assert(n_local == x.size(), ExcMessage("ContactKernel: call reinit()."));
      for (unsigned int l = 0; l < n_local; ++l)
        {
          const unsigned int id = result.node_ids[l];
          AssertThrow(id < input.positions.size() &&
                        id < input.velocities.size() &&
                        id < input.masses.size(),
                      ExcMessage("ContactKernel: node id " +
                                 std::to_string(id) +
                                 " beyond the input arrays."));
          AssertThrow(input.masses[id] > 0.,
                      ExcMessage("ContactKernel: node " + std::to_string(id) +
                                 " has no mass."));
          x[l] = input.positions[id];
          v[l] = input.velocities[id];
          m[l] = input.masses[id];
        }
      for (auto &s : result.surfaces)
        for (auto &node : s)
          node = ContactNodeResult();
      result.n_contacts = 0;
      result.log.clear();
      result.links.clear();
      std::fill(shift.begin(), shift.end(), Tensor<1, 2>());

      double shortest = infinity;
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        for (unsigned int e = 0; e < n_contact_segments[i]; ++e)
          shortest =
            std::min(shortest,
                     minimum_image(x[seg_b[i][e]] - x[seg_a[i][e]]).norm());
      const double tolerance = prm.penetration_tolerance * shortest;

      // Sweeps: search every pass (both directions if symmetric) for
      // contacts not known yet, then Gauss-Seidel iterations over all of
      // them until the gaps change by less than the tolerance.
      result.converged = pairs.empty();
      result.n_sweeps  = 0;
      contacts.clear();
      double left = 0.;
      // Gauss-Seidel over all contacts after every pass costs pairs x
      // contacts x iterations: fine for the two interfaces of the stack,
      // quadratic for the hundreds of chain pairs of a cracked polycrystal.
      const bool many_pairs = pairs.size() > 4;
      for (unsigned int sweep = 0; sweep < prm.max_sweeps && !pairs.empty();
           ++sweep)
        {
          const std::size_t n_before_sweep = contacts.size();
          // Each pass searches the state the earlier ones corrected, so the
          // reverse pass only adds what still penetrates: no redundant pairs
          // of contacts for one touching pair of nodes (their split, and
          // with it the friction, would be arbitrary).
          for (const auto &pair : pairs)
            for (unsigned int side = 0; side < (prm.symmetric ? 2u : 1u);
                 ++side)
              {
                const std::size_t n_known = contacts.size();
                search(side == 0 ? pair.first : pair.second,
                       side == 0 ? pair.second : pair.first,
                       dt);
                // With many pairs (crack faces) only the pass's new
                // contacts; all of them once the sweep's searches are done.
                if (!many_pairs)
                  iterate(dt, tolerance, 0);
                else if (contacts.size() > n_known)
                  iterate(dt, tolerance, n_known);
              }
          if (many_pairs)
            iterate(dt, tolerance, 0);
          if (sweep == 0)
            result.n_contacts = contacts.size();
          result.n_sweeps = sweep + 1;
          left            = measure(result);
          // Without position correction the depth a step began with is
          // left by design: converged once a sweep finds no new contact.
          if (left <= tolerance ||
              (!prm.position_correction && contacts.size() == n_before_sweep))
            {
              result.converged = true;
              break;
            }
        }
      result.max_penetration = left;
      // Statuses of the contacts that act, and the log.
      const double mu = prm.friction_coefficient;
      for (const Contact &c : contacts)
        {
          if (!(c.lambda_n > 0.) && !(c.shift > 0.))
            continue;
          auto &node = result.surfaces[c.slave_surface]
                                      [position_in[c.slave_surface][c.slave]];
          node.status |= ContactStatus::slave;
          if (c.a == c.b)
            result.links.push_back({c.slave_surface,
                                    result.node_ids[c.slave],
                                    result.node_ids[c.a],
                                    result.node_ids[c.a],
                                    1.,
                                    0.});
          else
            result.links.push_back({c.slave_surface,
                                    result.node_ids[c.slave],
                                    result.node_ids[c.a],
                                    result.node_ids[c.b],
                                    c.w_a,
                                    c.w_b});
          if (mu > 0. && c.lambda_n > 0. &&
              std::abs(c.lambda_t) >= mu * c.lambda_n * (1. - 1e-12))
            node.status |= ContactStatus::slipping;
          for (const auto &[i, w] :
               {std::make_pair(c.a, c.w_a), std::make_pair(c.b, c.w_b)})
            if (w > 0.)
              result.surfaces[c.master_surface]
                             [position_in[c.master_surface][i]]
                .status |= ContactStatus::master;
          if (prm.debug_log)
            {
              const double       w_b   = c.a == c.b ? 0. : c.start_w_b;
              const Tensor<1, 2> v_rel = v[c.slave] - (1. - w_b) * v[c.a] -
                                         w_b * v[c.b];
              const Tensor<1, 2> &n = c.start_normal;
              Tensor<1, 2>        t;
              t[0] = n[1];
              t[1] = -n[0];
              result.log.push_back(
                {result.n_sweeps,
                 c.slave_surface,
                 static_cast<unsigned int>(
                   position_in[c.slave_surface][c.slave]),
                 static_cast<unsigned int>(position_in[c.master_surface][c.a]),
                 static_cast<unsigned int>(position_in[c.master_surface][c.b]),
                 c.w_b,
                 c.start_gap + shift_gap(c) - c.start_shift_gap,
                 c.depth,
                 c.shift,
                 c.lambda_n,
                 c.lambda_t,
                 c.lambda_n * (v_rel * n) + c.lambda_t * (v_rel * t)});
            }
        }

      // Velocity increments and the forces they make on the nodes.
      result.momentum_change = Tensor<1, 2>();
      for (unsigned int l = 0; l < n_local; ++l)
        {
          const unsigned int id        = result.node_ids[l];
          result.velocity_increment[l] = v[l] - input.velocities[id];
          result.position_increment[l] = shift[l];
          result.momentum_change += m[l] * result.velocity_increment[l];
        }
      add_node_forces(input.positions, dt, result);
    }

    void
    ContactKernel::add_node_forces(const ArrayView<const Tensor<1, 2>> &positions,
                                   const double   dt,
                                   ContactResult &result) const
    {
      // Components on the nodes' outward normals (mean of their segments').
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        {
          const auto        &nodes = surfaces[i].nodes;
          const unsigned int N     = nodes.size();
          for (unsigned int k = 0; k < N; ++k)
            {
              Tensor<1, 2> n;
              for (const int e : {int(k) - 1, int(k)})
                {
                  const bool inside = e >= 0 && e + 1 < int(N);
                  if (!inside && !surfaces[i].periodic && !surfaces[i].closed)
                    continue;
                  const unsigned int ka = (e + N) % N, kb = (e + 1 + N) % N;
                  n += outward_normal(i,
                                      minimum_image(positions[nodes[kb]] -
                                                    positions[nodes[ka]]));
                }
              const unsigned int l    = local[i][k];
              auto              &node = result.surfaces[i][k];
              node.force += m[l] * result.velocity_increment[l] / dt;
              if (n.norm() > 0.) // a surface of one node has no normal
                {
                  n /= n.norm();
                  node.normal_force = -(node.force * n);
                  node.tangential_force =
                    node.force[0] * n[1] - node.force[1] * n[0];
                }
            }
        }
    }

    bool
    ContactKernel::project_coupled(const double threshold)
    {
      const auto nodes = [](const Projection &p) {
        return std::array<unsigned int, 3>{{p.slave, p.a, p.b}};
      };
      std::vector<std::size_t> cluster;
      for (std::size_t k = 0; k < projections.size(); ++k)
        if (last_residual[k] > threshold)
          cluster.push_back(k);
      if (!add_neighbours(cluster, projections.size(), [&](const std::size_t k) {
            return nodes(projections[k]);
          }))
        return false;
      std::vector<CoupledRow>  rows;
      std::vector<std::size_t> row_projection;
      for (const std::size_t k : cluster)
        {
          const Projection &p = projections[k];
          CoupledRow        row;
          row.node           = nodes(p);
          row.measure        = {{1., -p.w_a, p.a == p.b ? 0. : -p.w_b}};
          row.push           = row.measure;
          row.measure_normal = p.normal;
          row.push_normal    = p.normal;
          row.value = (v[p.slave] - p.w_a * v[p.a] - p.w_b * v[p.b]) * p.normal;
          row.lambda = p.lambda;
          if (!(row.value < 0.) && !(p.lambda > 0.))
            continue; // separating and not pushing
          rows.push_back(row);
          row_projection.push_back(k);
        }
      std::vector<double> delta;
      if (!coupled_impulses(rows, m, 1., delta))
        return false;
      for (unsigned int j = 0; j < rows.size(); ++j)
        {
          Projection        &p = projections[row_projection[j]];
          const Tensor<1, 2> P = delta[j] * p.normal;
          p.lambda += delta[j];
          v[p.slave] += P / m[p.slave];
          v[p.a] -= p.w_a * P / m[p.a];
          if (p.a != p.b)
            v[p.b] -= p.w_b * P / m[p.b];
        }
      return true;
    }

    void
    ContactKernel::project_velocities(const ContactInput &input,
                                      ContactResult      &result)
    {
      const double       dt      = input.time_step;
      const unsigned int n_local = result.node_ids.size();
      for (unsigned int l = 0; l < n_local; ++l)
        {
          x[l] = input.positions[result.node_ids[l]];
          v[l] = input.velocities[result.node_ids[l]];
        }
      // The constraints: contacts that pushed, on the end-of-step geometry.
      projections.clear();
      for (const Contact &c : contacts)
        {
          if (!(c.lambda_n > 0.))
            continue;
          Projection p{c.slave, c.a, c.b, 1., 0., 0., 0., 0., Tensor<1, 2>()};
          if (c.a == c.b)
            {
              p.normal =
                outward_normal(c.master_surface,
                               minimum_image(x[c.a] - x[c.before])) +
                outward_normal(c.master_surface,
                               minimum_image(x[c.after] - x[c.a]));
              if (!(p.normal.norm() > 0.))
                continue;
              p.normal /= p.normal.norm();
            }
          else
            {
              const Tensor<1, 2> d = minimum_image(x[c.b] - x[c.a]);
              p.w_b = std::clamp((minimum_image(x[c.slave] - x[c.a]) * d) /
                                   d.norm_square(),
                                 0.,
                                 1.);
              p.w_a    = 1. - p.w_b;
              p.normal = outward_normal(c.master_surface, d);
            }
          p.K = 1. / m[p.slave] + p.w_a * p.w_a / m[p.a] +
                (p.a == p.b ? 0. : p.w_b * p.w_b / m[p.b]);
          projections.push_back(p);
        }
      // Projected Gauss-Seidel on the relative normal velocities ġ ≥ 0
      // (each update is the mass-metric projection onto one half-space, so
      // the kinetic energy never rises), to a tolerance relative to the
      // largest approach speed at entry.
      double speed = 0.;
      for (const Projection &p : projections)
        speed = std::max(speed,
                         -((v[p.slave] - p.w_a * v[p.a] - p.w_b * v[p.b]) *
                           p.normal));
      // With Coulomb friction, the tangential impulse of the projection is
      // limited by μ times its normal one: the step's normal impulse is the
      // correction's plus the projection's, and so is its friction bound.
      const double mu = prm.friction_coefficient;
      last_residual.resize(projections.size());
      for (unsigned int iteration = 0; iteration < max_iterations && speed > 0.;
           ++iteration)
        {
          double residual = 0.;
          for (std::size_t k = 0; k < projections.size(); ++k)
            {
              Projection &p = projections[k];
              const auto relative_velocity = [&]() {
                return v[p.slave] - p.w_a * v[p.a] - p.w_b * v[p.b];
              };
              const double lambda =
                std::max(0., p.lambda - relative_velocity() * p.normal / p.K);
              Tensor<1, 2> P = (lambda - p.lambda) * p.normal;
              p.lambda       = lambda;
              if (mu > 0.)
                {
                  Tensor<1, 2> t;
                  t[0]                  = p.normal[1];
                  t[1]                  = -p.normal[0];
                  const double lambda_t = std::clamp(
                    p.lambda_t - relative_velocity() * t / p.K,
                    -mu * lambda,
                    mu * lambda);
                  P += (lambda_t - p.lambda_t) * t;
                  p.lambda_t = lambda_t;
                }
              v[p.slave] += P / m[p.slave];
              v[p.a] -= p.w_a * P / m[p.a];
              if (p.a != p.b)
                v[p.b] -= p.w_b * P / m[p.b];
              last_residual[k] = P.norm() * p.K;
              residual         = std::max(residual, last_residual[k]);
            }
          if (residual <= 1e-10 * speed)
            break;
          // Creeping, as in iterate(): the slow constraints' coupling at once.
          if (mu == 0. && iteration >= coupled_solve_after &&
              (iteration - coupled_solve_after) % coupled_solve_interval == 0)
            project_coupled(1e-10 * speed);
        }
      result.momentum_change = Tensor<1, 2>();
      for (unsigned int l = 0; l < n_local; ++l)
        {
          result.velocity_increment[l] = v[l] - input.velocities[result.node_ids[l]];
          result.position_increment[l] = Tensor<1, 2>();
          result.momentum_change += m[l] * result.velocity_increment[l];
        }
      add_node_forces(input.positions, dt, result);
    }
  } // namespace Physics
} // namespace GrainShear
