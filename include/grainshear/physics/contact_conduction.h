#ifndef grainshear_physics_contact_conduction_h
#define grainshear_physics_contact_conduction_h

#include <grainshear/physics/contact.h>
#include <grainshear/physics/contact_interfaces.h>
#include <grainshear/physics/dof_tables.h>

#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Heat conduction across the contact interfaces (doc/model.md, "Heat
     * across interfaces"): every contact that acts after the contact
     * correction (ContactResult::links: a slave node s on a master segment
     * (a, b) at weights N_a, N_b) is half a conductance h over the slave's
     * tributary reference length l_s,
     *   q = ½ h l_s (N_a T_a + N_b T_b − T_s)   (W per m of thickness),
     * q into s, N_a q out of a, N_b q out of b: the heat leaving one side
     * enters the other, so the heat content is conserved exactly. The other
     * half belongs to the other surface's nodes: with symmetric passes a
     * persistent contact makes each node a slave once (both surfaces cover
     * the contact area, each gets half); a master node that is no slave in
     * the step (the reverse pass found nothing there) conducts its half,
     * ½ h l_m (T̄ − T_m), towards T̄ = Σ N_m T_s / Σ N_m over the links it
     * is a master of, and gives it back to those slaves by the same
     * weights. So a closed contact conducts h over its area once, whichever
     * passes found it. A kernel
     * node that merges several vertices (a grain boundary meeting the
     * surface, the periodic image) has the capacity-weighted mean
     * temperature of its members and shares its power among them by
     * capacity, so its members' temperatures change alike.
     *
     * MPI, as the contact (ContactInterfaces, doc/contact_kernel.md, "Ghost
     * band"). Redundancy route: every rank has every surface temperature DoF
     * as a ghost, evaluates every link from the same kernel result and adds
     * to its owned entries only: no communication. Ghost band: each rank
     * has the temperature DoFs of its band as ghosts and its own kernel
     * result, which near the ends of its pieces need not match a
     * neighbour's. So each half is evaluated once, by one rank, from that
     * rank's links alone: a slave's half by the rank that counts the slave
     * node (ContactInterfaces::counts_node()), a master-only half by the
     * rank that counts the master node; that rank adds both the heat
     * leaving one side and the heat entering the other (owned and ghost
     * entries of the power), and the caller sends the ghost entries to
     * their owners (compress(VectorOperation::add), needs_compress()). The
     * heat content is then conserved whatever the ranks' links are.
     *
     * Stable step: the link matrix has the Gershgorin row 2 h l_s at a
     * slave and 2 h Σ_s l_s N_a,s ≤ 2 h (l_a + l_max) at a master node
     * (l_max the largest tributary length of any surface node), so
     * λ ≤ 2 h max_k (l_k + l_max) / C_k, which holds whichever nodes are in
     * contact; the caller adds it to the bulk conduction's bound.
     */
    class ContactConduction
    {
    public:
      /// Phase 1: the temperature DoFs of every contact-surface vertex this
      /// rank holds (all of them, or its ghost band; global), for
      /// temperature_dofs.add_ghost_indices(); @p contact after
      /// ContactInterfaces::collect() on the @p n_components displacement
      /// table.
      static std::vector<types::global_dof_index>
      ghost_dofs(const ContactInterfaces &contact, const unsigned int n_components);

      /**
       * Phase 2, after the ghosts are added and @p capacity (the lumped heat
       * capacity, J/K per m) has current ghost values: local indices,
       * capacity shares, the stable-step bound. @p conductance h in
       * W/(m² K); 0 switches the coupling off.
       */
      void
      reinit(const DofTables         &temperature_dofs,
             const ContactInterfaces &contact,
             const unsigned int       n_components,
             const VectorType        &capacity,
             const double             conductance);

      bool
      active() const
      {
        return conductance > 0.;
      }

      /// Whether add_power() writes ghost entries of the power, to be sent
      /// to their owners by compress(VectorOperation::add) (ghost band).
      bool
      needs_compress() const
      {
        return active() && banded;
      }

      /// Bound on the largest eigenvalue the links add to C⁻¹K (1/s).
      double
      eigenvalue_bound() const
      {
        return lambda;
      }

      /**
       * Add the heat power of the links of @p result (the last
       * ContactInterfaces::correct()) for the temperature @p T (current
       * ghost values) to the owned entries of @p power (W/m); with the ghost
       * band also to its ghost entries (zero on entry), for the caller's
       * compress(VectorOperation::add). Allocation free.
       */
      void
      add_power(const ContactResult &result,
                const VectorType    &T,
                VectorType          &power) const;

    private:
      double conductance = 0.; ///< h (W/m²/K)
      double lambda      = 0.;
      /// The contact's ghost band is in use; per kernel node, whether this
      /// rank counts it (ContactInterfaces::counts_node()).
      bool                       banded = false;
      std::vector<unsigned char> node_counted;
      /// Per kernel node: members [node_begin[k], node_begin[k+1]),
      /// tributary length (m).
      std::vector<unsigned int> node_begin;
      std::vector<double>       tributary;
      /// Per member: local temperature index, capacity share C_j / Σ C,
      /// whether this rank owns it.
      std::vector<unsigned int>  member_local;
      std::vector<double>        member_share;
      std::vector<unsigned char> member_owned;

      /// Scratch per kernel node (add_power()): 1 slave of a link, 2 a
      /// master only whose half is done; Σ N, Σ N T_slave over the links it
      /// is a master of; slave temperature; reverse power per unit Σ N.
      mutable std::vector<unsigned char> is_slave;
      mutable std::vector<double>        sum_w, sum_wT, slave_T, reverse_q;

      /// Capacity-weighted mean temperature of kernel node @p k.
      double
      node_temperature(const unsigned int k, const VectorType &T) const;
      /// Add @p q (W/m) to kernel node @p k's owned members by share.
      void
      add_to_node(const unsigned int k, const double q, VectorType &power) const;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
