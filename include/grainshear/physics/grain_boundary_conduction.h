#ifndef grainshear_physics_grain_boundary_conduction_h
#define grainshear_physics_grain_boundary_conduction_h

#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/dof_tables.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Heat conduction across the intact grain boundaries of the polycrystal
     * (doc/model.md, "Heat across interfaces"). The points are
     * CohesiveForce's: the two ends of every facet, each joining side 0 to
     * side 1 with the Lobatto weight w = l/2. A facet conducts until it
     * fails (a point of it reaches damage 1: intrinsic λ_max ≥ 1, extrinsic
     * mode failed); from then on neither of its points does. A node at a
     * crack tip therefore still conducts through the intact facet ahead.
     *
     * <h3>Perfect conductance (the default)</h3>
     * Temperature is continuous across an intact boundary: after every
     * conduction step each group of coincident nodes joined by intact
     * points (a node pair on a boundary, three or more nodes at a triple
     * junction) gets its capacity-weighted mean temperature,
     *   T_i ← Σ_j C_j T_j / Σ_j C_j,
     * which leaves the heat content Σ C T of the group unchanged (to
     * round-off) and adds nothing to the stable step: the group conducts as
     * one node of capacity Σ C_j, as a conforming mesh would. Points whose
     * two ends are not nodes of both sides (sides refined differently; the
     * polycrystal mesh never makes them) are not coupled and are counted.
     * MPI as GrainBoundaryTies: collect() all-gathers the points (setup
     * only), finds the clusters (connected sets of nodes joined by points)
     * and homes each at the owner of its smallest DoF, which reads its
     * members as extra ghosts and writes T_g − T_i into a correction vector
     * that compress(add) brings to the owners.
     *
     * <h3>Finite conductance h</h3>
     * A flux q = h (T_1 − T_0) per unit reference length at each intact
     * point, T_s = Σ_a N_a T_a on side s, explicit with the bulk
     * conduction: w h N_a q into the side-0 nodes, out of the side-1 nodes
     * (conservative, since Σ N_a = 1 on each side). Computed by the rank
     * that computes the facet (side-1 DoFs as extra ghosts, compress(add)).
     * Its stable-step bound is the Gershgorin row sum
     * max_i Σ_points 2 h w |N_i| / C_i (2 h w / C_i summed over the points
     * at a node for coincident nodes), added to the bulk conduction's.
     *
     * Failures reach every rank through mark_failed() (an all-gather only
     * in the steps where a facet failed). State: only which facets have
     * failed, which the cohesive histories hold, so after a mesh change or
     * a restart mark_failed() with all failed facets restores it.
     */
    class GrainBoundaryConduction
    {
    public:
      /// @p conductance < 0: perfect.
      static constexpr double perfect = -1.;

      /**
       * Phase 1, collective, after @p cohesive.collect() on the
       * @p n_components displacement table: the points, mapped to
       * @p temperature_dofs (reinit()ed, same triangulation: scalar_dof()),
       * and the temperature DoFs (global) this rank must have as ghosts.
       * @p conductance h (W/(m² K)) or perfect; 0: no conduction.
       */
      std::vector<types::global_dof_index>
      collect(const CohesiveForce &cohesive,
              const unsigned int   n_components,
              const DofTables     &temperature_dofs,
              const double         conductance);

      /// Phase 2, after the ghosts are added and @p capacity (lumped heat
      /// capacity, J/K per m) has current ghost values. Every facet intact.
      /// Collective (the stable-step bound).
      void
      reinit(const DofTables &temperature_dofs, const VectorType &capacity);

      bool
      is_perfect() const
      {
        return conductance < 0.;
      }

      bool
      active() const
      {
        return conductance != 0.;
      }

      /// Collective: stop the conduction of the facets @p facet_ids (this
      /// rank's list, any rank may hold any facet; repeats are harmless).
      void
      mark_failed(const std::vector<std::uint64_t> &facet_ids);

      /// Finite h: add the points' heat power for @p T (current ghosts) to
      /// the local entries of @p power (owned and ghost; the caller
      /// compresses with VectorOperation::add). Allocation free.
      void
      add_power(const VectorType &T, VectorType &power) const;

      /// Perfect: the groups' capacity-weighted mean into @p T (current
      /// ghosts on entry and on return). Collective. Allocation free.
      void
      equalize(VectorType &T);

      /// Finite h: bound on the largest eigenvalue the points add to C⁻¹K
      /// (1/s, global); 0 if perfect.
      double
      eigenvalue_bound() const
      {
        return lambda;
      }

      /// Global figures for the start-up report.
      struct Statistics
      {
        unsigned int n_points     = 0; ///< coupled points
        unsigned int n_clusters   = 0; ///< perfect: node clusters
        unsigned int n_uncoupled  = 0; ///< perfect: non-coincident points
        unsigned int n_failed     = 0; ///< facets marked failed
      };
      Statistics
      statistics() const;

    private:
      double   conductance = 0.;
      double   lambda      = 0.;
      MPI_Comm comm        = MPI_COMM_SELF;

      /// Finite h: the points of the facets computed here.
      struct Point
      {
        std::uint64_t                          facet_id;
        std::array<types::global_dof_index, 4> dofs;  ///< [s][a], global
        std::array<unsigned int, 4>            local; ///< [s][a]
        std::array<double, 4>                  shape; ///< [s][a]
        double                                 weight; ///< l/2 (m)
        bool                                   intact = true;
      };
      std::vector<Point> points;

      /// Perfect: the clusters homed here, members
      /// [cluster_begin[c], cluster_begin[c+1]) and links
      /// [link_begin[c], link_begin[c+1]).
      struct Link
      {
        std::uint64_t facet_id;
        unsigned int  member[2]; ///< indices into the member arrays
        bool          intact = true;
      };
      std::vector<unsigned int>            cluster_begin, link_begin;
      std::vector<types::global_dof_index> member_dof;
      std::vector<unsigned int>            member_local;
      /// The DoFs this rank owns in any cluster (global; local after
      /// reinit()): the only entries a correction can reach.
      std::vector<types::global_dof_index> owned_member_dof;
      std::vector<unsigned int>            owned_member_local;
      std::vector<double>                  member_capacity;
      std::vector<Link>                    links;
      /// Scratch per member: group label, Σ C T and Σ C of its group.
      std::vector<unsigned int> label;
      std::vector<double>       group_heat, group_capacity;
      VectorType                correction;

      /// (facet_id, index into points or links), sorted, for mark_failed().
      std::vector<std::pair<std::uint64_t, unsigned int>> by_facet;
      unsigned int n_uncoupled_local = 0, n_clusters_global = 0;
      std::vector<std::uint64_t> failed_facets; ///< marked here, sorted
    };
  } // namespace Physics
} // namespace GrainShear

#endif
