#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <grainshear/physics/exchange_volume.h>
#include <grainshear/physics/crack_face_contact.h>
#include <grainshear/physics/grain_boundary_ties.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      /// Doubles per gathered facet: id, 2 grains, normal (2), per side and
      /// node (in the order of the facet's ends, so node e of a side is on
      /// point e) the x and y DoF and the reference position (8 x 2).
      constexpr unsigned int record_size = 21;

      double
      minimum_image(double dx, const double L)
      {
        if (L > 0.)
          dx -= L * std::round(dx / L);
        return dx;
      }
    } // namespace

    void
    CrackFaceContact::collect(const CohesiveForce &cohesive,
                              const double         L,
                              const MPI_Comm       communicator,
                              GrainBoundaryTies   *tied_groups)
    {
      AssertThrow(L >= 0., ExcMessage("CrackFaceContact: period < 0."));
      comm   = communicator;
      period = L;
      ties   = tied_groups;

      // 1. This rank's facets (those it computes), then everyone's.
      std::vector<double> mine;
      std::uint64_t       off_node = std::numeric_limits<std::uint64_t>::max();
      for (const auto &rec : cohesive.facet_records())
        {
          mine.insert(mine.end(),
                      {double(rec.facet_id),
                       double(rec.grain[0]),
                       double(rec.grain[1]),
                       rec.normal[0],
                       rec.normal[1]});
          for (unsigned int s = 0; s < 2; ++s)
            for (unsigned int e = 0; e < 2; ++e)
              {
                // The node of this side on facet end e (both sides refined
                // alike), so that node e of a side is on point e.
                int node = -1;
                for (unsigned int a = 0; a < 2; ++a)
                  if (std::abs(rec.shape[e][s][a] - 1.) < 1e-12)
                    node = a;
                if (node < 0 || std::abs(rec.shape[e][s][1 - node]) > 1e-12)
                  off_node = std::min(off_node, rec.facet_id);
                const unsigned int a = node < 0 ? e : node;
                const Point<2>    &X = rec.point[e];
                mine.insert(mine.end(),
                            {double(rec.dofs[s][a][0]),
                             double(rec.dofs[s][a][1]),
                             X[0],
                             X[1]});
              }
        }
      off_node = Utilities::MPI::min(off_node, comm);
      AssertThrow(off_node == std::numeric_limits<std::uint64_t>::max(),
                  ExcMessage("Grain boundaries/Crack face contact: the two "
                             "sides of facet " +
                             std::to_string(off_node) +
                             " are refined differently (its end is not a node "
                             "of both sides). Refine the specimen uniformly or "
                             "set Crack face contact = false."));
      const auto gathered = Utilities::MPI::all_gather(comm, mine);
      ExchangeVolume::count(gathered);
      std::vector<const double *> all;
      for (const auto &g : gathered)
        for (unsigned int i = 0; i < g.size(); i += record_size)
          all.push_back(&g[i]);
      std::sort(all.begin(), all.end(), [](const double *a, const double *b) {
        return a[0] < b[0];
      });

      // 2. Node table keyed by x DoF (each side's own nodes: never merged),
      // and the two faces of each facet oriented with their grain on the
      // left (outward normal to the right of the direction of travel).
      std::map<types::global_dof_index, unsigned int> node_of_dof;
      node_dof_x.clear();
      node_dof_y.clear();
      node_reference.clear();
      facet_id.clear();
      facet_faces.clear();
      point_node.clear();
      for (const double *r : all)
        {
          facet_id.push_back(static_cast<std::uint64_t>(r[0]));
          Tensor<1, 2> normal;
          normal[0] = r[3];
          normal[1] = r[4];
          std::array<Face, 2>                     faces;
          std::array<std::array<unsigned int, 2>, 2> points;
          for (unsigned int s = 0; s < 2; ++s)
            {
              unsigned int node[2];
              Tensor<1, 2> X[2];
              for (unsigned int a = 0; a < 2; ++a)
                {
                  const double *q = r + 5 + 8 * s + 4 * a;
                  const auto    dx = static_cast<types::global_dof_index>(q[0]);
                  X[a][0]          = q[2];
                  X[a][1]          = q[3];
                  const auto it    = node_of_dof.find(dx);
                  if (it != node_of_dof.end())
                    node[a] = it->second;
                  else
                    {
                      node[a]         = node_dof_x.size();
                      node_of_dof[dx] = node[a];
                      node_dof_x.push_back(dx);
                      node_dof_y.push_back(
                        static_cast<types::global_dof_index>(q[1]));
                      node_reference.push_back(X[a]);
                    }
                  points[a][s] = node[a]; // node a is on point a
                }
              Tensor<1, 2> d = X[1] - X[0];
              d[0]           = minimum_image(d[0], period);
              // Outward of side 0 is the normal, of side 1 its opposite.
              const double right = (d[1] * normal[0] - d[0] * normal[1]) *
                                   (s == 0 ? 1. : -1.);
              faces[s].node[0] = right > 0. ? node[0] : node[1];
              faces[s].node[1] = right > 0. ? node[1] : node[0];
              faces[s].grain   = static_cast<unsigned int>(r[1 + s]);
            }
          facet_faces.push_back(faces);
          point_node.push_back(points);
        }
      // Each node's neighbours along its grain's boundary (any facet).
      next_node.assign(node_dof_x.size(), ContactSurface::no_node);
      previous_node.assign(node_dof_x.size(), ContactSurface::no_node);
      for (const auto &faces : facet_faces)
        for (const Face &f : faces)
          {
            next_node[f.node[0]]     = f.node[1];
            previous_node[f.node[1]] = f.node[0];
          }
      // Grains that meet at a point: their boundary nodes at the same
      // reference point (to the nearest periodic image), by a sweep in x.
      std::vector<unsigned int> grain_of_node(node_dof_x.size());
      for (const auto &faces : facet_faces)
        for (const Face &f : faces)
          grain_of_node[f.node[0]] = grain_of_node[f.node[1]] = f.grain;
      std::vector<unsigned int> order(node_dof_x.size());
      for (unsigned int k = 0; k < order.size(); ++k)
        order[k] = k;
      std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
        return node_reference[a][0] < node_reference[b][0];
      });
      double shortest = std::numeric_limits<double>::infinity();
      for (const auto &faces : facet_faces)
        {
          Tensor<1, 2> d =
            node_reference[faces[0].node[1]] - node_reference[faces[0].node[0]];
          d[0]     = minimum_image(d[0], period);
          shortest = std::min(shortest, d.norm());
        }
      const double tolerance = 1e-6 * shortest;
      touching_grains.clear();
      const auto touch = [&](const unsigned int a, const unsigned int b) {
        Tensor<1, 2> d = node_reference[a] - node_reference[b];
        d[0]           = minimum_image(d[0], period);
        const unsigned int ga = grain_of_node[a], gb = grain_of_node[b];
        if (ga != gb && d.norm() < tolerance)
          touching_grains.insert({std::min(ga, gb), std::max(ga, gb)});
      };
      for (unsigned int i = 0; i < order.size(); ++i)
        for (unsigned int j = i + 1;
             j < order.size() && node_reference[order[j]][0] -
                                     node_reference[order[i]][0] <
                                   tolerance;
             ++j)
          touch(order[i], order[j]);
      // Across x = 0/L (a node on the periodic boundary is one DoF, listed
      // once; grains on both sides of it meet through their other nodes).
      if (period > 0.)
        for (unsigned int i = 0; i < order.size() &&
                                 node_reference[order[i]][0] -
                                     node_reference[order.front()][0] <
                                   tolerance;
             ++i)
          for (unsigned int j = order.size(); j-- > 0 &&
                                              node_reference[order.back()][0] -
                                                  node_reference[order[j]][0] <
                                                tolerance;)
            touch(order[i], order[j]);
      failed_facet.assign(facet_id.size(), false);
      n_failed = 0;
      active   = false;
    }

    void
    CrackFaceContact::reinit(const DofTables         &dofs,
                             const ContactParameters &parameters,
                             const VectorType        &mass)
    {
      AssertThrow(mass.has_ghost_elements() ||
                    mass.get_partitioner()->n_ghost_indices() == 0,
                  ExcMessage("CrackFaceContact::reinit: update the ghost "
                             "values of the lumped mass first."));
      prm = parameters;
      // Depth a step begins with is kept, not shifted out: the nodes of
      // crack faces next to intact facets are held by stiff cohesive
      // points (ContactParameters::position_correction).
      prm.position_correction = false;


      const unsigned int n = node_dof_x.size();
      const auto        &partitioner = *dofs.partitioner;
      local_x.assign(n, -1);
      local_y.assign(n, -1);
      owned.assign(n, false);
      std::vector<double> m(n, 0.);
      for (unsigned int k = 0; k < n; ++k)
        {
          for (const bool y : {false, true})
            {
              const auto i = y ? node_dof_y[k] : node_dof_x[k];
              if (partitioner.in_local_range(i) || partitioner.is_ghost_entry(i))
                (y ? local_y : local_x)[k] = partitioner.global_to_local(i);
            }
          owned[k] = partitioner.in_local_range(node_dof_x[k]);
          if (owned[k])
            m[k] = mass.local_element(local_x[k]);
        }
      node_mass.resize(n);
      Utilities::MPI::sum(m, comm, node_mass);
      position.assign(n, Tensor<1, 2>());
      velocity.assign(n, Tensor<1, 2>());
      std::fill(failed_facet.begin(), failed_facet.end(), false);
      n_failed = 0;
      // Extrinsic: every point tied at the start (GrainBoundaryTies::
      // reinit()); otherwise no groups.
      point_tied.assign(2 * facet_id.size(), ties != nullptr ? 1 : 0);
      surface_node.assign(n, 0);
      group_root.clear();
      update_groups();
      node_position.assign(n, Tensor<1, 2>());
      node_velocity.assign(n, Tensor<1, 2>());
      surfaces.clear();
      active                 = false;
      kernel_result          = ContactResult();
      account = ContactAccount();
    }

    bool
    CrackFaceContact::update_groups()
    {
      // Union-find over the tied points, each group rooted at its smallest
      // node.
      const unsigned int        n = node_dof_x.size();
      std::vector<unsigned int> parent(n);
      for (unsigned int k = 0; k < n; ++k)
        parent[k] = k;
      const auto root = [&parent](unsigned int k) {
        while (parent[k] != k)
          k = parent[k] = parent[parent[k]];
        return k;
      };
      for (unsigned int j = 0; j < point_node.size(); ++j)
        for (unsigned int e = 0; e < 2; ++e)
          if (point_tied[2 * j + e])
            {
              const unsigned int a = root(point_node[j][e][0]);
              const unsigned int b = root(point_node[j][e][1]);
              if (a != b)
                parent[std::max(a, b)] = std::min(a, b);
            }
      std::vector<unsigned int> new_root(n);
      for (unsigned int k = 0; k < n; ++k)
        new_root[k] = root(k);

      // A change matters to the kernel where a group with a surface node
      // (before or after) gained or lost a member.
      bool changed = group_root.size() != n;
      if (!changed)
        {
          std::vector<unsigned char> old_used(n, 0), new_used(n, 0);
          for (unsigned int k = 0; k < n; ++k)
            if (surface_node[k])
              old_used[group_root[k]] = new_used[new_root[k]] = 1;
          for (unsigned int k = 0; k < n && !changed; ++k)
            changed = new_root[k] != group_root[k] &&
                      (old_used[group_root[k]] || new_used[new_root[k]]);
        }
      group_root.swap(new_root);

      // Members per root (ascending), and the groups' masses.
      member_start.assign(n + 1, 0);
      for (unsigned int k = 0; k < n; ++k)
        ++member_start[group_root[k] + 1];
      for (unsigned int k = 0; k < n; ++k)
        member_start[k + 1] += member_start[k];
      member_list.resize(n);
      std::vector<unsigned int> fill(member_start.begin(), member_start.end() - 1);
      for (unsigned int k = 0; k < n; ++k)
        member_list[fill[group_root[k]]++] = k;
      kernel_mass = node_mass;
      for (unsigned int r = 0; r < n; ++r)
        if (member_start[r + 1] - member_start[r] > 1)
          {
            double mass = 0.;
            for (unsigned int i = member_start[r]; i < member_start[r + 1]; ++i)
              mass += node_mass[member_list[i]];
            kernel_mass[r] = mass;
          }
      return changed;
    }

    void
    CrackFaceContact::rebuild()
    {
      // Faces of the failed facets, per grain.
      std::map<unsigned int, std::vector<Face>> faces_of_grain;
      std::set<std::pair<unsigned int, unsigned int>> grain_pairs;
      for (unsigned int j = 0; j < facet_id.size(); ++j)
        if (failed_facet[j])
          {
            const auto &f = facet_faces[j];
            faces_of_grain[f[0].grain].push_back(f[0]);
            faces_of_grain[f[1].grain].push_back(f[1]);
            grain_pairs.insert({std::min(f[0].grain, f[1].grain),
                                std::max(f[0].grain, f[1].grain)});
          }

      // Chains through shared nodes, in the direction of travel.
      surfaces.clear();
      surface_grain.clear();
      std::map<unsigned int, std::vector<unsigned int>> surfaces_of_grain;
      for (const auto &[grain, faces] : faces_of_grain)
        {
          std::map<unsigned int, unsigned int> starting_at; // node -> face
          std::set<unsigned int>               ends;
          for (unsigned int i = 0; i < faces.size(); ++i)
            {
              AssertThrow(starting_at.emplace(faces[i].node[0], i).second,
                          ExcMessage("CrackFaceContact: grain " +
                                     std::to_string(grain) +
                                     " has two boundary faces starting at one "
                                     "node (a pinched grain)."));
              ends.insert(faces[i].node[1]);
            }
          std::vector<bool> used(faces.size(), false);
          const auto        chain = [&](unsigned int i, const bool closed) {
            ContactSurface s;
            s.outward = ContactSurface::Outward::right;
            s.closed  = closed;
            s.nodes.push_back(faces[i].node[0]);
            while (!used[i])
              {
                used[i] = true;
                const unsigned int end = faces[i].node[1];
                const auto         it  = starting_at.find(end);
                if (it == starting_at.end() || (closed && used[it->second]))
                  {
                    if (!closed)
                      s.nodes.push_back(end);
                    break;
                  }
                s.nodes.push_back(end);
                i = it->second;
              }
            surfaces_of_grain[grain].push_back(surfaces.size());
            surfaces.push_back(s);
            surface_grain.push_back(grain);
          };
          // Open chains start where no face ends; what is left are loops.
          // An open chain knows where its grain's boundary goes on (intact
          // facets), so a node off its ends is not taken for penetrating.
          for (unsigned int i = 0; i < faces.size(); ++i)
            if (!used[i] && ends.count(faces[i].node[0]) == 0)
              {
                chain(i, false);
                ContactSurface &s = surfaces.back();
                for (const bool end : {false, true})
                  {
                    const unsigned int k = end ? s.nodes.back() : s.nodes.front();
                    const unsigned int g = end ? next_node[k] : previous_node[k];
                    if (g != ContactSurface::no_node &&
                        std::find(s.nodes.begin(), s.nodes.end(), g) ==
                          s.nodes.end())
                      (end ? s.after : s.before) = g;
                  }
              }
          for (unsigned int i = 0; i < faces.size(); ++i)
            if (!used[i])
              chain(i, true);
        }
      // Besides the grains of a failed facet, every two grains with crack
      // faces that meet at a point (a triple junction, four grains at a
      // point): a corner of one slides into the other without a failed
      // facet between them.
      for (const auto &[a, b] : touching_grains)
        if (surfaces_of_grain.count(a) > 0 && surfaces_of_grain.count(b) > 0)
          grain_pairs.insert({a, b});
      std::vector<ContactPair> pairs;
      for (const auto &[a, b] : grain_pairs)
        for (const unsigned int i : surfaces_of_grain[a])
          for (const unsigned int j : surfaces_of_grain[b])
            pairs.push_back({i, j});

      // A tied group is one kernel node, its root (see "Tied groups"). The
      // nodes of one grain are never in one group (they are at different
      // points), so no surface lists a kernel node twice.
      std::fill(surface_node.begin(), surface_node.end(), 0);
      for (ContactSurface &s : surfaces)
        {
          for (unsigned int &k : s.nodes)
            {
              surface_node[k] = 1;
              k               = group_root[k];
            }
          for (unsigned int *k : {&s.before, &s.after})
            if (*k != ContactSurface::no_node)
              {
                surface_node[*k] = 1;
                *k               = group_root[*k];
              }
        }

      active        = !pairs.empty();
      kernel_result = ContactResult();
      if (active)
        kernel.reinit(prm, surfaces, pairs, period, kernel_result);

      // Who sends which nodes per step: the owned members of the kernel
      // nodes' groups, by every rank.
      std::vector<unsigned int> mine;
      for (const unsigned int r : kernel_result.node_ids)
        for (unsigned int i = member_start[r]; i < member_start[r + 1]; ++i)
          if (owned[member_list[i]])
            mine.push_back(member_list[i]);
      const auto lists = Utilities::MPI::all_gather(comm, mine);
      gather_nodes.clear();
      gather_counts.clear();
      gather_offsets.clear();
      for (const auto &l : lists)
        {
          gather_offsets.push_back(4 * gather_nodes.size());
          gather_counts.push_back(4 * l.size());
          gather_nodes.insert(gather_nodes.end(), l.begin(), l.end());
        }
      send_buffer.assign(4 * mine.size(), 0.);
      receive_buffer.assign(4 * gather_nodes.size(), 0.);
    }

    void
    CrackFaceContact::save_state(StateRecords &records) const
    {
      std::vector<std::uint64_t> failed;
      for (std::size_t j = 0; j < facet_id.size(); ++j)
        if (failed_facet[j])
          failed.push_back(facet_id[j]);
      records.put_value("failed facets", failed);
      account.save(records);
    }

    void
    CrackFaceContact::load_state(const StateRecords &records)
    {
      failed_facet.assign(facet_id.size(), false);
      n_failed = 0;
      for (const std::uint64_t id :
           records.get_values<std::uint64_t>("failed facets"))
        {
          const auto it = std::lower_bound(facet_id.begin(), facet_id.end(), id);
          if (it == facet_id.end() || *it != id)
            throw CheckpointError("the checkpoint's crack faces name facet " +
                                  std::to_string(id) +
                                  ", which this mesh does not have");
          failed_facet[it - facet_id.begin()] = true;
          ++n_failed;
        }
      if (n_failed > 0)
        rebuild();
      account.load(records);
    }

    double
    CrackFaceContact::correct(VectorType                       &u,
                              VectorType                       &v,
                              const VectorType                 &f,
                              const double                      dt,
                              const std::vector<std::uint64_t> &newly_failed)
    {
      // Tie changes and facets failed since the last step, from every
      // rank (one reduction when there are none).
      tie_codes.clear();
      if (ties != nullptr)
        ties->append_tie_changes(tie_codes);
      unsigned int counts[2] = {static_cast<unsigned int>(newly_failed.size()),
                                static_cast<unsigned int>(tie_codes.size())};
      Utilities::MPI::sum(ArrayView<const unsigned int>(counts, 2),
                          comm,
                          ArrayView<unsigned int>(counts, 2));
      bool regroup = false;
      if (counts[1] > 0)
        {
          for (const auto &list : Utilities::MPI::all_gather(comm, tie_codes))
            for (const std::uint64_t code : list)
              {
                const std::uint64_t id = code / 4;
                const auto          it =
                  std::lower_bound(facet_id.begin(), facet_id.end(), id);
                AssertThrow(it != facet_id.end() && *it == id,
                            ExcMessage("CrackFaceContact: unknown facet id " +
                                       std::to_string(id) + "."));
                point_tied[2 * (it - facet_id.begin()) + (code / 2) % 2] =
                  code % 2;
              }
          regroup = update_groups();
        }
      if (counts[0] > 0)
        {
          const auto   all   = Utilities::MPI::all_gather(comm, newly_failed);
          bool         grown = false;
          for (const auto &list : all)
            for (const std::uint64_t id : list)
              {
                const auto it =
                  std::lower_bound(facet_id.begin(), facet_id.end(), id);
                AssertThrow(it != facet_id.end() && *it == id,
                            ExcMessage("CrackFaceContact: unknown facet id " +
                                       std::to_string(id) + "."));
                const auto j = it - facet_id.begin();
                if (!failed_facet[j])
                  {
                    failed_facet[j] = true;
                    ++n_failed;
                    grown = true;
                  }
              }
          regroup = regroup || grown;
        }
      if (regroup)
        rebuild();
      if (!active)
        return 0.;

      gather(u, v);
      kernel.correct({make_array_view(position),
                      make_array_view(velocity),
                      make_array_view(kernel_mass),
                      dt},
                     kernel_result);
      if (!kernel_result.converged)
        ++account.unconverged_steps;

      // The same increments on every rank, on its owned and ghost entries
      // of every member of a kernel node's group; the energy terms as
      // ContactInterfaces::correct(), with the group's mass and velocity.
      const auto &ids = kernel_result.node_ids;
      for (unsigned int l = 0; l < ids.size(); ++l)
        {
          const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
          const Tensor<1, 2> &ds = kernel_result.position_increment[l];
          if (dv.norm_square() == 0. && ds.norm_square() == 0.)
            continue;
          const unsigned int r = ids[l];
          const double       m = kernel_mass[r];
          account.work += m * ((velocity[r] + dv) * dv);
          account.loss += 0.5 * m * dv.norm_square();
          for (unsigned int j = member_start[r]; j < member_start[r + 1]; ++j)
            {
              const unsigned int k = member_list[j];
              for (unsigned int c = 0; c < 2; ++c)
                {
                  const int i = c == 0 ? local_x[k] : local_y[k];
                  if (i < 0)
                    continue;
                  if (owned[k])
                    account.owned_loss +=
                      f.local_element(i) * (0.5 * dt * dv[c] + ds[c]);
                  v.local_element(i) += dv[c];
                  u.local_element(i) += dt * dv[c] + ds[c];
                }
            }
        }
      return kernel_result.max_penetration;
    }

    void
    CrackFaceContact::gather(const VectorType &u, const VectorType &v)
    {
      // The owned members' x and v, from every rank to every rank (in the
      // order of rebuild()'s lists).
      unsigned int p = 0;
      for (const unsigned int r : kernel_result.node_ids)
        for (unsigned int j = member_start[r]; j < member_start[r + 1]; ++j)
          {
            const unsigned int k = member_list[j];
            if (!owned[k])
              continue;
            send_buffer[p++] = node_reference[k][0] + u.local_element(local_x[k]);
            send_buffer[p++] = node_reference[k][1] + u.local_element(local_y[k]);
            send_buffer[p++] = v.local_element(local_x[k]);
            send_buffer[p++] = v.local_element(local_y[k]);
          }
      const int ierr = MPI_Allgatherv(send_buffer.data(),
                                      send_buffer.size(),
                                      MPI_DOUBLE,
                                      receive_buffer.data(),
                                      gather_counts.data(),
                                      gather_offsets.data(),
                                      MPI_DOUBLE,
                                      comm);
      AssertThrowMPI(ierr);
      for (unsigned int i = 0; i < gather_nodes.size(); ++i)
        {
          const unsigned int k = gather_nodes[i];
          node_position[k][0]  = receive_buffer[4 * i];
          node_position[k][1]  = receive_buffer[4 * i + 1];
          node_velocity[k][0]  = receive_buffer[4 * i + 2];
          node_velocity[k][1]  = receive_buffer[4 * i + 3];
        }
      // Kernel nodes: a group's centre of mass (members to the nearest
      // periodic image of the root), an untied node as it is.
      for (const unsigned int r : kernel_result.node_ids)
        {
          if (member_start[r + 1] - member_start[r] == 1)
            {
              position[r] = node_position[r];
              velocity[r] = node_velocity[r];
              continue;
            }
          Tensor<1, 2> dx, mv;
          for (unsigned int j = member_start[r]; j < member_start[r + 1]; ++j)
            {
              const unsigned int k = member_list[j];
              Tensor<1, 2>       d = node_position[k] - node_position[r];
              d[0]                 = minimum_image(d[0], period);
              dx += node_mass[k] * d;
              mv += node_mass[k] * node_velocity[k];
            }
          position[r] = node_position[r] + dx / kernel_mass[r];
          velocity[r] = mv / kernel_mass[r];
        }
    }

    void
    CrackFaceContact::project_velocities(const VectorType &u,
                                         VectorType       &v,
                                         const double      dt)
    {
      if (!active || !prm.velocity_projection)
        return;
      gather(u, v);
      kernel.project_velocities({make_array_view(position),
                                 make_array_view(velocity),
                                 make_array_view(kernel_mass),
                                 dt},
                                kernel_result);
      // As ContactInterfaces::project_velocities(): work m Δv · v', loss
      // ½ m |Δv|², on every local entry; the last projection's loss is the
      // reversible part of the nodes pressed now.
      account.last_projection_loss = 0.;
      const auto &ids = kernel_result.node_ids;
      for (unsigned int l = 0; l < ids.size(); ++l)
        {
          const Tensor<1, 2> &dv = kernel_result.velocity_increment[l];
          if (dv.norm_square() == 0.)
            continue;
          const unsigned int r = ids[l];
          const double       m = kernel_mass[r];
          account.work += m * ((velocity[r] + dv) * dv);
          account.loss += 0.5 * m * dv.norm_square();
          account.last_projection_loss += 0.5 * m * dv.norm_square();
          for (unsigned int j = member_start[r]; j < member_start[r + 1]; ++j)
            {
              const unsigned int k = member_list[j];
              for (unsigned int c = 0; c < 2; ++c)
                {
                  const int i = c == 0 ? local_x[k] : local_y[k];
                  if (i >= 0)
                    v.local_element(i) += dv[c];
                }
            }
        }
    }

    double
    CrackFaceContact::loss() const
    {
      // As ContactInterfaces::loss(): the energy removed, L − W, less the
      // reversible part of the nodes pressed now.
      return account.loss - account.last_projection_loss +
             Utilities::MPI::sum(account.owned_loss, comm) -
             account.work;
    }

    std::string
    CrackFaceContact::penetration_diagnostic() const
    {
      std::ostringstream s;
      if (!active)
        return "no failed grain boundary";
      const unsigned int i = kernel_result.max_penetration_surface;
      const unsigned int k =
        surfaces[i].nodes[kernel_result.max_penetration_node];
      s << "crack-face penetration " << kernel_result.max_penetration
        << " m, face of grain " << surface_grain[i]
        << ", node at reference x = " << 1e6 * node_reference[k][0]
        << " um, y = " << 1e6 * node_reference[k][1] << " um"
        << (member_start[k + 1] - member_start[k] > 1
              ? " (a tied group of " +
                  std::to_string(member_start[k + 1] - member_start[k]) +
                  " nodes)"
              : "")
        << ", after "
        << kernel_result.n_sweeps << " sweep(s)"
        << (kernel_result.converged ? "" : ", not converged");
      return s.str();
    }
  } // namespace Physics
} // namespace GrainShear
