#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <grainshear/physics/exchange_volume.h>
#include <grainshear/physics/facet_kinematics.h>
#include <grainshear/physics/grain_boundary_ties.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      using Materials::CohesiveLaw;

      /// Doubles per facet in collect()'s exchange: id, 8 DoFs, 8 shape
      /// values, 7 geometry values.
      constexpr unsigned int facet_size = 26;

      /// Node a (0, 1) of side s that point e of a conforming facet sits on.
      unsigned int
      node_of_point(const double *shape, const unsigned int e, const unsigned int s)
      {
        return shape[4 * e + 2 * s] > 0.5 ? 0 : 1;
      }

      /// Union-find root with path halving.
      unsigned int
      root(std::vector<unsigned int> &parent, unsigned int i)
      {
        while (parent[i] != i)
          {
            parent[i] = parent[parent[i]];
            i         = parent[i];
          }
        return i;
      }
    } // namespace

    std::vector<types::global_dof_index>
    GrainBoundaryTies::collect(const DofTables     &dofs,
                               const CohesiveForce &cohesive)
    {
      const MPI_Comm comm = dofs.dof_handler.get_communicator();
      const unsigned int me = Utilities::MPI::this_mpi_process(comm);

      // 1. Every facet to every rank (setup only; see the class docs).
      std::vector<double> mine;
      mine.reserve(facet_size * cohesive.facet_records().size());
      // A facet whose end is not a node of both sides cannot be tied; all
      // ranks throw together.
      std::uint64_t not_on_node = std::numeric_limits<std::uint64_t>::max();
      for (const auto &rec : cohesive.facet_records())
        {
          for (unsigned int e = 0; e < 2; ++e)
            for (unsigned int s = 0; s < 2; ++s)
              {
                const double N0 = rec.shape[e][s][0], N1 = rec.shape[e][s][1];
                const bool   on_node =
                  (std::abs(N0 - 1.) < 1e-12 && std::abs(N1) < 1e-12) ||
                  (std::abs(N0) < 1e-12 && std::abs(N1 - 1.) < 1e-12);
                if (!on_node)
                  not_on_node = std::min(not_on_node, rec.facet_id);
              }
          mine.push_back(double(rec.facet_id));
          for (unsigned int s = 0; s < 2; ++s)
            for (unsigned int a = 0; a < 2; ++a)
              for (unsigned int c = 0; c < 2; ++c)
                mine.push_back(double(rec.dofs[s][a][c]));
          for (unsigned int e = 0; e < 2; ++e)
            for (unsigned int s = 0; s < 2; ++s)
              for (unsigned int a = 0; a < 2; ++a)
                mine.push_back(std::round(rec.shape[e][s][a]));
          mine.insert(mine.end(),
                      {rec.point[0][0],
                       rec.point[0][1],
                       rec.point[1][0],
                       rec.point[1][1],
                       rec.normal[0],
                       rec.normal[1],
                       0.5 * rec.length,
                       double(rec.grain[0]),
                       double(rec.grain[1])});
        }
      not_on_node = Utilities::MPI::min(not_on_node, comm);
      AssertThrow(not_on_node == std::numeric_limits<std::uint64_t>::max(),
                  ExcMessage("Activation = extrinsic ties coincident grain-"
                             "boundary nodes, but the two sides of facet " +
                             std::to_string(not_on_node) +
                             " are refined differently (its end is not a "
                             "node of both sides). Refine the specimen "
                             "uniformly or use Activation = intrinsic."));
      const std::vector<std::vector<double>> gathered =
        Utilities::MPI::all_gather(comm, mine);
      ExchangeVolume::count(gathered);
      std::vector<const double *> all;
      for (const auto &v : gathered)
        for (unsigned int i = 0; i < v.size(); i += facet_size)
          all.push_back(&v[i]);
      const auto dof_of = [](const double *f, unsigned int s, unsigned int a,
                             unsigned int c) {
        return static_cast<types::global_dof_index>(f[1 + 4 * s + 2 * a + c]);
      };

      // 2. Clusters: nodes (keyed by their x DoF) joined by points.
      std::vector<types::global_dof_index> keys;
      for (const double *f : all)
        for (unsigned int s = 0; s < 2; ++s)
          for (unsigned int a = 0; a < 2; ++a)
            keys.push_back(dof_of(f, s, a, 0));
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
      const auto node = [&](const types::global_dof_index key) {
        return static_cast<unsigned int>(
          std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
      };
      std::vector<unsigned int>            parent(keys.size());
      std::vector<types::global_dof_index> y_dof(keys.size());
      std::vector<unsigned char>           on_point(keys.size(), 0);
      std::iota(parent.begin(), parent.end(), 0u);
      for (const double *f : all)
        for (unsigned int e = 0; e < 2; ++e)
          {
            unsigned int n[2];
            for (unsigned int s = 0; s < 2; ++s)
              {
                const unsigned int a = node_of_point(f + 9, e, s);
                n[s]                 = node(dof_of(f, s, a, 0));
                y_dof[n[s]]          = dof_of(f, s, a, 1);
                on_point[n[s]]       = 1;
              }
            const unsigned int r0 = root(parent, n[0]), r1 = root(parent, n[1]);
            if (r0 != r1)
              parent[std::max(r0, r1)] = std::min(r0, r1);
          }
      // Every face node is a point of some facet (conforming facets).
      for (unsigned int i = 0; i < keys.size(); ++i)
        Assert(on_point[i], ExcInternalError());

      // 3. Homes: the owner of the cluster's smallest x DoF (its root, as
      // keys are sorted and roots are the smallest index).
      AssertThrow(dofs.locally_owned.is_contiguous(),
                  ExcMessage("GrainBoundaryTies: owned DoFs must be contiguous."));
      const types::global_dof_index first =
        dofs.locally_owned.n_elements() ? dofs.locally_owned.nth_index_in_set(0) : 0;
      const std::vector<std::pair<types::global_dof_index, types::global_dof_index>>
        ranges = Utilities::MPI::all_gather(
          comm, std::make_pair(first, first + dofs.locally_owned.n_elements()));
      const auto owner = [&](const types::global_dof_index i) {
        for (unsigned int r = 0; r < ranges.size(); ++r)
          if (i >= ranges[r].first && i < ranges[r].second)
            return r;
        Assert(false, ExcInternalError());
        return 0u;
      };
      std::vector<unsigned int> cluster_of(keys.size());
      std::vector<unsigned int> size_of(keys.size(), 0);
      for (unsigned int i = 0; i < keys.size(); ++i)
        {
          cluster_of[i] = root(parent, i);
          ++size_of[cluster_of[i]];
        }
      n_global_clusters  = 0;
      global_max_cluster = 0;
      for (unsigned int i = 0; i < keys.size(); ++i)
        if (cluster_of[i] == i)
          {
            ++n_global_clusters;
            global_max_cluster = std::max(global_max_cluster, size_of[i]);
          }
      n_global_points = 2 * all.size();

      // 4. This rank's clusters, their members, points and facets.
      std::vector<unsigned int> home_index(keys.size(),
                                           numbers::invalid_unsigned_int);
      std::vector<unsigned int> member_index(keys.size(),
                                             numbers::invalid_unsigned_int);
      cluster_offsets = {0};
      members.clear();
      owned_member_dofs.clear();
      for (unsigned int i = 0; i < keys.size(); ++i)
        if (cluster_of[i] == i && owner(keys[i]) == me)
          {
            home_index[i] = cluster_offsets.size() - 1;
            cluster_offsets.push_back(0);
          }
      for (unsigned int i = 0; i < keys.size(); ++i)
        {
          if (dofs.locally_owned.is_element(keys[i]))
            owned_member_dofs.insert(owned_member_dofs.end(), {keys[i], y_dof[i]});
        }
      // Members grouped by cluster, ascending keys within each.
      {
        std::vector<std::vector<unsigned int>> lists(cluster_offsets.size() - 1);
        for (unsigned int i = 0; i < keys.size(); ++i)
          if (home_index[cluster_of[i]] != numbers::invalid_unsigned_int)
            lists[home_index[cluster_of[i]]].push_back(i);
        for (unsigned int c = 0; c < lists.size(); ++c)
          {
            for (const unsigned int i : lists[c])
              {
                member_index[i] = members.size();
                Member m{};
                m.dof[0] = keys[i];
                m.dof[1] = y_dof[i];
                members.push_back(m);
              }
            cluster_offsets[c + 1] = members.size();
          }
      }
      // Points of the home clusters, and the facets they need.
      std::vector<std::array<unsigned int, 3>> found; // cluster, facet, e
      for (unsigned int g = 0; g < all.size(); ++g)
        for (unsigned int e = 0; e < 2; ++e)
          {
            const unsigned int a0 = node_of_point(all[g] + 9, e, 0);
            const unsigned int n0 = node(dof_of(all[g], 0, a0, 0));
            const unsigned int h  = home_index[cluster_of[n0]];
            if (h != numbers::invalid_unsigned_int)
              found.push_back({{h, g, e}});
          }
      std::sort(found.begin(), found.end(), [&](const auto &x, const auto &y) {
        const double ix = all[x[1]][0], iy = all[y[1]][0];
        return x[0] != y[0] ? x[0] < y[0] : (ix != iy ? ix < iy : x[2] < y[2]);
      });
      std::vector<unsigned int> facet_of_global(all.size(),
                                                numbers::invalid_unsigned_int);
      std::vector<unsigned int> needed;
      for (const auto &x : found)
        needed.push_back(x[1]);
      std::sort(needed.begin(), needed.end());
      needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
      std::sort(needed.begin(), needed.end(), [&](unsigned int x, unsigned int y) {
        return all[x][0] < all[y][0];
      });
      facets.clear();
      for (const unsigned int g : needed)
        {
          facet_of_global[g] = facets.size();
          HomeFacet hf;
          hf.facet_id = static_cast<std::uint64_t>(all[g][0]);
          for (unsigned int i = 0; i < 8; ++i)
            {
              hf.dofs[i]  = static_cast<types::global_dof_index>(all[g][1 + i]);
              hf.shape[i] = all[g][9 + i];
            }
          for (unsigned int i = 0; i < 7; ++i)
            hf.geometry[i] = all[g][17 + i];
          hf.grain = {{static_cast<unsigned int>(all[g][24]),
                       static_cast<unsigned int>(all[g][25])}};
          facets.push_back(hf);
        }
      points.clear();
      point_offsets.assign(cluster_offsets.size(), 0);
      cluster_points.clear();
      for (const auto &x : found)
        {
          const double *f = all[x[1]];
          Point         p;
          p.facet   = facet_of_global[x[1]];
          p.e       = x[2];
          p.cluster = x[0];
          for (unsigned int s = 0; s < 2; ++s)
            p.node[s] =
              member_index[node(dof_of(f, s, node_of_point(f + 9, x[2], s), 0))];
          p.weight  = f[23];
          p.penalty = 0;
          cluster_points.push_back(points.size());
          points.push_back(p);
          ++point_offsets[x[0] + 1];
        }
      std::partial_sum(point_offsets.begin(), point_offsets.end(), point_offsets.begin());

      std::vector<types::global_dof_index> extra;
      for (const auto &hf : facets)
        extra.insert(extra.end(), hf.dofs.begin(), hf.dofs.end());
      std::sort(extra.begin(), extra.end());
      extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
      return extra;
    }

    void
    GrainBoundaryTies::reinit(
      const DofTables                                   &dofs,
      const Materials::CohesiveTriangular::Parameters   &law,
      const Materials::FacetStrengthSampler::Parameters &strength,
      const VectorType                                  &mass,
      const double                                       time_step,
      const std::vector<std::uint64_t>                  &grain_label)
    {
      reinit(dofs,
             Materials::make_cohesive_law(law),
             strength,
             mass,
             time_step,
             grain_label);
    }

    void
    GrainBoundaryTies::reinit(
      const DofTables                                   &dofs,
      std::shared_ptr<const Materials::CohesiveLaw>      law,
      const Materials::FacetStrengthSampler::Parameters &strength,
      const VectorType                                  &mass,
      const double                                       time_step,
      const std::vector<std::uint64_t>                  &grain_label)
    {
      AssertThrow(time_step > 0., ExcMessage("GrainBoundaryTies: need dt > 0."));
      AssertThrow(law->activation() == CohesiveLaw::Activation::extrinsic,
                  ExcMessage("GrainBoundaryTies carries extrinsic grain-"
                             "boundary laws; an intrinsic one is "
                             "CohesiveForce's."));
      dof_tables   = &dofs;
      cohesive_law = std::move(law);
      const Materials::FacetStrengthSampler sampler(strength);

      facet_law.resize(facets.size());
      facet_indices.resize(8 * facets.size());
      for (unsigned int k = 0; k < facets.size(); ++k)
        {
          facet_law[k] = cohesive_law->facet(sampler.sample(
            facets[k].facet_id, strength_labels(facets[k].grain, grain_label)));
          for (unsigned int i = 0; i < 8; ++i)
            facet_indices[8 * k + i] = dofs.local_index(facets[k].dofs[i]);
        }
      for (auto &m : members)
        for (unsigned int c = 0; c < 2; ++c)
          {
            m.local[c]     = dofs.local_index(m.dof[c]);
            m.mass[c]      = mass.local_element(m.local[c]);
            m.damping[c]   = 0;
            m.tie_force[c] = 0;
            AssertThrow(m.mass[c] > 0.,
                        ExcMessage("GrainBoundaryTies: a grain-boundary node "
                                   "without mass (a periodic slave?)."));
          }
      owned_member_local.clear();
      for (const auto i : owned_member_dofs)
        owned_member_local.push_back(dofs.local_index(i));

      // Penalty: Gershgorin rows of M^{-1/2} K M^{-1/2} per unit stiffness,
      // per node and component; k_p = 1/(Δt² max R) over the point's rows.
      std::vector<double> rows(2 * members.size(), 0.);
      for (const auto &p : points)
        for (unsigned int c = 0; c < 2; ++c)
          {
            const double i0 = 1. / std::sqrt(members[p.node[0]].mass[c]);
            const double i1 = 1. / std::sqrt(members[p.node[1]].mass[c]);
            rows[2 * p.node[0] + c] += p.weight * i0 * (i0 + i1);
            rows[2 * p.node[1] + c] += p.weight * i1 * (i0 + i1);
          }
      for (auto &p : points)
        {
          double r = 0;
          for (unsigned int s = 0; s < 2; ++s)
            for (unsigned int c = 0; c < 2; ++c)
              r = std::max(r, rows[2 * p.node[s] + c]);
          p.penalty = 1. / (time_step * time_step * r);
        }

      n_state = cohesive_law->n_state_variables();
      AssertThrow(n_state <= CohesiveLaw::max_state_variables,
                  ExcMessage("GrainBoundaryTies: the law's history is larger "
                             "than CohesiveLaw::max_state_variables."));
      state_old.resize(points.size() * n_state);
      tied_old.resize(points.size());
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          cohesive_law->initialize_state(&state_old[n_state * q]);
          tied_old[q] = cohesive_law->tied(&state_old[n_state * q]);
        }
      state_new = state_old;
      tied_new  = tied_old;
      reported_tied.assign(points.size(), 1);
      label.assign(members.size(), 0);
      unsigned int largest = 1;
      for (unsigned int c = 0; c + 1 < cluster_offsets.size(); ++c)
        largest = std::max(largest, cluster_offsets[c + 1] - cluster_offsets[c]);
      potential.assign(2 * members.size(), 0.);
      group_position.assign(members.size(), 0);
      group_nodes.assign(largest, 0);
      laplacian.assign(largest * largest, 0.);
      work.assign(largest * largest, 0.);
      rhs.assign(largest, 0.);
      retied.assign(cluster_offsets.size() - 1, 0);
      dofs.initialize_vector(correction);
      retie_dissipation = 0;
    }

    void
    GrainBoundaryTies::label_groups(const unsigned int c)
    {
      const unsigned int m0 = cluster_offsets[c], m1 = cluster_offsets[c + 1];
      for (unsigned int m = m0; m < m1; ++m)
        label[m] = m;
      for (unsigned int j = point_offsets[c]; j < point_offsets[c + 1]; ++j)
        {
          const unsigned int q = cluster_points[j];
          if (!tied_old[q])
            continue;
          const Point       &p    = points[q];
          const unsigned int keep = label[p.node[0]], drop = label[p.node[1]];
          if (keep != drop)
            for (unsigned int m = m0; m < m1; ++m)
              if (label[m] == drop)
                label[m] = keep;
        }
    }

    // The tie forces of each group split among its tied points as springs
    // of one stiffness per unit length would carry them: the point forces
    // w_e (φ_X − φ_Y) with L φ = F, L the graph Laplacian of the group
    // weighted by the points' weights, one node grounded (Σ F = 0). This
    // minimizes Σ |force_e|²/w_e under equilibrium; for a node pair it is
    // F_X/W on every point, at a triple junction it resolves the cycle.
    void
    GrainBoundaryTies::distribute_tie_forces(const unsigned int c)
    {
      const unsigned int m0 = cluster_offsets[c], m1 = cluster_offsets[c + 1];
      for (unsigned int m = m0; m < m1; ++m)
        potential[2 * m] = potential[2 * m + 1] = 0;
      for (unsigned int m = m0; m < m1; ++m)
        {
          if (label[m] != m) // each group once, from its root
            continue;
          unsigned int n = 0;
          for (unsigned int k = m0; k < m1; ++k)
            if (label[k] == m)
              {
                group_position[k] = n;
                group_nodes[n++]  = k;
              }
          if (n < 2)
            continue;
          std::fill(laplacian.begin(), laplacian.begin() + n * n, 0.);
          for (unsigned int j = point_offsets[c]; j < point_offsets[c + 1]; ++j)
            {
              const Point &p = points[cluster_points[j]];
              if (!tied_old[cluster_points[j]] || label[p.node[0]] != m)
                continue;
              const unsigned int a = group_position[p.node[0]];
              const unsigned int b = group_position[p.node[1]];
              laplacian[a * n + a] += p.weight;
              laplacian[b * n + b] += p.weight;
              laplacian[a * n + b] -= p.weight;
              laplacian[b * n + a] -= p.weight;
            }
          // Node 0 grounded: Gaussian elimination on rows/columns 1..n-1
          // (symmetric positive definite for a connected group).
          for (unsigned int comp = 0; comp < 2; ++comp)
            {
              for (unsigned int i = 1; i < n; ++i)
                rhs[i] = members[group_nodes[i]].tie_force[comp];
              std::copy(laplacian.begin(), laplacian.begin() + n * n, work.begin());
              for (unsigned int i = 1; i < n; ++i)
                for (unsigned int r = i + 1; r < n; ++r)
                  {
                    const double factor = work[r * n + i] / work[i * n + i];
                    for (unsigned int k = i; k < n; ++k)
                      work[r * n + k] -= factor * work[i * n + k];
                    rhs[r] -= factor * rhs[i];
                  }
              for (unsigned int i = n - 1; i >= 1; --i)
                {
                  double x = rhs[i];
                  for (unsigned int k = i + 1; k < n; ++k)
                    x -= work[i * n + k] * potential[2 * group_nodes[k] + comp];
                  potential[2 * group_nodes[i] + comp] = x / work[i * n + i];
                }
            }
        }
    }

    void
    GrainBoundaryTies::save_state(StateRecords &records) const
    {
      std::vector<double> values;
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          const Point &p = points[q];
          values.assign(1, q < reported.size() ? reported[q] : 0);
          for (const unsigned int node : p.node)
            values.insert(values.end(),
                          members[node].tie_force,
                          members[node].tie_force + 2);
          values.insert(values.end(),
                        &state_old[n_state * q],
                        &state_old[n_state * (q + 1)]);
          records.put(StateRecords::point_key(facets[p.facet].facet_id, p.e),
                      values);
        }
      records.put_sum("retie dissipation", retie_dissipation);
    }

    void
    GrainBoundaryTies::load_state(const StateRecords &records)
    {
      reported.assign(points.size(), 0);
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          const Point  &p    = points[q];
          const double *from =
            records
              .get(StateRecords::point_key(facets[p.facet].facet_id, p.e),
                   5 + n_state)
              .data();
          reported[q] = *from++ > 0;
          for (const unsigned int node : p.node)
            for (unsigned int c = 0; c < 2; ++c)
              members[node].tie_force[c] = *from++;
          std::copy(from, from + n_state, &state_old[n_state * q]);
          tied_old[q] = cohesive_law->tied(&state_old[n_state * q]);
          keep_state(q);
        }
      retie_dissipation = records.get_sum("retie dissipation");
      // The crack-face contact rebuilds its groups from all-tied.
      reported_tied.assign(points.size(), 1);
    }

    void
    GrainBoundaryTies::mark_failed(const std::vector<std::uint64_t> &facet_ids)
    {
      for (unsigned int q = 0; q < points.size(); ++q)
        if (std::binary_search(facet_ids.begin(),
                               facet_ids.end(),
                               facets[points[q].facet].facet_id))
          {
            cohesive_law->mark_failed(CohesiveLaw::Input(),
                                      &state_old[n_state * q]);
            tied_old[q] = cohesive_law->tied(&state_old[n_state * q]);
            keep_state(q);
          }
    }

    void
    GrainBoundaryTies::keep_state(const unsigned int q)
    {
      std::copy(&state_old[n_state * q],
                &state_old[n_state * (q + 1)],
                &state_new[n_state * q]);
      tied_new[q] = tied_old[q];
    }

    void
    GrainBoundaryTies::set_damping(const VectorType &damping)
    {
      VectorType ghosted(damping);
      ghosted.update_ghost_values();
      for (auto &m : members)
        for (unsigned int c = 0; c < 2; ++c)
          m.damping[c] = ghosted.local_element(m.local[c]);
    }

    void
    GrainBoundaryTies::tie_velocities(VectorType  &v,
                                      VectorType  *u,
                                      const double dt,
                                      const Stage  stage)
    {
      Assert(dof_tables != nullptr, ExcMessage("Call reinit() first."));
      v.update_ghost_values();
      const unsigned int n_clusters = cluster_offsets.size() - 1;
      for (unsigned int c = 0; c < n_clusters; ++c)
        {
          label_groups(c);
          const unsigned int m0 = cluster_offsets[c], m1 = cluster_offsets[c + 1];
          if (stage != Stage::after_prediction)
            for (unsigned int m = m0; m < m1; ++m)
              members[m].tie_force[0] = members[m].tie_force[1] = 0;
          for (unsigned int m = m0; m < m1; ++m)
            {
              // Each group once, from its first member.
              bool first = true;
              for (unsigned int k = m0; k < m && first; ++k)
                first = label[k] != label[m];
              if (!first)
                continue;
              unsigned int size = 0;
              for (unsigned int k = m; k < m1; ++k)
                size += label[k] == label[m];
              if (size < 2)
                continue;
              for (unsigned int comp = 0; comp < 2; ++comp)
                {
                  // The group's update: mass-weighted, and with the
                  // implicit damping of the second half kick at
                  // after_correction (set_damping()).
                  const auto weight = [&](const unsigned int k) {
                    return members[k].mass[comp] +
                           (stage == Stage::after_correction ?
                              0.5 * dt * members[k].damping[comp] :
                              0.);
                  };
                  double p = 0, mass = 0;
                  for (unsigned int k = m; k < m1; ++k)
                    if (label[k] == label[m])
                      {
                        p += weight(k) * v.local_element(members[k].local[comp]);
                        mass += weight(k);
                      }
                  const double v_g = p / mass;
                  for (unsigned int k = m; k < m1; ++k)
                    if (label[k] == label[m])
                      {
                        const double dv =
                          v_g - v.local_element(members[k].local[comp]);
                        correction.local_element(members[k].local[comp]) = dv;
                        if (stage == Stage::after_correction)
                          {
                            members[k].tie_force[comp] =
                              weight(k) * dv / (0.5 * dt);
                            if (retied[c])
                              retie_dissipation +=
                                0.5 * members[k].mass[comp] * dv * dv;
                          }
                      }
                }
            }
          if (stage == Stage::after_correction)
            retied[c] = 0;
        }
      correction.compress(VectorOperation::add);
      for (const unsigned int i : owned_member_local)
        {
          const double dv = correction.local_element(i);
          v.local_element(i) += dv;
          if (u != nullptr && stage == Stage::after_prediction)
            u->local_element(i) += dt * dv;
          correction.local_element(i) = 0;
        }
    }

    CohesiveForce::Sums
    GrainBoundaryTies::add_forces(const VectorType &u, VectorType &f)
    {
      CohesiveForce::Sums sums;
      double              uk[8];
      FacetKinematics     kin;
      const unsigned int  n_clusters = cluster_offsets.size() - 1;
      // A point's energies and state counts.
      const auto account = [&sums](const CohesiveLaw::Output &out,
                                   const Point               &p) {
        const double w = p.weight;
        sums.stored_energy += out.stored_energy * w;
        sums.dissipated_energy += out.dissipated_energy * w;
        sums.friction_work += out.friction_work * w;
        if (out.status == CohesiveLaw::Status::softening)
          sums.softening_length += w;
        else if (out.status == CohesiveLaw::Status::failed)
          sums.failed_length += w;
        if (p.e == 0)
          {
            sums.n_softening += out.status == CohesiveLaw::Status::softening;
            sums.n_failed += out.status == CohesiveLaw::Status::failed;
          }
      };
      for (unsigned int c = 0; c < n_clusters; ++c)
        {
          label_groups(c);
          distribute_tie_forces(c);
          for (unsigned int j = point_offsets[c]; j < point_offsets[c + 1]; ++j)
            {
              const unsigned int  q   = cluster_points[j];
              const Point        &p   = points[q];
              const unsigned int *idx = &facet_indices[8 * p.facet];
              const double       *N   = facets[p.facet].shape.data();
              const double       *geo = facets[p.facet].geometry.data();
              const auto &facet = facet_law[p.facet];
              double     *now   = &state_new[n_state * q];
              double      start[CohesiveLaw::max_state_variables];
              std::copy(&state_old[n_state * q],
                        &state_old[n_state * (q + 1)],
                        start);
              CohesiveLaw::Output out;
              // The tie traction of a tied point: its share of the group's
              // tie forces (distribute_tie_forces()).
              Tensor<1, 2> T;
              if (tied_old[q])
                for (unsigned int comp = 0; comp < 2; ++comp)
                  T[comp] = potential[2 * p.node[0] + comp] -
                            potential[2 * p.node[1] + comp];
              if (tied_old[q] && cohesive_law->holds(facet, start, T.norm()))
                {
                  // Far from release in any direction: the point stays tied
                  // and carries nothing. update() of a tied point reads no
                  // jump, so skipping the kinematics changes no bit.
                  cohesive_law->update(
                    facet, CohesiveLaw::Input(), start, now, out, p.penalty);
                  tied_new[q] = cohesive_law->tied(now);
                  account(out, p);
                  continue;
                }
              for (unsigned int i = 0; i < 8; ++i)
                uk[i] = u.local_element(idx[i]);
              facet_kinematics(uk, N, geo, kin);
              CohesiveLaw::Input in;
              in.opening = kin.jump[p.e] * kin.n;
              in.slip    = kin.jump[p.e] * kin.t;
              if (tied_old[q])
                cohesive_law->release(facet, in, T * kin.n, T * kin.t, start);
              cohesive_law->update(facet, in, start, now, out, p.penalty);
              tied_new[q] = cohesive_law->tied(now);
              // An opening point (released, not failed) tied again.
              if (tied_new[q] && !cohesive_law->tied(start) &&
                  !cohesive_law->failed(start))
                retied[c] = 1;

              const double w = p.weight;
              // A failed point left to the crack-face contact carries
              // nothing (CohesiveForce::set_failed_points_free()).
              const bool free = failed_points_free &&
                                out.status == CohesiveLaw::Status::failed;
              if (free)
                {
                  out.normal_traction     = 0.;
                  out.tangential_traction = 0.;
                  out.stored_energy       = 0.;
                  out.friction_work       = 0.;
                }
              if (out.normal_traction != 0. || out.tangential_traction != 0.)
                {
                  const Tensor<1, 2> T = (out.normal_traction * w) * kin.n +
                                         (out.tangential_traction * w) * kin.t;
                  for (unsigned int a = 0; a < 2; ++a)
                    for (unsigned int comp = 0; comp < 2; ++comp)
                      {
                        f.local_element(idx[2 * a + comp]) += T[comp] * N[4 * p.e + a];
                        f.local_element(idx[4 + 2 * a + comp]) -=
                          T[comp] * N[4 * p.e + 2 + a];
                      }
                }
              account(out, p);
            }
        }
      sums.dissipated_energy += retie_dissipation;
      return sums;
    }

    void
    GrainBoundaryTies::append_new_failures(std::vector<std::uint64_t> &ids)
    {
      reported.resize(points.size(), 0);
      for (unsigned int q = 0; q < points.size(); ++q)
        if (!reported[q] && cohesive_law->failed(&state_old[n_state * q]))
          {
            reported[q] = 1;
            ids.push_back(facets[points[q].facet].facet_id);
          }
    }

    void
    GrainBoundaryTies::append_failed(std::vector<std::uint64_t> &ids) const
    {
      for (unsigned int q = 0; q < points.size(); ++q)
        if (cohesive_law->failed(&state_old[n_state * q]))
          ids.push_back(facets[points[q].facet].facet_id);
    }

    void
    GrainBoundaryTies::append_tie_changes(std::vector<std::uint64_t> &codes)
    {
      reported_tied.resize(points.size(), 1);
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          const unsigned char tied = tied_old[q];
          if (tied != reported_tied[q])
            {
              reported_tied[q] = tied;
              codes.push_back(4 * facets[points[q].facet].facet_id +
                              2 * points[q].e + tied);
            }
        }
    }

    GrainBoundaryTies::Statistics
    GrainBoundaryTies::statistics() const
    {
      Assert(dof_tables != nullptr, ExcMessage("Call reinit() first."));
      const MPI_Comm comm = dof_tables->dof_handler.get_communicator();
      double         lo = std::numeric_limits<double>::max(), hi = 0;
      for (const auto &p : points)
        {
          lo = std::min(lo, p.penalty);
          hi = std::max(hi, p.penalty);
        }
      Statistics s;
      s.n_clusters       = n_global_clusters;
      s.n_points         = n_global_points;
      s.max_cluster_size = global_max_cluster;
      s.min_penalty      = Utilities::MPI::min(lo, comm);
      s.max_penalty      = Utilities::MPI::max(hi, comm);
      return s;
    }

    std::vector<CohesiveForce::PointStatus>
    GrainBoundaryTies::point_statuses() const
    {
      std::vector<CohesiveForce::PointStatus> records;
      for (unsigned int q = 0; q < points.size(); ++q)
        {
          const auto s = cohesive_law->summary(facet_law[points[q].facet],
                                               &state_old[n_state * q]);
          records.push_back({facets[points[q].facet].facet_id,
                             points[q].e,
                             s.damage,
                             s.lambda_max,
                             static_cast<unsigned int>(s.status)});
        }
      return records;
    }
  } // namespace Physics
} // namespace GrainShear
