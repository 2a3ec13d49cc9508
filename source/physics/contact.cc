#include <deal.II/base/exceptions.h>

#include <grainshear/physics/contact.h>

#include <algorithm>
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

      /// Projection parameters a hair outside [0, 1] still count as on the
      /// segment, so a node exactly above a master node is not lost to
      /// round-off between its two segments.
      constexpr double xi_slack = 1e-12;
    } // namespace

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
                        "size (dimensionless).",
                        Patterns::Double(0., 10.));
      prm.add_parameter("Safety factor",
                        safety_factor,
                        "Cap on Solver/Time stepping/Safety factor while a "
                        "contact interface is present (dimensionless): "
                        "frictionless sliding over rough surfaces pumped "
                        "energy into the mesh at 0.5 and much less at 0.3; "
                        "at 0.2 the energy balance held to 2 % of E0 "
                        "(doc/contact_kernel.md).",
                        Patterns::Double(0.01, 1.));
      prm.leave_subsection();
      prm.leave_subsection();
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
          AssertThrow(!s.periodic || s.nodes.size() >= 3,
                      ExcMessage("ContactKernel: a periodic surface needs at "
                                 "least three nodes."));
          result.node_ids.insert(result.node_ids.end(),
                                 s.nodes.begin(),
                                 s.nodes.end());
        }
      std::sort(result.node_ids.begin(), result.node_ids.end());
      result.node_ids.erase(std::unique(result.node_ids.begin(),
                                        result.node_ids.end()),
                            result.node_ids.end());
      const unsigned int n_local = result.node_ids.size();

      local.assign(surfaces.size(), {});
      position_in.assign(surfaces.size(), std::vector<int>(n_local, -1));
      seg_a.assign(surfaces.size(), {});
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
          const unsigned int n_seg =
            surfaces[i].periodic ? n_nodes : n_nodes - 1;
          for (unsigned int e = 0; e < n_seg; ++e)
            {
              seg_a[i].push_back(local[i][e]);
              seg_b[i].push_back(local[i][(e + 1) % n_nodes]);
              seg_prev[i].push_back(
                e > 0 ? int(e) - 1 : (surfaces[i].periodic ? n_seg - 1 : -1));
              seg_next[i].push_back(
                e + 1 < n_seg ? int(e) + 1 : (surfaces[i].periodic ? 0 : -1));
            }
          max_segments = std::max(max_segments, n_seg);
          max_nodes    = std::max(max_nodes, n_nodes);
        }

      x.assign(n_local, Tensor<1, 2>());
      v.assign(n_local, Tensor<1, 2>());
      m.assign(n_local, 0.);
      master_impulse.assign(n_local, Tensor<1, 2>());
      master_mass.assign(n_local, 0.);
      is_touched.assign(n_local, 0);
      touched.clear();
      touched.reserve(n_local);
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
      const size_t n_seg  = a.size();
      double       extent = 0.;
      for (size_t e = 0; e < n_seg; ++e)
        {
          seg_d[e]            = minimum_image(x[b[e]] - x[a[e]]);
          const double length = seg_d[e].norm();
          seg_n[e]            = outward_normal(master, seg_d[e]);
          seg_inv_len2[e]     = 1. / (length * length);
          capture[e]          = prm.capture_depth * length;
          extent              = std::max(extent, length + 2. * capture[e]);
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
              if (f < 0)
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
                }
            }
        }
      if (gap != nullptr)
        *gap = found ? -best_depth : best_outside;
      contact.slave = s;
      return found && best_depth > 0.;
    }

    void
    ContactKernel::pass(const unsigned int slave_surface,
                        const unsigned int master_surface,
                        const double       dt,
                        const bool         first_sweep,
                        ContactResult     &result)
    {
      if (seg_a[master_surface].empty())
        return; // a surface of one node is slave only
      build_hash(master_surface);
      contacts.clear();
      for (const unsigned int s : local[slave_surface])
        {
          if (position_in[master_surface][s] >= 0)
            continue; // a node of both surfaces is never its own slave
          Contact c;
          if (find_contact(s, master_surface, c, nullptr))
            contacts.push_back(c);
        }

      // Step 2: impulse with the master held fixed: p_n puts the slave on
      // the segment, p_t stops the relative tangential velocity (Coulomb).
      const double mu = prm.friction_coefficient;
      for (Contact &c : contacts)
        {
          const unsigned int s = c.slave;
          const Tensor<1, 2> n = c.normal;
          Tensor<1, 2>       t;
          t[0]             = n[1];
          t[1]             = -n[0];
          const double p_n = m[s] * c.depth / dt;
          double       p_t = 0.;
          c.slipping       = false;
          if (mu > 0.)
            {
              const Tensor<1, 2> v_rel = v[s] - c.w_a * v[c.a] - c.w_b * v[c.b];
              const double       p_stick = -m[s] * (v_rel * t);
              if (std::abs(p_stick) <= mu * p_n)
                p_t = p_stick;
              else
                {
                  p_t        = std::copysign(mu * p_n, p_stick);
                  c.slipping = true;
                }
            }
          c.impulse = p_n * n + p_t * t;
          c.active  = true;
        }

      // Steps 3 and 4 with release: the master nodes respond carrying the
      // slave masses, the slaves follow; a slave whose total velocity change
      // would point into the master (its neighbours' pushes drag the master
      // away faster than its own penetration) would be pulled: it is
      // released, and the response recomputed without it. Each round
      // releases at least one contact, so this ends.
      for (;;)
        {
          for (const Contact &c : contacts)
            if (c.active)
              for (const auto &[i, w] :
                   {std::make_pair(c.a, c.w_a), std::make_pair(c.b, c.w_b)})
                if (w > 0.)
                  {
                    master_impulse[i] -= w * c.impulse;
                    master_mass[i] += w * m[c.slave];
                    if (!is_touched[i])
                      {
                        is_touched[i] = 1;
                        touched.push_back(i);
                      }
                  }
          for (const unsigned int i : touched)
            master_impulse[i] /= (m[i] + master_mass[i]); // now Δv_i
          bool released = false;
          for (Contact &c : contacts)
            if (c.active)
              {
                c.dv = c.impulse / m[c.slave] + c.w_a * master_impulse[c.a] +
                       c.w_b * master_impulse[c.b];
                if (c.dv * c.normal < 0.)
                  {
                    c.active = false;
                    released = true;
                  }
              }
          if (!released)
            break;
          for (const unsigned int i : touched)
            {
              master_impulse[i] = Tensor<1, 2>();
              master_mass[i]    = 0.;
              is_touched[i]     = 0;
            }
          touched.clear();
        }

      unsigned int n_active = 0;
      for (const Contact &c : contacts)
        if (c.active)
          {
            ++n_active;
            v[c.slave] += c.dv;
            x[c.slave] += dt * c.dv;
            auto &node =
              result
                .surfaces[slave_surface][position_in[slave_surface][c.slave]];
            node.status |= ContactStatus::slave;
            if (c.slipping)
              node.status |= ContactStatus::slipping;
          }
      for (const unsigned int i : touched)
        {
          v[i] += master_impulse[i];
          x[i] += dt * master_impulse[i];
          result.surfaces[master_surface][position_in[master_surface][i]]
            .status |= ContactStatus::master;
          master_impulse[i] = Tensor<1, 2>();
          master_mass[i]    = 0.;
          is_touched[i]     = 0;
        }
      touched.clear();
      if (first_sweep)
        result.n_contacts += n_active;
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
            if (seg_a[master].empty())
              continue;
            build_hash(master);
            for (unsigned int k = 0; k < local[slave].size(); ++k)
              {
                const unsigned int s = local[slave][k];
                if (position_in[master][s] >= 0)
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

      double shortest = infinity;
      for (unsigned int i = 0; i < surfaces.size(); ++i)
        for (unsigned int e = 0; e < seg_a[i].size(); ++e)
          shortest =
            std::min(shortest,
                     minimum_image(x[seg_b[i][e]] - x[seg_a[i][e]]).norm());
      const double tolerance = prm.penetration_tolerance * shortest;

      result.converged = pairs.empty();
      result.n_sweeps  = 0;
      double left      = 0.;
      for (unsigned int sweep = 0; sweep < prm.max_sweeps && !pairs.empty();
           ++sweep)
        {
          for (const auto &pair : pairs)
            {
              pass(pair.first, pair.second, dt, sweep == 0, result);
              if (prm.symmetric)
                pass(pair.second, pair.first, dt, sweep == 0, result);
            }
          result.n_sweeps = sweep + 1;
          left            = measure(result);
          if (left <= tolerance)
            {
              result.converged = true;
              break;
            }
        }
      result.max_penetration = left;

      // Velocity increments, forces and their components on the nodes'
      // outward normals (predicted configuration).
      result.momentum_change = Tensor<1, 2>();
      for (unsigned int l = 0; l < n_local; ++l)
        {
          const unsigned int id        = result.node_ids[l];
          result.velocity_increment[l] = v[l] - input.velocities[id];
          result.momentum_change += m[l] * result.velocity_increment[l];
        }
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
                  if (!inside && !surfaces[i].periodic)
                    continue;
                  const unsigned int ka = (e + N) % N, kb = (e + 1 + N) % N;
                  n +=
                    outward_normal(i,
                                   minimum_image(input.positions[nodes[kb]] -
                                                 input.positions[nodes[ka]]));
                }
              const unsigned int l    = local[i][k];
              auto              &node = result.surfaces[i][k];
              node.force = m[l] * result.velocity_increment[l] / dt;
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
  } // namespace Physics
} // namespace GrainShear
