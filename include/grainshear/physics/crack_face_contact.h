#ifndef grainshear_physics_crack_face_contact_h
#define grainshear_physics_crack_face_contact_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/contact.h>
#include <grainshear/physics/dof_tables.h>

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    class GrainBoundaryTies;

    /**
     * Contact of the faces of failed grain boundaries (the paper's
     * "impenetrability condition ... when there are large displacements",
     * Secs. 2.3-2.4), by the explicit kernel of contact.h; see
     * doc/cohesive.md, "Crack faces".
     *
     * <h3>Surfaces</h3>
     * Every facet of CohesiveForce has two faces, one per grain, each a
     * segment between two nodes of its own grain (grains own their
     * vertices: the two faces' nodes are distinct and stay so). Once a
     * point of a facet has failed, both faces of the facet become contact
     * segments. Per grain, its contact segments, oriented with the grain on
     * their left, are joined into chains through shared nodes: one kernel
     * surface per chain (Outward::right), open where the chain meets an
     * intact facet or the specimen's surface (with the intact facet's far
     * node as the kernel's geometry-only end neighbour, ContactSurface::
     * before/after), closed when it runs round
     * (a detached grain, or a boundary that spans the period). The kernel
     * pairs every chain of grain a with every chain of grain b for each
     * pair of grains (a, b) that share a failed facet: a face slides over
     * any segment of the other grain's failed faces, however far, but not
     * over intact facets nor over grains it shares no failed facet with.
     *
     * <h3>MPI route</h3>
     * collect() (setup, collective) all-gathers the facets (the records
     * CohesiveForce::collect() made on their side-0 owners: DoFs, reference
     * points, normal, grains). Per step, correct() all-gathers the facet
     * ids that failed since the last step (one integer reduction when none
     * did), and when the set grew rebuilds the surfaces and the kernel (a
     * rare event; it allocates), with the list of the surface nodes each
     * rank owns. Then every rank sends the current x and v of the surface
     * nodes it owns (MPI_Allgatherv, 4 doubles per node), all run the same
     * kernel on the same data, and each applies the increments to the
     * entries it holds, owned and ghost alike, so ghosts stay consistent as
     * in ContactInterfaces. No extra ghost DoFs are needed.
     *
     * <h3>Tied groups (extrinsic grain boundaries)</h3>
     * With GrainBoundaryTies, coincident nodes joined by tied points move
     * as one node (their velocities are averaged after the prediction and
     * after the correction). The kernel sees each such group as one node,
     * as ContactInterfaces does its merged nodes: mass Σ m_j, position and
     * velocity the centre of mass, its Δv (and Δs) added to every member,
     * also to members on no crack face. That is momentum exact, leaves the
     * members' relative motion untouched (the ties' averaging then has
     * nothing of the contact's to average away), and the energy terms
     * below, taken with the group's mass and velocity, are the kinetic
     * energy change Σ m_j (v_j · Δv + ½ |Δv|²) exactly. The groups follow
     * the ties' committed histories (GrainBoundaryTies::append_tie_changes(),
     * exchanged with the failures in correct()); the projection of a step
     * uses the groups of its correction. A group member shared by two
     * surfaces is never a slave of either (the kernel's rule for a node of
     * both surfaces): the tie holds it.
     *
     * <h3>Energy</h3>
     * As ContactInterfaces: work() = W = Σ m Δv · (v + Δv) over the
     * corrections and the end-of-step projections (project_velocities()),
     * loss() the energy removed, L − W with L = Σ ½ m |Δv|² + ½ Δt f^n · Δv +
     * f^n · Δs, less the last projection's ½ m |Δv|² (reversible).
     */
    class CrackFaceContact
    {
    public:
      /**
       * Setup, collective, after @p cohesive.collect(): gather every facet
       * (all ranks' records). Throws if a facet end is not a node of both
       * sides (sides refined differently). @p period L (m) of x, 0 if none.
       * @p ties: the extrinsic boundaries' ties, whose tied groups the
       * kernel sees as one node each (see "Tied groups"; must outlive this
       * object), or null.
       */
      void
      collect(const CohesiveForce &cohesive,
              const double         period,
              const MPI_Comm       comm,
              GrainBoundaryTies   *ties = nullptr);

      /**
       * After the lumped @p mass is assembled with its ghosts updated (and
       * after dofs.add_ghost_indices()): masses of the nodes, local indices,
       * no failed facet yet. @p parameters are the kernel's
       * (Physics/Contact) with friction_coefficient replaced by the grain
       * boundaries' μ.
       */
      void
      reinit(const DofTables         &dofs,
             const ContactParameters &parameters,
             const VectorType        &mass);

      /**
       * One correction (collective). @p newly_failed: ids of facets found
       * failed by this rank since its last call (any rank may report any
       * facet, duplicates allowed). On entry the owned entries of @p u,
       * @p v are the prediction u^n + Δt v^{n+½}, v^{n+½}, their ghosts
       * current, @p f the owned forces f^n; on return Δv is added to v and
       * Δt Δv + Δs to u on every local entry (owned and ghost). Returns the
       * largest penetration left (m).
       */
      double
      correct(VectorType                       &u,
              VectorType                       &v,
              const VectorType                 &f,
              const double                      dt,
              const std::vector<std::uint64_t> &newly_failed);

      /**
       * End-of-step velocity projection (ContactKernel::project_velocities,
       * as ContactInterfaces::project_velocities(); collective), after the
       * second half kick: @p u is u^(n+1), the owned entries of @p v are
       * v^(n+1); the contacts of the step lose their approaching normal
       * velocity on every local entry of @p v. Nothing with Physics/Contact/
       * Velocity projection = false.
       */
      void
      project_velocities(const VectorType &u, VectorType &v, const double dt);

      /// Work of the impulses since reinit() (J/m), the same on all ranks.
      double
      work() const
      {
        return account.work;
      }

      /// Energy the crack-face contact removed since reinit() (J/m;
      /// collective): see "Energy" above.
      double
      loss() const;

      /// The failed facets and the energy account (checkpoints).
      void
      save_state(StateRecords &records) const;
      /// What save_state() wrote: the surfaces are rebuilt from the failed
      /// facets (collective).
      void
      load_state(const StateRecords &records);

      /// Facets failed so far (global).
      unsigned int
      n_failed_facets() const
      {
        return n_failed;
      }

      /// Kernel surfaces (chains) and nodes of the current surfaces.
      unsigned int
      n_surfaces() const
      {
        return surfaces.size();
      }
      unsigned int
      n_active_nodes() const
      {
        return kernel_result.node_ids.size();
      }

      /// Steps whose sweeps left more than the tolerance, since reinit().
      unsigned int
      n_unconverged_steps() const
      {
        return account.unconverged_steps;
      }

      /// The last kernel result.
      const ContactResult &
      result() const
      {
        return kernel_result;
      }

      /// Whether the last correct() left a penetration > @p tolerance (m).
      bool
      penetration_exceeded(const double tolerance) const
      {
        return active && kernel_result.max_penetration > tolerance;
      }

      /// Where the largest penetration of the last correct() is.
      std::string
      penetration_diagnostic() const;

    private:
      /// One face of a facet: a segment of one grain, grain on its left.
      struct Face
      {
        unsigned int node[2]; ///< into the node table, in travel order
        unsigned int grain;
      };

      /// Rebuild chains, pairs, kernel and owner lists from failed_facet
      /// and the tied groups.
      void
      rebuild();

      /// Tied groups from point_tied (union-find): group_root, members,
      /// masses. Returns whether a group with a node of the current
      /// surfaces changed (the kernel must be rebuilt).
      bool
      update_groups();

      /// Current x = X + u and v of the surface nodes into position,
      /// velocity, from their owners (MPI_Allgatherv).
      void
      gather(const VectorType &u, const VectorType &v);

      MPI_Comm          comm   = MPI_COMM_SELF;
      double            period = 0.;
      ContactParameters prm;

      /// All nodes of all grain-boundary faces, by their x DoF.
      std::vector<types::global_dof_index> node_dof_x, node_dof_y;
      std::vector<Tensor<1, 2>>            node_reference;
      std::vector<double>                  node_mass;
      /// Local index of the node's x, y entry on this rank, or -1.
      std::vector<int> local_x, local_y;
      /// Whether this rank owns the node.
      std::vector<bool> owned;
      /// The next and previous node along the node's grain boundary (grain
      /// on the left), over all facets; ContactSurface::no_node if none.
      std::vector<unsigned int> next_node, previous_node;

      /// Pairs of grains that meet at a point of their boundaries (share a
      /// facet, a triple junction or a point where four grains meet): the
      /// pairs of grains whose crack faces may touch.
      std::set<std::pair<unsigned int, unsigned int>> touching_grains;

      /// Per facet (sorted by id): its id and two faces (side 0, side 1).
      std::vector<std::uint64_t>        facet_id;
      std::vector<std::array<Face, 2>>  facet_faces;
      std::vector<bool>                 failed_facet;
      unsigned int                      n_failed = 0;

      std::vector<ContactSurface> surfaces;
      std::vector<unsigned int>   surface_grain;
      ContactKernel               kernel;
      ContactResult               kernel_result;
      bool                        active = false;

      /// Per rank: the surface nodes it owns (gather order), and counts.
      std::vector<unsigned int> gather_nodes;
      std::vector<int>          gather_counts, gather_offsets;
      std::vector<double>       send_buffer, receive_buffer;
      std::vector<Tensor<1, 2>> position, velocity; ///< per node (table)

      /// Scratch of the failure exchange.
      std::vector<std::uint64_t> new_ids;

      /// Tied groups ("Tied groups" above).
      GrainBoundaryTies *ties = nullptr;
      /// Per facet, per point e and side s: its node (node table).
      std::vector<std::array<std::array<unsigned int, 2>, 2>> point_node;
      /// Per point (2 × facet index + e): tied (as last reported).
      std::vector<unsigned char> point_tied;
      /// Per node: the smallest node of its group (itself if untied);
      /// per group root: its members [member_start[r], member_start[r + 1])
      /// of member_list, and its mass (kernel_mass; node_mass untied).
      std::vector<unsigned int> group_root, member_start, member_list;
      std::vector<double>       kernel_mass;
      /// Per node: whether the current surfaces (before the merging) use it.
      std::vector<unsigned char> surface_node;
      /// x and v of the nodes as gathered (before the merging).
      std::vector<Tensor<1, 2>> node_position, node_velocity;
      /// Scratch of the tie exchange.
      std::vector<std::uint64_t> tie_codes;

      ContactAccount account;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
