#ifndef grainshear_physics_cohesive_force_h
#define grainshear_physics_cohesive_force_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <grainshear/materials/cohesive_triangular.h>
#include <grainshear/materials/facet_strength.h>
#include <grainshear/physics/dof_tables.h>
#include <grainshear/physics/state_records.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /// The labels of a facet's two grains for the strength sampler: from
    /// @p grain_label (per grain id) if given, else the ids themselves.
    inline std::array<std::uint64_t, 2>
    strength_labels(const std::array<unsigned int, 2> &grains,
                    const std::vector<std::uint64_t>  &grain_label)
    {
      if (grain_label.empty())
        return {{grains[0], grains[1]}};
      return {{grain_label.at(grains[0]), grain_label.at(grains[1])}};
    }

    /**
     * Nodal forces of the cohesive grain boundaries (doc/model.md,
     * paper Sec. 2.1, Eqs. 1-2) on the polycrystal specimen, whose grains own
     * their vertices, so that the displacement jumps across every
     * grain-boundary face (boundary id Geometry::grain_boundary_id, and the
     * faces on x = 0/L between different grains).
     *
     * <h3>Facets and who computes them</h3>
     * A facet is one grain-boundary face pair of Geometry::GrainBoundaryFacePair
     * (the overlap of an active face of side 0 with one of side 1; side 0 is
     * the side of the coarse cell first in the numbering, the coarse cell
     * index unless collect() is given one), with the same
     * partition-independent facet_id. Each facet is computed by exactly one
     * rank: the owner of its side-0 cell. Why: that rank has side 0 in its
     * cell tables, and the choice needs no communication once the pairs are
     * known.
     *
     * <h3>MPI route (collect())</h3>
     * The partner cell of an owned grain-boundary face may be on another rank
     * and be neither owned nor a ghost here (unless the caller glued the
     * grains with add_periodicity; this class does not need it). collect()
     * therefore does its own exchange: every rank lists its locally owned
     * active grain-boundary faces as records (coarse pair, side, position
     * [t0, t1] along the side-0 coarse face, the global DoF indices of the
     * face's two nodes x 2 components already resolved to periodic masters
     * with DofTables::master() by the owner, who is the only one that knows
     * the constraints); every rank gathers only which coarse pairs each
     * rank owns side-0 faces of (one number per pair), and sends its side-1
     * records to those ranks alone (Utilities::MPI::some_to_some). Each
     * rank then pairs its side-0 faces of a coarse pair with the pair's
     * side-1 faces by overlap,
     * exactly as find_grain_boundary_face_pairs() does (same coarse pair
     * numbering, same facet_id; collect() checks this against that function
     * on the pairs it can see), and returns the side-1 DoFs, which the caller
     * adds as extra ghosts (DofTables::add_ghost_indices()). Then
     * u.update_ghost_values() brings the partner displacements and
     * f.compress(VectorOperation::add) sends the partner forces to their
     * owners: nothing else is communicated per step.
     *
     * <h3>Integration and kinematics (add_forces())</h3>
     * Two-point Gauss-Lobatto (nodal) integration on each facet: the points
     * are the ends of the facet, each with weight w = l/2 (l the reference
     * length). Why: Gauss points couple the node pairs of an interface
     * element and give spurious traction oscillations when the initial
     * cohesive stiffness is large (Schellekens & de Borst 1993); nodal
     * integration makes each node pair a separate spring, consistent with the
     * lumped mass, and so the time-step limit is a two-mass spring
     * (stiffness_limit()). Both ends of a facet lie on a node of each side
     * when the two sides have the same refinement level (the polycrystal
     * mesh makes them so); else the point's displacement on the coarser side
     * is interpolated linearly along its face, u = Σ_a N_a u_a.
     *
     * Jump [[u]] = u(side 1) − u(side 0) at each point. Frame: the current
     * normal of the facet's mid-surface, x_mid(e) = X_e + ½ (u_0(e) + u_1(e))
     * at the two points e = 0, 1: t̂ = (x_mid(1) − x_mid(0))/|...| oriented
     * like the reference segment, n = ±(t̂_y, −t̂_x) with the sign of the
     * reference normal (side 0 to side 1), t = (−n_y, n_x). Why: a jump
     * measured in the reference frame would read a rigid rotation of a
     * boundary as slip and opening; the mid-surface frame is objective and
     * the same from both sides. u_n = [[u]]·n, u_t = [[u]]·t go to
     * CohesiveTriangular::update(); its tractions are per reference length
     * (total Lagrangian): the force on the side-1 nodes is
     *   f_a −= (T_n n + T_t t) w N_a,  on the side-0 nodes f_a += the same,
     * so Σ f = 0 exactly. The variation of the frame with u is neglected in
     * the force (the usual choice, Ortiz & Pandolfi 1999): the forces are
     * exact for translations and for the jump at a fixed frame.
     *
     * <h3>Tables</h3>
     * reinit() builds flat arrays per facet (8 local indices, the shape
     * values N_a at the 2 points on both sides, reference points, weight,
     * the per-facet law constants) and the point histories as an old/new
     * pair: no FEValues, no iterators, no allocation in add_forces().
     */
    class CohesiveForce
    {
    public:
      /**
       * Phase 1, collective: find every facet with a locally owned side 0 on
       * the triangulation of @p dofs (a p::d::Triangulation<2> made from a
       * Geometry::PolycrystalMesh, uniformly or locally refined;
       * @p grain_of_coarse_cell is PolycrystalMesh::grain_of_cell), and
       * return the global DoF indices (periodic masters) of their side-1
       * nodes; the caller must pass them (with any other extras) to
       * dofs.add_ghost_indices() before reinit(). @p dofs must be reinit()ed
       * and have 2 components. Call again after every mesh change.
       *
       * On a whole stack (anvils too), @p grain_of_coarse_cell must cover
       * every coarse cell, and the cells of one anvil must share one id
       * different from every grain's: like find_grain_boundary_face_pairs(),
       * collect() treats every x = 0/L face pair between different ids as a
       * grain boundary. Needs isotropic refinement (quads: the boundary face
       * f of a child lies in face f of its parent) and the boundary ids of
       * the polycrystal mesh (grain_boundary_id, BoundaryId::left/right).
       * @p numbering: the order of the coarse cells that numbers the facets
       * (Geometry::match_coarse_grain_boundary_faces(); a stack's
       * StackMesh::coarse_cell_numbering), empty for the coarse cell index.
       */
      std::vector<types::global_dof_index>
      collect(const DofTables                 &dofs,
              const std::vector<unsigned int> &grain_of_coarse_cell,
              const std::vector<unsigned int> &numbering = {});

      /**
       * Phase 2: after dofs.add_ghost_indices() (the local numbering it
       * makes is what the tables store): local indices, per-facet strength
       * from FacetStrengthSampler::sample(facet_id, labels) (partition
       * independent; @p grain_label: per grain id a label that does not
       * depend on the mesh, Geometry::StackMesh::grain_label, for Strength
       * field = grain boundary; empty: the grain ids),
       * law constants, virgin histories. @p dofs must stay alive (used by
       * stiffness_limit() and write_crack_pattern()).
       */
      void
      reinit(const DofTables                                  &dofs,
             const Materials::CohesiveTriangular::Parameters  &law,
             const Materials::FacetStrengthSampler::Parameters &strength,
             const std::vector<std::uint64_t> &grain_label = {});

      /// The same with any grain-boundary law @p law; add_forces() needs an
      /// intrinsic one (an extrinsic law is GrainBoundaryTies' to carry,
      /// the facets and their constants are then still read from here).
      void
      reinit(const DofTables                                   &dofs,
             std::shared_ptr<const Materials::CohesiveLaw>      law,
             const Materials::FacetStrengthSampler::Parameters &strength,
             const std::vector<std::uint64_t>                  &grain_label = {});

      /// Sums over the facets this rank computes (local; the caller reduces).
      struct Sums
      {
        /// Σ ψ w: recoverable energy of the springs (J/m).
        double stored_energy = 0;
        /// Σ D w: cohesive energy dissipated so far, cumulative (J/m).
        double dissipated_energy = 0;
        /// Σ friction work w on failed facets, cumulative (J/m).
        double friction_work = 0;
        /// Σ w of the points softening / failed (m): a facet with one point
        /// failed counts half its length as failed.
        double softening_length = 0;
        double failed_length    = 0;
        /// Facets by their most advanced point: softening / failed.
        unsigned int n_softening = 0;
        unsigned int n_failed    = 0;
      };

      /**
       * Add the cohesive nodal forces for displacement @p u (ghosted, local
       * storage, ghosts including the extras of collect(): initialize every
       * vector from @p dofs after add_ghost_indices()) into @p f (local
       * storage, ghosts included; the caller compresses with
       * VectorOperation::add). Trial histories from the old state are written
       * into the new one; commit_state() accepts them. Allocation free.
       */
      Sums
      add_forces(const VectorType &u, VectorType &f);

      /// New -> old after an accepted step (swap).
      void
      commit_state()
      {
        state_old.swap(state_new);
      }

      /// With @p free, failed points carry no force (no compressive
      /// penalty, no friction, nothing stored): the crack-face contact
      /// (CrackFaceContact) acts on their faces instead. Default: the
      /// law's failed branch (doc/cohesive.md, "Crack faces").
      void
      set_failed_points_free(const bool free)
      {
        failed_points_free = free;
      }

      /// The committed point histories (and which failures were reported)
      /// of the facets computed here, keyed by point, and rank 0's list of
      /// crack-pattern files (checkpoints).
      void
      save_state(StateRecords &records) const;
      /// What save_state() wrote, for the facets this rank computes now.
      void
      load_state(const StateRecords &records);

      /**
       * Start the facets in @p facet_ids (sorted; any rank's) as failed:
       * λ_d = 1 and no dissipation booked (they cracked before the run, in
       * the cooling pre-step, solver/residual_stress.h), the friction slip
       * at their current slip for @p u (ghosted), so the failed faces start
       * without shear. Their failure is reported to the crack-face contact
       * as a new one.
       */
      void
      mark_failed(const std::vector<std::uint64_t> &facet_ids,
                  const VectorType                 &u);

      /// Append to @p ids the facet id of every point whose committed
      /// history has failed since the last call (CrackFaceContact).
      void
      append_new_failures(std::vector<std::uint64_t> &ids);

      /// Append to @p ids the facet id of every point whose committed
      /// history has failed (reported or not): the whole crack state, for
      /// the couplings rebuilt after a mesh change or a restart.
      void
      append_failed(std::vector<std::uint64_t> &ids) const;

      /// The cohesive contribution to the stable time step.
      struct StiffnessLimit
      {
        /// Bound on the largest ω² (1/s²) of M⁻¹ K_coh, global.
        double omega_squared = 0;
        /// Reference position of the node where it occurs (m).
        Point<2> where;
        /// max k_n h/E over all facets (dimensionless).
        double stiffness_ratio = 0;
        /// max k_n over all facets (Pa/m).
        double normal_stiffness = 0;
      };

      /**
       * Largest angular frequency squared the cohesive springs add, given
       * the lumped mass @p mass (ghosted, local storage, one value per DoF)
       * for the stable step Δt ≤ 2/ω. Each Lobatto point is a spring of
       * stiffness K = max(k_n, k_t) w (the law's initial, largest tangent
       * stiffness, CohesiveTriangular::initial_stiffness()) between the
       * point of side 0 and side 1, i.e. K g gᵀ with g = (−N_a of side 0,
       * +N_a of side 1). Bound: Gershgorin on M^{-1/2} K_coh M^{-1/2},
       *   ω² ≤ max_i Σ_points K w |g_i|/√m_i Σ_j |g_j|/√m_j,
       * summed over all facets touching node i (on all ranks: assembled and
       * compressed). Why: rigorous, also at triple junctions and hanging
       * nodes; for matching nodes of equal mass m on both sides it is exactly
       * the two-mass value K_node (1/m_0 + 1/m_1) = 2 K_node/m, K_node being
       * the sum of the springs at the node (l/2 from each adjacent facet).
       * The ratio k_n h/E uses @p element_size h and @p youngs_modulus E.
       * Collective; allocates (call after mesh changes only).
       */
      StiffnessLimit
      stiffness_limit(const VectorType &mass,
                      const double      element_size,
                      const double      youngs_modulus) const;

      /**
       * Crack pattern: rank 0 writes @p directory/cohesive-NNNNN.vtu, one
       * line element per facet (all ranks' facets gathered, ordered by
       * facet_id, so that 1 and 2 ranks write the same file), in the
       * reference configuration with the point vector "displacement" (the
       * mid-surface ½ (u_0 + u_1), for Warp By Vector); point data per
       * Lobatto point: damage D/G_IC, lambda_d, opening u_n (m), slip u_t (m);
       * cell data: damage (max of the 2 points), lambda_max (max), opening
       * and slip (mean), status (most advanced point: 0 intact, 1 softening,
       * 2 failed), grain0, grain1, facet_id. Histories are the committed
       * (old) ones: call after commit_state(). Also rewrites
       * @p directory/cohesive.pvd listing every file written so far with its
       * @p time (s). Collective.
       */
      /// A point history kept outside this class (extrinsic ties).
      struct PointStatus
      {
        std::uint64_t facet_id;
        unsigned int  point;      ///< 0, 1
        double        damage;     ///< D/G_IC
        double        lambda_max; ///< λ_d
        unsigned int  status;     ///< 0 intact, 1 softening, 2 failed
      };

      /// As above; the damage, lambda_d and status of the points in
      /// @p points (this rank's part, any rank may hold any point) replace
      /// this class's own histories.
      void
      write_crack_pattern(const std::string              &directory,
                          const unsigned int              output_number,
                          const double                    time,
                          const VectorType               &u,
                          const std::vector<PointStatus> *points = nullptr) const;

      /// Number of facets, global (each counted once).
      unsigned int
      n_facets() const
      {
        return n_global_facets;
      }

      /// Sum of the facets' reference lengths, global (m).
      double
      total_length() const
      {
        return global_length;
      }

      /// Facets computed by this rank.
      unsigned int
      n_local_facets() const
      {
        return facets.size();
      }

      /// Facet ids computed by this rank, ascending.
      std::vector<std::uint64_t>
      local_facet_ids() const;

      /// The law (valid after reinit()).
      const Materials::CohesiveLaw &
      law() const
      {
        return *cohesive_law;
      }

      /// One facet as collect() finds it (global DoF indices).
      struct FacetRecord
      {
        std::uint64_t facet_id;
        /// [side][node a][component]; node a = 0 at the face end with the
        /// smaller position along the side-0 coarse face.
        std::array<std::array<std::array<types::global_dof_index, 2>, 2>, 2>
          dofs;
        /// N_a of side s at point e: [e][s][a].
        std::array<std::array<std::array<double, 2>, 2>, 2> shape;
        /// Reference points (side 0; side 1's are these + shift) (m).
        std::array<Point<2>, 2> point;
        /// Reference normal, side 0 to side 1.
        Tensor<1, 2> normal;
        double       length;
        std::array<unsigned int, 2> grain;
      };

      /// The facets computed by this rank, by facet_id (after collect()).
      const std::vector<FacetRecord> &
      facet_records() const
      {
        return facets;
      }

      /// The law constants (T_max, δ_n, λ_cr) of the facets computed here,
      /// in the order of facet_records() (after reinit()).
      const std::vector<Materials::CohesiveLaw::Facet> &
      facet_laws() const
      {
        return facet_law;
      }

    private:
      std::vector<FacetRecord> facets; ///< computed here, by facet_id

      const DofTables                                  *dof_tables = nullptr;
      std::shared_ptr<const Materials::CohesiveLaw> cohesive_law;
      std::vector<Materials::CohesiveLaw::Facet>    facet_law;
      /// 8 local indices per facet: [side][node][component].
      std::vector<unsigned int> indices;
      /// Per facet: [e][s][a] shape values, 8 doubles.
      std::vector<double> shape;
      /// Per facet: X_0, X_1 (4 doubles), reference normal (2), weight.
      std::vector<double> geometry;
      /// Per point (2 per facet): the law's history, n_state doubles each.
      unsigned int        n_state = 0;
      std::vector<double> state_old, state_new;
      unsigned int
      n_points() const
      {
        return 2 * facets.size();
      }

      bool                       failed_points_free = false;
      std::vector<unsigned char> reported; ///< per point: failure reported

      unsigned int n_global_facets = 0;
      double       global_length   = 0;

      /// Files written by write_crack_pattern(), with their times.
      mutable std::vector<std::pair<double, std::string>> pvd_entries;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
