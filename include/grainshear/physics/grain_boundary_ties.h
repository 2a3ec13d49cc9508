#ifndef grainshear_physics_grain_boundary_ties_h
#define grainshear_physics_grain_boundary_ties_h

#include <grainshear/materials/cohesive_extrinsic.h>
#include <grainshear/materials/cohesive_triangular.h>
#include <grainshear/materials/facet_strength.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/dof_tables.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Extrinsic grain boundaries (Materials::CohesiveExtrinsic): coincident
     * grain-boundary nodes are tied until their facets release, so no spring
     * enters the time step.
     *
     * <h3>Points, clusters, groups</h3>
     * The points are CohesiveForce's: the two ends of every facet, each
     * joining one node of side 0 to one node of side 1 (both sides at the same
     * refinement, so the nodes coincide; anything else is refused). A cluster
     * is a connected set of nodes joined by points: a node pair on a boundary
     * (joined by the end points of the two facets meeting there), three or
     * more nodes at a triple junction. A group is a connected set of nodes
     * joined by tied points; it moves as one rigid node.
     *
     * <h3>What stays tied (choice made here)</h3>
     * A node stays in its group as long as one tied point joins it to the
     * rest: on a boundary, the pair under a crack tip stays tied while the
     * facet ahead is intact, so a released facet opens from the end where
     * its neighbour has released too, and an isolated released facet stays
     * shut until a neighbour releases (its point law still acts, inside the
     * group, with zero jump). At a triple junction a node leaves only when
     * all its points are released. Why: a node cannot be half tied; the crack
     * then runs facet by facet along the nodes, as in node-based extrinsic
     * codes.
     *
     * <h3>Momentum-exact ties (tie_velocities())</h3>
     * After each velocity update the velocities of every group are replaced
     * by their mass-weighted mean, per component:
     *   v_i ← v_g = Σ m_j v_j / Σ m_j,
     * which leaves Σ m v unchanged (to round-off), also with contact
     * corrections and boundary damping on group nodes. After the prediction
     * the displacements follow, u_i += Δt (v_g − v_i). After the final
     * update, v_i = v_g is the velocity the tie force
     *   F_i = m_i (v_g − v_i) / (½ Δt) = m_i a_g − f_i (undamped)
     * produces: the force that holds the group together.
     *
     * <h3>Release (add_forces())</h3>
     * The tie forces of a group split among its tied points as springs of
     * one stiffness per unit length would carry them (the minimum of
     * Σ |force|²/w under equilibrium): with L the Laplacian of the group's
     * graph weighted by the points' weights w (Lobatto weights l/2) and
     * L φ = F (one node grounded; Σ F = 0), the point from node X (side 0)
     * to node Y (side 1) carries the traction T = φ_X − φ_Y. For a node pair
     * that is F_X/W, W the tied tributary length; at a triple junction it
     * resolves the cycle as the intrinsic springs of a fixed initial
     * stiffness would. Projected on the facet's current frame (T_n = T·n,
     * T_t = T·t) it decides the release (CohesiveExtrinsic::release()), with
     * the tie forces of the previous step (one step of lag: the traction
     * overshoots T_max by its rate times Δt); from then on the point's
     * traction is the point law's, starting at the tie traction's direction
     * with magnitude T_max.
     *
     * <h3>Penalty stiffness</h3>
     * Released points resist interpenetration (and failed ones stick in
     * friction) with a penalty k_p per point, the largest the step allows:
     * with the Gershgorin rows of M^{-1/2} K_p M^{-1/2} per unit stiffness,
     * R_i = Σ_points at i w (1/√m_i)(1/√m_X + 1/√m_Y), k_p = 1/(Δt² max
     * R), so the springs' frequencies stay below 1/Δt, half the explicit
     * limit 2/Δt; with the bulk's own ω Δt ≤ 1.43 at safety factor 0.5
     * (stable to about 0.7), the sum stays below 2. So the time step is the
     * bulk one.
     *
     * <h3>MPI</h3>
     * collect() all-gathers the facets (setup only, like
     * CohesiveForce::collect()), finds the clusters, and gives each cluster
     * a home rank, the owner of its smallest x DoF, which reads every DoF of
     * its clusters' facets as extra ghosts and computes their points and
     * ties. Per projection: v.update_ghost_values(), the home writes
     * v_g − v_i into a correction vector, compress(add) brings it to the
     * owners. Each DoF is in one cluster, so it gets exactly one correction.
     */
    class GrainBoundaryTies
    {
    public:
      /**
       * Phase 1, collective, after @p cohesive.collect(): clusters, homes,
       * and the extra ghost DoFs (global, periodic masters) this rank needs;
       * add them with the others to dofs.add_ghost_indices(). Throws if a
       * facet does not join coincident nodes (sides refined differently).
       */
      std::vector<types::global_dof_index>
      collect(const DofTables &dofs, const CohesiveForce &cohesive);

      /**
       * Phase 2, after add_ghost_indices(): local tables, per-facet law
       * constants (FacetStrengthSampler::sample(facet_id), as CohesiveForce),
       * every point tied, the penalty stiffnesses for @p mass (the lumped
       * mass, ghosted, one value per DoF) and the time step @p time_step (s).
       * @p dofs must stay alive.
       */
      void
      reinit(const DofTables                                   &dofs,
             const Materials::CohesiveTriangular::Parameters   &law,
             const Materials::FacetStrengthSampler::Parameters &strength,
             const VectorType                                  &mass,
             const double                                       time_step,
             const std::vector<std::uint64_t> &grain_label = {});

      /// The same with any extrinsic grain-boundary law @p law.
      void
      reinit(const DofTables                                   &dofs,
             std::shared_ptr<const Materials::CohesiveLaw>      law,
             const Materials::FacetStrengthSampler::Parameters &strength,
             const VectorType                                  &mass,
             const double                                       time_step,
             const std::vector<std::uint64_t> &grain_label = {});

      /**
       * The absorbing boundaries' lumped damping c_i (one value per DoF,
       * AbsorbingBoundary::damping; owned values, ghosts are filled here).
       * The step's second half kick is implicit in the damping,
       * (m_i + ½ Δt c_i) v_i^{n+1} = m_i v_i^{n+½} + ½ Δt (f_i + c_i v∞), so a
       * tied group's velocity after it is the mean weighted by m_i + ½ Δt c_i;
       * the mass-weighted mean is that only where c_i / m_i is the same for
       * all members, which is not so for a group on an absorbing boundary
       * (its members' boundary lengths and areas differ). Without this call
       * every c_i is 0.
       */
      void
      set_damping(const VectorType &damping);

      /// Where in the step tie_velocities() is called.
      enum class Stage
      {
        initial,          ///< initial velocities: no tie forces recorded
        after_prediction, ///< v^{n+½}; u^{n+1} follows
        after_correction  ///< v^{n+1}; records the tie forces
      };

      /**
       * Give every tied group its mass-weighted mean velocity (collective;
       * updates v's ghosts); at Stage::after_correction the weights are
       * m_i + ½ Δt c_i (set_damping()). @p u: shifted by Δt (v_g − v_i) at
       * Stage::after_prediction (may be null otherwise). @p dt the step.
       */
      void
      tie_velocities(VectorType &v, VectorType *u, const double dt, const Stage stage);

      /**
       * Release the tied points whose tie traction (of the last
       * Stage::after_correction) reaches their strength, evaluate the point
       * law of the released ones for the displacement @p u (ghosted) and add
       * their forces into @p f (local storage, ghosts included; the caller
       * compresses with VectorOperation::add), as CohesiveForce::add_forces().
       * Trial histories; commit_state() accepts them. Allocation free.
       * Sums::n_softening/n_failed count a facet by its first point.
       */
      CohesiveForce::Sums
      add_forces(const VectorType &u, VectorType &f);

      /// New -> old after an accepted step.
      void
      commit_state()
      {
        state_old.swap(state_new);
        tied_old.swap(tied_new);
      }

      /// As CohesiveForce::set_failed_points_free().
      void
      set_failed_points_free(const bool free)
      {
        failed_points_free = free;
      }

      /// The committed point histories, reported failures and the last tie
      /// forces of the points homed here, keyed by point (checkpoints).
      void
      save_state(StateRecords &records) const;
      /// What save_state() wrote, for the points homed here now.
      void
      load_state(const StateRecords &records);

      /// As CohesiveForce::mark_failed(): the points homed here of the
      /// facets in @p facet_ids (sorted) start failed, untied.
      void
      mark_failed(const std::vector<std::uint64_t> &facet_ids);

      /// As CohesiveForce::append_new_failures(), for the points homed here.
      void
      append_new_failures(std::vector<std::uint64_t> &ids);

      /// As CohesiveForce::append_failed(), for the points homed here.
      void
      append_failed(std::vector<std::uint64_t> &ids) const;

      /**
       * The points homed here whose tied state (committed history:
       * mode tied or not) changed since the last call, as codes
       * 4 facet_id + 2 e + tied (e the point's end, tied 1 if it is tied
       * now). After reinit() and after load_state() every point counts as
       * reported tied, so the first call lists every point that is not.
       * CrackFaceContact follows the tied groups with it (a tied group is
       * one node for the contact kernel).
       */
      void
      append_tie_changes(std::vector<std::uint64_t> &codes);

      /// Global figures for the start-up report (collective).
      struct Statistics
      {
        unsigned int n_clusters       = 0;
        unsigned int n_points         = 0;
        unsigned int max_cluster_size = 0; ///< nodes
        double       min_penalty      = 0; ///< k_p (Pa/m)
        double       max_penalty      = 0;
      };
      Statistics
      statistics() const;

      /// The committed histories of the points computed here, for
      /// CohesiveForce::write_crack_pattern().
      std::vector<CohesiveForce::PointStatus>
      point_statuses() const;

    private:
      /// A facet as the home needs it (global DoFs until reinit()).
      struct HomeFacet
      {
        std::uint64_t                        facet_id;
        std::array<types::global_dof_index, 8> dofs;  ///< [s][a][c]
        std::array<double, 8>                  shape; ///< [e][s][a]
        std::array<double, 7>                  geometry; ///< X0, X1, n, w
        std::array<unsigned int, 2>            grain;    ///< of side 0, 1
      };
      struct Point
      {
        unsigned int facet;   ///< index into facets
        unsigned int e;       ///< 0, 1: which end
        unsigned int cluster; ///< index into cluster_offsets
        unsigned int node[2]; ///< member index of the side-0, side-1 node
        double       weight;  ///< l/2 (m)
        double       penalty; ///< k_p (Pa/m)
      };
      struct Member
      {
        types::global_dof_index dof[2]; ///< global (x, y), from collect()
        unsigned int            local[2];
        double                  mass[2];
        double damping[2];   ///< c_i of an absorbing boundary (kg/(m s)), or 0
        double tie_force[2]; ///< last after_correction (N/m)
      };

      const DofTables                              *dof_tables = nullptr;
      std::shared_ptr<const Materials::CohesiveLaw> cohesive_law;

      std::vector<HomeFacet>                       facets;
      std::vector<unsigned int>                    facet_indices; ///< 8 local per facet
      std::vector<Materials::CohesiveLaw::Facet>   facet_law;
      std::vector<Point>                           points;
      /// Per point: the law's history, n_state doubles each, and whether it
      /// is tied (the law's tied(), kept at hand for the group labels).
      unsigned int               n_state = 0;
      std::vector<double>        state_old, state_new;
      std::vector<unsigned char> tied_old, tied_new;
      /// Copy point @p q's old history (and tied flag) into its new one.
      void
      keep_state(const unsigned int q);
      /// Clusters homed here: members [cluster_offsets[c], cluster_offsets[c+1]).
      std::vector<unsigned int> cluster_offsets;
      std::vector<Member>       members;
      /// Points of each cluster: [point_offsets[c], point_offsets[c+1]).
      std::vector<unsigned int> point_offsets;
      std::vector<unsigned int> cluster_points;
      /// Owned DoFs that belong to any cluster (global until reinit()).
      std::vector<types::global_dof_index> owned_member_dofs;
      std::vector<unsigned int>            owned_member_local;
      /// Scratch: group label per member.
      std::vector<unsigned int> label;
      /// Clusters where a point was tied again this step (add_forces()).
      std::vector<unsigned char> retied;
      /// v_g − v_i, written by homes, added by owners.
      VectorType correction;
      /// Relative kinetic energy lost when unloading points were tied again
      /// (J/m, local, cumulative).
      double retie_dissipation = 0;
      bool                       failed_points_free = false;
      std::vector<unsigned char> reported; ///< per point: failure reported
      /// Per point: the tied state last given by append_tie_changes().
      std::vector<unsigned char> reported_tied;
      unsigned int n_global_clusters = 0, n_global_points = 0,
                   global_max_cluster = 0;

      /// Group labels of cluster @p c from the tied points of state_old
      /// (each group labelled by one of its members, whose label is itself).
      void
      label_groups(const unsigned int c);

      /// The tie traction of every tied point of cluster @p c (after
      /// label_groups()): potential[X] − potential[Y].
      void
      distribute_tie_forces(const unsigned int c);

      /// Scratch of distribute_tie_forces(): per member (x, y) potential and
      /// position in its group; per group (at most the largest cluster)
      /// nodes, Laplacian, its elimination copy and right-hand side.
      std::vector<double>       potential;
      std::vector<unsigned int> group_position, group_nodes;
      std::vector<double>       laplacian, work, rhs;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
