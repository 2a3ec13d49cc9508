#include <grainshear/physics/contact_conduction.h>

#include <algorithm>

namespace GrainShear
{
  namespace Physics
  {
    std::vector<types::global_dof_index>
    ContactConduction::ghost_dofs(const ContactInterfaces &contact,
                                  const unsigned int       n_components)
    {
      std::vector<types::global_dof_index> extra;
      for (unsigned int k = 0; k < contact.n_nodes(); ++k)
        if (contact.holds_node(k))
          for (unsigned int j = contact.member_begin(k); j < contact.member_begin(k + 1); ++j)
            extra.push_back(scalar_dof(contact.member_dof(j), n_components));
      std::sort(extra.begin(), extra.end());
      extra.erase(std::unique(extra.begin(), extra.end()), extra.end());
      return extra;
    }

    void
    ContactConduction::reinit(const DofTables         &temperature_dofs,
                              const ContactInterfaces &contact,
                              const unsigned int       n_components,
                              const VectorType        &capacity,
                              const double             h)
    {
      conductance = h;
      lambda      = 0.;
      banded      = contact.banded();
      if (!active()) // no ghosts were asked for
        return;
      const unsigned int n_nodes   = contact.n_nodes();
      const unsigned int n_members = contact.member_begin(n_nodes);
      tributary                    = contact.node_tributary_lengths();
      node_begin.resize(n_nodes + 1);
      member_local.resize(n_members);
      member_share.resize(n_members);
      member_owned.resize(n_members);
      is_slave.assign(n_nodes, 0);
      sum_w.assign(n_nodes, 0.);
      sum_wT.assign(n_nodes, 0.);
      slave_T.assign(n_nodes, 0.);
      reverse_q.assign(n_nodes, 0.);
      const unsigned int n_owned = capacity.locally_owned_size();
      double longest = 0.;
      for (const double l : tributary)
        longest = std::max(longest, l);
      for (unsigned int k = 0; k <= n_nodes; ++k)
        node_begin[k] = contact.member_begin(k);
      node_counted.assign(n_nodes, 0);
      for (unsigned int k = 0; k < n_nodes; ++k)
        {
          node_counted[k] = contact.counts_node(k);
          if (!contact.holds_node(k)) // outside this rank's band: no links
            {
              for (unsigned int j = node_begin[k]; j < node_begin[k + 1]; ++j)
                {
                  member_local[j] = numbers::invalid_unsigned_int;
                  member_owned[j] = 0;
                  member_share[j] = 0.;
                }
              continue;
            }
          double node_capacity = 0.;
          for (unsigned int j = node_begin[k]; j < node_begin[k + 1]; ++j)
            {
              member_local[j] = temperature_dofs.local_index(
                scalar_dof(contact.member_dof(j), n_components));
              member_owned[j]  = member_local[j] < n_owned;
              member_share[j]  = capacity.local_element(member_local[j]);
              node_capacity   += member_share[j];
            }
          AssertThrow(node_capacity > 0.,
                      ExcMessage("ContactConduction: a surface node without "
                                 "heat capacity (update the capacity's "
                                 "ghosts before reinit())."));
          for (unsigned int j = node_begin[k]; j < node_begin[k + 1]; ++j)
            member_share[j] /= node_capacity;
          lambda = std::max(lambda,
                            2. * h * (tributary[k] + longest) / node_capacity);
        }
      // (The band's nodes differ between the ranks; the bound must not.)
      if (banded)
        lambda = Utilities::MPI::max(lambda, capacity.get_mpi_communicator());
    }

    double
    ContactConduction::node_temperature(const unsigned int k,
                                        const VectorType  &T) const
    {
      double sum = 0.;
      for (unsigned int j = node_begin[k]; j < node_begin[k + 1]; ++j)
        sum += member_share[j] * T.local_element(member_local[j]);
      return sum;
    }

    void
    ContactConduction::add_to_node(const unsigned int k,
                                   const double       q,
                                   VectorType        &power) const
    {
      for (unsigned int j = node_begin[k]; j < node_begin[k + 1]; ++j)
        if (banded || member_owned[j]) // band: ghost entries too (compress)
          power.local_element(member_local[j]) += member_share[j] * q;
    }

    void
    ContactConduction::add_power(const ContactResult &result,
                                 const VectorType    &T,
                                 VectorType          &power) const
    {
      if (!active())
        return;
      // Per node touched by a link: slave or not, Σ N and Σ N T_slave over
      // the links it is a master of.
      for (const ContactResult::Link &link : result.links)
        for (const unsigned int k : {link.slave, link.a, link.b})
          {
            is_slave[k] = 0;
            sum_w[k]    = 0.;
            sum_wT[k]   = 0.;
          }
      for (const ContactResult::Link &link : result.links)
        {
          is_slave[link.slave] = 1;
          slave_T[link.slave]  = node_temperature(link.slave, T);
        }
      // The slaves' halves (ghost band: only the links whose slave this
      // rank counts; Σ N over every link of this rank's result, for the
      // master-only halves this rank counts).
      for (const ContactResult::Link &link : result.links)
        {
          const double T_s = slave_T[link.slave];
          for (const auto &[k, w] : {std::make_pair(link.a, link.w_a),
                                     std::make_pair(link.b, link.w_b)})
            if (w > 0.)
              {
                sum_w[k] += w;
                sum_wT[k] += w * T_s;
              }
          if (banded && !node_counted[link.slave])
            continue;
          const double T_master = link.w_a * node_temperature(link.a, T) +
                                  link.w_b * node_temperature(link.b, T);
          const double q = 0.5 * conductance * tributary[link.slave] * (T_master - T_s);
          add_to_node(link.slave, q, power);
          add_to_node(link.a, -link.w_a * q, power);
          if (link.b != link.a)
            add_to_node(link.b, -link.w_b * q, power);
        }
      // The halves of the master nodes that are no slave themselves (the
      // reverse pass found nothing there): towards the N-weighted mean of
      // their slaves, given back to those slaves with the same weights.
      for (const ContactResult::Link &link : result.links)
        for (const unsigned int k : {link.a, link.b})
          if (!is_slave[k] && sum_w[k] > 0. && (!banded || node_counted[k]))
            {
              const double q = 0.5 * conductance * tributary[k] *
                               (sum_wT[k] / sum_w[k] - node_temperature(k, T));
              add_to_node(k, q, power);
              is_slave[k]  = 2; // done
              reverse_q[k] = q / sum_w[k];
            }
      for (const ContactResult::Link &link : result.links)
        for (const auto &[k, w] : {std::make_pair(link.a, link.w_a),
                                   std::make_pair(link.b, link.w_b)})
          if (is_slave[k] == 2 && w > 0.) // (a vertex link has w_b = 0)
            add_to_node(link.slave, -w * reverse_q[k], power);
    }
  } // namespace Physics
} // namespace GrainShear
