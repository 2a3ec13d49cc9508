#include <deal.II/base/mpi.h>

#include <grainshear/physics/grain_boundary_conduction.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      /// Union-find root with path halving.
      unsigned int
      find_root(std::vector<unsigned int> &parent, unsigned int i)
      {
        while (parent[i] != i)
          {
            parent[i] = parent[parent[i]];
            i         = parent[i];
          }
        return i;
      }

      /// The node of a facet side that a point sits on: the a with N_a = 1,
      /// or 2 if the point lies between the side's nodes.
      unsigned int
      node_at(const std::array<double, 2> &shape)
      {
        for (unsigned int a = 0; a < 2; ++a)
          if (std::abs(shape[a] - 1.) < 1e-9 && std::abs(shape[1 - a]) < 1e-9)
            return a;
        return 2;
      }
    } // namespace

    std::vector<types::global_dof_index>
    GrainBoundaryConduction::collect(const CohesiveForce &cohesive,
                                     const unsigned int   n_components,
                                     const DofTables     &temperature_dofs,
                                     const double         h)
    {
      conductance = h;
      comm        = temperature_dofs.dof_handler.get_communicator();
      points.clear();
      links.clear();
      member_dof.clear();
      owned_member_dof.clear();
      cluster_begin.assign(1, 0);
      link_begin.assign(1, 0);
      by_facet.clear();
      failed_facets.clear();
      n_uncoupled_local = 0;
      n_clusters_global = 0;
      std::vector<types::global_dof_index> extra;
      if (h == 0.)
        return extra;

      const auto &records = cohesive.facet_records();
      if (!is_perfect())
        {
          for (const auto &r : records)
            for (unsigned int e = 0; e < 2; ++e)
              {
                Point p;
                p.facet_id = r.facet_id;
                p.weight   = 0.5 * r.length;
                for (unsigned int s = 0; s < 2; ++s)
                  for (unsigned int a = 0; a < 2; ++a)
                    {
                      p.dofs[2 * s + a] =
                        scalar_dof(r.dofs[s][a][0], n_components);
                      p.shape[2 * s + a] = r.shape[e][s][a];
                      extra.push_back(p.dofs[2 * s + a]);
                    }
                points.push_back(p);
              }
          std::sort(extra.begin(), extra.end());
          extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
          return extra;
        }

      // Perfect: the coincident points of every rank, as (facet, node of
      // side 0, node of side 1).
      std::vector<std::uint64_t> local;
      for (const auto &r : records)
        for (unsigned int e = 0; e < 2; ++e)
          {
            const unsigned int a0 = node_at({{r.shape[e][0][0], r.shape[e][0][1]}});
            const unsigned int a1 = node_at({{r.shape[e][1][0], r.shape[e][1][1]}});
            if (a0 == 2 || a1 == 2)
              {
                ++n_uncoupled_local;
                continue;
              }
            local.insert(local.end(),
                         {r.facet_id,
                          scalar_dof(r.dofs[0][a0][0], n_components),
                          scalar_dof(r.dofs[1][a1][0], n_components)});
          }
      std::vector<std::uint64_t> all;
      for (const auto &chunk : Utilities::MPI::all_gather(comm, local))
        all.insert(all.end(), chunk.begin(), chunk.end());

      std::vector<types::global_dof_index> nodes;
      for (std::size_t i = 0; i < all.size(); i += 3)
        nodes.insert(nodes.end(),
                     {static_cast<types::global_dof_index>(all[i + 1]),
                      static_cast<types::global_dof_index>(all[i + 2])});
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      const auto node_index = [&](const types::global_dof_index d) {
        return static_cast<unsigned int>(
          std::lower_bound(nodes.begin(), nodes.end(), d) - nodes.begin());
      };
      std::vector<unsigned int> parent(nodes.size());
      for (unsigned int i = 0; i < parent.size(); ++i)
        parent[i] = i;
      for (std::size_t i = 0; i < all.size(); i += 3)
        {
          const unsigned int r0 = find_root(parent, node_index(all[i + 1]));
          const unsigned int r1 = find_root(parent, node_index(all[i + 2]));
          parent[std::max(r0, r1)] = std::min(r0, r1);
        }

      // Owners: p4est numbers each rank's DoFs contiguously.
      const IndexSet &owned = temperature_dofs.locally_owned;
      AssertThrow(owned.is_contiguous(),
                  ExcMessage("GrainBoundaryConduction: owned DoFs not contiguous."));
      const std::array<types::global_dof_index, 2> range = {
        {owned.n_elements() ? owned.nth_index_in_set(0) : 0,
         owned.n_elements() ? owned.nth_index_in_set(0) + owned.n_elements() : 0}};
      const auto ranges = Utilities::MPI::all_gather(comm, range);
      const auto owner  = [&](const types::global_dof_index d) {
        for (unsigned int r = 0; r < ranges.size(); ++r)
          if (d >= ranges[r][0] && d < ranges[r][1])
            return r;
        AssertThrow(false, ExcMessage("GrainBoundaryConduction: DoF without owner."));
        return 0u;
      };
      const unsigned int me = Utilities::MPI::this_mpi_process(comm);

      // A cluster is homed at the owner of its smallest DoF, the first of
      // its nodes in ascending order.
      constexpr int        not_seen = -1, elsewhere = -2;
      std::vector<int>     cluster_of_root(nodes.size(), not_seen);
      std::vector<std::pair<unsigned int, unsigned int>> homed; // (cluster, node)
      unsigned int         n_homed = 0;
      for (unsigned int i = 0; i < nodes.size(); ++i)
        {
          const unsigned int r = find_root(parent, i);
          if (cluster_of_root[r] == not_seen)
            {
              ++n_clusters_global;
              cluster_of_root[r] = owner(nodes[i]) == me ? int(n_homed++) : elsewhere;
            }
          if (cluster_of_root[r] >= 0)
            homed.emplace_back(cluster_of_root[r], i);
          if (owner(nodes[i]) == me)
            owned_member_dof.push_back(nodes[i]);
        }
      std::sort(homed.begin(), homed.end());
      std::vector<unsigned int> member_of_node(nodes.size(), 0);
      cluster_begin.assign(n_homed + 1, 0);
      for (const auto &[c, i] : homed)
        {
          member_of_node[i] = member_dof.size();
          member_dof.push_back(nodes[i]);
          ++cluster_begin[c + 1];
        }
      for (unsigned int c = 0; c < n_homed; ++c)
        cluster_begin[c + 1] += cluster_begin[c];

      std::vector<std::pair<unsigned int, Link>> homed_links;
      for (std::size_t i = 0; i < all.size(); i += 3)
        {
          const unsigned int n0 = node_index(all[i + 1]), n1 = node_index(all[i + 2]);
          const int          c  = cluster_of_root[find_root(parent, n0)];
          if (c >= 0)
            {
              Link link;
              link.facet_id  = all[i];
              link.member[0] = member_of_node[n0];
              link.member[1] = member_of_node[n1];
              homed_links.emplace_back(c, link);
            }
        }
      std::stable_sort(homed_links.begin(),
                       homed_links.end(),
                       [](const auto &x, const auto &y) { return x.first < y.first; });
      link_begin.assign(n_homed + 1, 0);
      for (const auto &[c, link] : homed_links)
        {
          links.push_back(link);
          ++link_begin[c + 1];
        }
      for (unsigned int c = 0; c < n_homed; ++c)
        link_begin[c + 1] += link_begin[c];
      return member_dof;
    }

    void
    GrainBoundaryConduction::reinit(const DofTables  &temperature_dofs,
                                    const VectorType &capacity)
    {
      lambda = 0.;
      by_facet.clear();
      if (!active())
        return;
      if (is_perfect())
        {
          member_local.resize(member_dof.size());
          member_capacity.resize(member_dof.size());
          for (unsigned int j = 0; j < member_dof.size(); ++j)
            {
              member_local[j]    = temperature_dofs.local_index(member_dof[j]);
              member_capacity[j] = capacity.local_element(member_local[j]);
            }
          owned_member_local.resize(owned_member_dof.size());
          for (unsigned int j = 0; j < owned_member_dof.size(); ++j)
            owned_member_local[j] = temperature_dofs.local_index(owned_member_dof[j]);
          label.resize(member_dof.size());
          group_heat.resize(member_dof.size());
          group_capacity.resize(member_dof.size());
          temperature_dofs.initialize_vector(correction);
          for (unsigned int l = 0; l < links.size(); ++l)
            by_facet.emplace_back(links[l].facet_id, l);
        }
      else
        {
          // Gershgorin rows of C⁻¹ K_gb: the point's matrix is h w g gᵀ
          // with g = (−N of side 0, N of side 1), Σ |g| = 2.
          VectorType row;
          temperature_dofs.initialize_vector(row);
          for (unsigned int k = 0; k < points.size(); ++k)
            {
              Point &p = points[k];
              for (unsigned int i = 0; i < 4; ++i)
                {
                  p.local[i] = temperature_dofs.local_index(p.dofs[i]);
                  row.local_element(p.local[i]) +=
                    2. * conductance * p.weight * std::abs(p.shape[i]);
                }
              by_facet.emplace_back(p.facet_id, k);
            }
          row.compress(VectorOperation::add);
          for (unsigned int i = 0; i < row.locally_owned_size(); ++i)
            if (capacity.local_element(i) > 0.)
              lambda = std::max(lambda, row.local_element(i) / capacity.local_element(i));
          lambda = Utilities::MPI::max(lambda, comm);
        }
      std::sort(by_facet.begin(), by_facet.end());
    }

    void
    GrainBoundaryConduction::mark_failed(const std::vector<std::uint64_t> &facet_ids)
    {
      if (!active() ||
          Utilities::MPI::sum(static_cast<unsigned long long>(facet_ids.size()),
                              comm) == 0)
        return;
      for (const auto &chunk : Utilities::MPI::all_gather(comm, facet_ids))
        for (const std::uint64_t id : chunk)
          {
            const auto at =
              std::lower_bound(failed_facets.begin(), failed_facets.end(), id);
            if (at != failed_facets.end() && *at == id)
              continue;
            failed_facets.insert(at, id);
            const auto range = std::equal_range(
              by_facet.begin(),
              by_facet.end(),
              std::make_pair(id, 0u),
              [](const auto &x, const auto &y) { return x.first < y.first; });
            for (auto it = range.first; it != range.second; ++it)
              (is_perfect() ? links[it->second].intact :
                              points[it->second].intact) = false;
          }
    }

    void
    GrainBoundaryConduction::add_power(const VectorType &T, VectorType &power) const
    {
      if (!active() || is_perfect())
        return;
      for (const Point &p : points)
        if (p.intact)
          {
            const double T0 = p.shape[0] * T.local_element(p.local[0]) +
                              p.shape[1] * T.local_element(p.local[1]);
            const double T1 = p.shape[2] * T.local_element(p.local[2]) +
                              p.shape[3] * T.local_element(p.local[3]);
            const double q = conductance * p.weight * (T1 - T0);
            for (unsigned int a = 0; a < 2; ++a)
              {
                power.local_element(p.local[a]) += p.shape[a] * q;
                power.local_element(p.local[2 + a]) -= p.shape[2 + a] * q;
              }
          }
    }

    void
    GrainBoundaryConduction::equalize(VectorType &T)
    {
      if (!active() || !is_perfect())
        return;
      correction = 0.;
      correction.zero_out_ghost_values();
      const unsigned int n_clusters = cluster_begin.size() - 1;
      for (unsigned int c = 0; c < n_clusters; ++c)
        {
          const unsigned int m0 = cluster_begin[c], m1 = cluster_begin[c + 1];
          for (unsigned int m = m0; m < m1; ++m)
            {
              label[m]          = m;
              group_heat[m]     = 0.;
              group_capacity[m] = 0.;
            }
          for (unsigned int l = link_begin[c]; l < link_begin[c + 1]; ++l)
            if (links[l].intact)
              {
                const unsigned int r0 = find_root(label, links[l].member[0]);
                const unsigned int r1 = find_root(label, links[l].member[1]);
                label[std::max(r0, r1)] = std::min(r0, r1);
              }
          for (unsigned int m = m0; m < m1; ++m)
            {
              const unsigned int r = find_root(label, m);
              group_heat[r] += member_capacity[m] * T.local_element(member_local[m]);
              group_capacity[r] += member_capacity[m];
            }
          for (unsigned int m = m0; m < m1; ++m)
            {
              const unsigned int r = find_root(label, m);
              if (r != m || group_capacity[r] != member_capacity[m])
                correction.local_element(member_local[m]) =
                  group_heat[r] / group_capacity[r] - T.local_element(member_local[m]);
            }
        }
      correction.compress(VectorOperation::add);
      for (const unsigned int i : owned_member_local)
        T.local_element(i) += correction.local_element(i);
      T.update_ghost_values();
    }

    GrainBoundaryConduction::Statistics
    GrainBoundaryConduction::statistics() const
    {
      Statistics s;
      s.n_points = Utilities::MPI::sum(
        static_cast<unsigned int>(is_perfect() ? links.size() : points.size()), comm);
      s.n_clusters  = n_clusters_global;
      s.n_uncoupled = Utilities::MPI::sum(n_uncoupled_local, comm);
      s.n_failed    = failed_facets.size();
      return s;
    }
  } // namespace Physics
} // namespace GrainShear
