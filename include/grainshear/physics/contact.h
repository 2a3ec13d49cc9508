#ifndef grainshear_physics_contact_h
#define grainshear_physics_contact_h

#include <deal.II/base/array_view.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>

#include <grainshear/physics/state_records.h>

#include <cstdint>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * The energy account of a contact (ContactInterfaces, CrackFaceContact;
     * doc/contact_kernel.md, "Energy"), accumulated since reinit().
     */
    struct ContactAccount
    {
      /// Work of the impulses, all of it and the last step's (J/m; the same
      /// on every rank).
      double work = 0., step_work = 0.;
      /// Energy removed: the part every rank sums alike, and the part of
      /// the DoFs this rank owns (J/m).
      double loss = 0., owned_loss = 0.;
      /// ½ m |Δv|² of the last velocity projection (same on every rank).
      double last_projection_loss = 0.;
      /// Steps whose sweeps left more than the tolerance.
      unsigned int unconverged_steps = 0;

      /// For checkpoints: the owned part as a sum, the rest as values.
      void
      save(StateRecords &records) const;
      void
      load(const StateRecords &records);
    };

    /**
     * Parameters of the contact kernel, subsection "Physics/Contact".
     */
    struct ContactParameters
    {
      /// Coulomb μ; the paper's choice is 0 (Sec. 3.1): friction emerges
      /// from roughness and plasticity.
      double friction_coefficient = 0.;
      /// Two passes per sweep, each surface of a pair slave once (Sec. 2.4);
      /// false: only the first surface of a pair is slave.
      bool symmetric = true;
      /// Sweeps (each one pass or two) at most per step; sweeps are repeated
      /// while a node still penetrates by more than the tolerance.
      unsigned int max_sweeps = 4;
      /// Penetration left that ends the sweeps, relative to the shortest
      /// segment of the surfaces (not a physical parameter).
      double penetration_tolerance = 1e-6;
      /// Capture depth: how far behind a master segment, relative to its
      /// length, a node still counts as penetrating it; deeper nodes are
      /// taken to belong to another part of the surface (not a physical
      /// parameter; must exceed the largest penetration in one step).
      double capture_depth = 0.5;
      /// Penetration left after the correction, relative to the element
      /// size at the surfaces, at which the solver stops the run.
      double penetration_stop = 0.1;
      /// Record every contact of every pass (start-of-step gap, depth,
      /// impulses, their work) in ContactResult::log; a debugging aid, off
      /// by default (it allocates while the run goes).
      bool debug_log = false;
      /// After the second half kick, remove the approaching normal velocity
      /// of the contacts that pushed in the step (RATTLE); false: the
      /// pressed nodes keep the normal velocity ½Δt f/m of the half kick.
      bool velocity_projection = true;
      /// Remove depth already there at the step's start by a position-only
      /// shift (true), or keep it and only stop it from growing (false: the
      /// impulse closes the gap down to min(g0, 0)). Not a parameter of the
      /// file: the crack faces use false (a shift of a node held by a stiff
      /// intact cohesive point stores ½ k Δs², energy the linear f·Δs
      /// account misses; doc/cohesive.md, "Crack faces").
      bool position_correction = true;

      /// Declare the entries in "Physics/Contact", bound to the members.
      void
      declare(dealii::ParameterHandler &prm);
    };

    /**
     * One contact surface: an ordered polyline of nodes. The nodes are ids
     * into the caller's arrays (positions, velocities, masses). The body lies
     * on one side of the polyline; @p outward says on which side of the
     * direction of travel (node k to node k + 1) its outward normal points:
     * a target top surface listed with increasing x has its outward normal
     * to the left (+y), a specimen bottom surface listed with increasing x
     * to the right (−y).
     *
     * A surface of a single node has no segments: it is only ever slave
     * (a point body); its normal and tangential forces are reported as 0.
     *
     * periodic = true closes the polyline across the periodic boundary: the
     * last node joins the first one, one period L further in x (the last
     * segment spans x = L ≡ 0). A periodic mesh has one node for x = 0 and
     * x = L: list it once.
     *
     * closed = true closes the polyline on itself: the last node joins the
     * first one with no shift (a loop, e.g. the whole boundary of a grain;
     * at least three nodes). Differences of positions are always taken to
     * the nearest periodic image, so a loop may straddle x = 0/L.
     *
     * before, after (open surfaces only): the nodes where the body's
     * boundary continues beyond the first and the last node, for geometry
     * only: the segments to them carry no contact (never masters, their
     * far nodes never slaves), but decide, as a neighbour segment does,
     * whether a node near an end vertex is in front of a convex corner and
     * so outside (e.g. intact grain-boundary facets next to failed ones,
     * Physics::CrackFaceContact). The end node next to such a neighbour is
     * a master node but never a slave: what the neighbour stands for holds
     * it (a crack tip's node, tied to its partner by the intact facet's
     * cohesive point). no_node: the polyline just ends.
     */
    struct ContactSurface
    {
      enum class Outward
      {
        left,
        right
      };

      static constexpr unsigned int no_node = static_cast<unsigned int>(-1);

      std::vector<unsigned int> nodes;
      bool                      periodic = false;
      bool                      closed   = false;
      Outward                   outward  = Outward::left;
      unsigned int              before = no_node, after = no_node;
    };

    /**
     * Two surfaces that may touch: indices into the surface list. In the
     * first pass the nodes of @p first are slaves against the segments of
     * @p second; the symmetric second pass swaps the roles.
     */
    struct ContactPair
    {
      unsigned int first;
      unsigned int second;
    };

    /**
     * The predicted state the kernel corrects: positions x̃ = X + u^n +
     * Δt v^(n+½) after the contact-free predictor, velocities v^(n+½),
     * lumped masses (kg per m of thickness) and Δt, indexed by node id.
     */
    struct ContactInput
    {
      dealii::ArrayView<const dealii::Tensor<1, 2>> positions;
      dealii::ArrayView<const dealii::Tensor<1, 2>> velocities;
      dealii::ArrayView<const double>               masses;
      double                                        time_step;
    };

    /// Bits of ContactNodeResult::status.
    enum ContactStatus : std::uint8_t
    {
      no_contact = 0,
      slave      = 1, ///< penetrated a master segment and was pushed out
      master     = 2, ///< carried the reaction of a penetrating slave
      slipping   = 4  ///< as slave, the tangential impulse hit μ p_n
    };

    /// Result for one node of a surface (in surface order).
    struct ContactNodeResult
    {
      std::uint8_t status = no_contact; ///< ContactStatus bits
      /// Signed distance to the other surface after correction (m): < 0 is
      /// penetration; +∞ if no segment of it lies within the capture band.
      double gap = 0.;
      /// Contact force on the node, m Δv / Δt (N per m of thickness).
      dealii::Tensor<1, 2> force;
      /// −force · n: compressive normal force (N/m), n the node's outward
      /// normal (mean of its segments' normals, predicted configuration).
      double normal_force = 0.;
      /// force · t with t = (n_y, −n_x) (N/m).
      double tangential_force = 0.;
    };

    /// Everything correct() returns.
    struct ContactResult
    {
      /// Ids of the nodes on any surface, each once.
      std::vector<unsigned int> node_ids;
      /// Δv per entry of node_ids: add to v^(n+½), and Δt Δv to u^(n+1).
      std::vector<dealii::Tensor<1, 2>> velocity_increment;
      /// Position-only correction per entry of node_ids (m): add to u^(n+1)
      /// besides Δt Δv; it removes penetration that was already there at
      /// the start of the step, without a velocity kick.
      std::vector<dealii::Tensor<1, 2>> position_increment;
      /// Per surface, per node of the surface.
      std::vector<std::vector<ContactNodeResult>> surfaces;
      /// Largest penetration left (m, ≥ 0) and where.
      double       max_penetration         = 0.;
      unsigned int max_penetration_surface = 0, max_penetration_node = 0;
      /// Sweeps done, and whether the last left at most the tolerance.
      unsigned int n_sweeps  = 0;
      bool         converged = true;
      /// Σ m Δv over all nodes (N s/m): zero to round-off.
      dealii::Tensor<1, 2> momentum_change;
      /// Slave contacts found in the first sweep.
      unsigned int n_contacts = 0;

      /// A contact that acts after the correction (normal impulse or
      /// position shift > 0: the nodes whose status is slave), as node ids:
      /// the slave and its master segment (a, b) with the weights N_a, N_b
      /// where it projects (a == b: a master vertex, N_a = 1). What
      /// conducts heat across the interface (ContactConduction). Filled
      /// every step; the vector keeps its capacity.
      struct Link
      {
        unsigned int slave_surface; ///< surface of the slave node
        unsigned int slave, a, b;   ///< node ids
        double       w_a, w_b;      ///< N_a, N_b (sum 1)
      };
      std::vector<Link> links;

      /// One contact update (ContactParameters::debug_log).
      struct LogEntry
      {
        unsigned int n_sweeps;      ///< sweeps the step took
        unsigned int slave_surface; ///< surface of the slave node
        unsigned int slave;         ///< slave: position in its surface
        unsigned int master_a, master_b; ///< master nodes (surface positions)
        double       xi;            ///< N_b, where the slave projects
        double       start_gap;     ///< g0: gap at the step's start (m)
        double       depth;         ///< predicted depth δ (m)
        double       shift;         ///< depth removed by position only (m)
        double       normal_impulse;     ///< λ_n ≥ 0 (N s/m)
        double       tangential_impulse; ///< λ_t (N s/m)
        /// λ_n ġ' + λ_t ṡ': impulse times the relative velocity after the
        /// correction, i.e. force × displacement in the step (J/m).
        double work;
      };
      /// Filled only with ContactParameters::debug_log, cleared each step.
      std::vector<LogEntry> log;
    };

    /**
     * Explicit node-to-segment predictor-corrector contact (Taylor &
     * Flanagan 1987; paper Sec. 2.4), see doc/contact_kernel.md. Each pass
     * (slave surface S against master surface M), on the current corrected
     * state:
     *  1. search: every slave node s finds the master segment (a, b) it
     *     penetrates, with weights N_a = 1 − ξ, N_b = ξ, outward normal n,
     *     predicted depth δ > 0 (or a master vertex, for nodes in the wedge
     *     behind a corner), by a spatial hash of all segments rebuilt every
     *     pass, so a node may have slid any distance; in x with the
     *     minimum-image convention when the period L > 0;
     *  2. the contacts are then corrected one after the other (Gauss–
     *     Seidel), each on the current state, along the gradient of its gap
     *     g = (x_s − N_a x_a − N_b x_b)·n: the slave gets +Λ n / m_s, master
     *     node i gets −N_i Λ n / m_i, with the effective inverse mass
     *     K = 1/m_s + Σ N_i²/m_i (work-conjugate to g, momentum-exact);
     *  3. the predicted depth δ = −g splits into the part the step's motion
     *     made, removed by a velocity impulse that at most stops the
     *     approach, and the part that was there at the step's start
     *     (g0 = g − Δt ġ < 0: a contact released earlier, a facet switch,
     *     tolerance; g0 follows the step's position-only shifts), removed
     *     by a position-only shift (Cirak & West 2005, decomposition
     *     contact response), or kept with position_correction = false
     *     (crack faces; the impulse then at most stops the approach): the
     *     relative normal velocity
     *     after the impulse is −max(g0, 0)/Δt ≤ 0, so a frictionless
     *     impulse never does positive work and never raises the kinetic
     *     energy;
     *  4. Coulomb friction: a tangential impulse along t = (n_y, −n_x) that
     *     stops the relative tangential velocity, limited to μ Λ_n.
     * Contacts whose gap is open when their turn comes get nothing (release,
     * no adhesion). Symmetric: the second pass swaps slave and master; the
     * sweep (one or two passes) is repeated while a node penetrates by more
     * than the tolerance, up to max_sweeps; the penetration left is
     * returned.
     *
     * No mesh and no MPI: the caller gathers the surface nodes
     * (ContactInterfaces). After reinit() nothing is allocated (unless
     * debug_log).
     */
    class ContactKernel
    {
    public:
      /**
       * Set up for the given surfaces and pairs; @p period is L (m) of the
       * periodic direction x, or 0 for none (then no surface may be
       * periodic). Sizes @p result.
       */
      void
      reinit(const ContactParameters           &parameters,
             const std::vector<ContactSurface> &surfaces,
             const std::vector<ContactPair>    &pairs,
             const double                       period,
             ContactResult                     &result);

      /// Correct the predicted state; see the class documentation.
      void
      correct(const ContactInput &input, ContactResult &result);

      /**
       * End-of-step velocity projection (RATTLE, Andersen 1983), after
       * correct() and the second half kick: @p input holds x^(n+1) (the
       * corrected positions) and v^(n+1). Every contact that pushed in this
       * step's correct() loses the approaching part of its relative normal
       * velocity, by impulses along the gap's gradient at x^(n+1), never
       * tensile, accumulated over projected Gauss-Seidel rounds: without
       * it the half kick of the bulk forces gives a pressed node the normal
       * velocity ½Δt f/m it does not have, and the full-step kinetic energy
       * exceeds the true one by ⅛Δt² f²/m per node (doc/contact_kernel.md,
       * "Energy"). With Coulomb friction the projection's tangential
       * impulse is bounded by μ times its normal one, so that the step's
       * friction bound is μ times the step's whole normal impulse. It only
       * ever lowers the kinetic energy.
       * Sets velocity_increment (position_increment to 0) and
       * momentum_change of @p result to this projection's, and adds its
       * impulses / Δt to the node forces of the step.
       */
      void
      project_velocities(const ContactInput &input, ContactResult &result);

    private:
      /// One contact of a slave node with a master segment or vertex,
      /// kept for the whole step once found.
      struct Contact
      {
        unsigned int         slave;    ///< local slave node
        unsigned int         a, b;     ///< local master nodes (a == b: vertex)
        double               w_a, w_b; ///< N_a, N_b
        dealii::Tensor<1, 2> normal;   ///< master outward normal n
        double               depth;    ///< δ > 0 when found
        unsigned int         before = 0, after = 0; ///< vertex: neighbours
        unsigned int         slave_surface = 0, master_surface = 0;
        double               lambda_n = 0.; ///< accumulated normal impulse
        double               lambda_t = 0.; ///< accumulated tangential one
        double               shift    = 0.; ///< depth removed by position
        double               start_gap = 0.; ///< g0 when found (m)
        /// The gap change the step's position-only shifts had made when the
        /// contact was found (m): g0 now is start_gap plus their change since.
        double               start_shift_gap = 0.;
        double               start_w_b = 0.; ///< N_b at the step's start
        dealii::Tensor<1, 2> start_normal;   ///< n at the step's start
      };

      /// Steps 2-4 of the class documentation for one contact, on the
      /// current state: returns the change of its gap (m).
      double
      resolve(Contact &contact, const double dt);

      /// The gap change of @p contact made by this step's position-only
      /// shifts so far (all contacts' shifts, along its start geometry).
      double
      shift_gap(const Contact &contact) const;

      /// The contact's segment at the step's start (positions x̃ − Δt v):
      /// the slave's gap to it, its weight N_b and normal there.
      void
      start_geometry(Contact &contact, const double dt) const;

      /// Gauss-Seidel iterations over the contacts found so far from
      /// number @p first on, until no residual exceeds a share of
      /// @p tolerance (m).
      void
      iterate(const double dt, const double tolerance, const std::size_t first);

      /**
       * For contacts that Gauss-Seidel converges on too slowly (a node
       * squeezed between two nearly opposite faces makes the coupled
       * system nearly singular, and the iteration creeps): the contacts from
       * number @p first on whose last residual exceeded @p threshold, with
       * the contacts that share a node with them, get the normal impulses
       * that close their gaps all at once, by a direct solve of their
       * linearized coupling (an active set keeps the impulses compressive).
       * Frictionless contacts with no positional depth left only; returns
       * whether it solved (else the iteration goes on as it was).
       */
      bool
      solve_coupled(const double      dt,
                    const std::size_t first,
                    const double      threshold);

      /// The same for the velocity projection: the projections whose last
      /// impulse change exceeded @p threshold (m/s, in K-scaled units) and
      /// their neighbours get the impulses that stop their approach at once.
      bool
      project_coupled(const double threshold);

      /// Add the contacts of slave surface @p slave against surface
      /// @p master that are not in the list yet.
      void
      search(const unsigned int slave,
             const unsigned int master,
             const double       dt);

      /// Spatial hash of the segments of surface @p master (current x).
      void
      build_hash(const unsigned int master);

      /**
       * Search of local slave node @p s against surface @p master: the
       * penetrated segment or vertex of smallest depth (returns false if
       * none). With @p gap non-null, also the signed gap to the master
       * surface (< 0 penetration, +∞ if nothing within the capture band).
       */
      bool
      find_contact(const unsigned int s,
                   const unsigned int master,
                   Contact           &contact,
                   double            *gap) const;

      /// Add m Δv / Δt of result.velocity_increment to the node forces and
      /// recompute their normal and tangential parts (normals of the
      /// surfaces at @p positions).
      void
      add_node_forces(const dealii::ArrayView<const dealii::Tensor<1, 2>> &positions,
                      const double                                         dt,
                      ContactResult &result) const;

      /// Largest penetration of the enforced slave sides; fills the gaps.
      double
      measure(ContactResult &result);

      /// Whether node @p k of surface @p surface is ever a slave: not an end
      /// node with an end neighbour (ContactSurface::before/after).
      bool
      is_slave(const unsigned int surface, const unsigned int k) const;

      /// d with its x component taken to the nearest periodic image.
      dealii::Tensor<1, 2>
      minimum_image(dealii::Tensor<1, 2> d) const;

      /// Unit outward normal of segment vector @p d on surface @p surface.
      dealii::Tensor<1, 2>
      outward_normal(const unsigned int          surface,
                     const dealii::Tensor<1, 2> &d) const;

      ContactParameters           prm;
      double                      period = 0.;
      std::vector<ContactSurface> surfaces;
      std::vector<ContactPair>    pairs;
      /// Per surface: local node of each surface node.
      std::vector<std::vector<unsigned int>> local;
      /// Per surface: position in the surface of each local node, or −1.
      std::vector<std::vector<int>> position_in;
      /// Per surface: how many of its segments carry contact (the first
      /// ones; then those to the end neighbours, geometry only).
      std::vector<unsigned int> n_contact_segments;
      /// Per surface: segments (local node pairs) and their neighbours.
      std::vector<std::vector<unsigned int>> seg_a, seg_b;
      std::vector<std::vector<int>>          seg_prev, seg_next;

      // Working state per local node, reused every step.
      std::vector<dealii::Tensor<1, 2>> x, v;
      std::vector<double>               m;
      /// Position-only shifts of this step per local node.
      std::vector<dealii::Tensor<1, 2>> shift;
      std::vector<Contact>              contacts;
      /// Per contact (or projection): its residual in the last
      /// Gauss-Seidel pass.
      std::vector<double> last_residual;
      /// One velocity constraint of project_velocities(): gradient weights
      /// and normal at x^(n+1), effective inverse mass, accumulated impulse.
      struct Projection
      {
        unsigned int         slave, a, b;
        double               w_a, w_b, K, lambda = 0., lambda_t = 0.;
        dealii::Tensor<1, 2> normal;
      };
      std::vector<Projection> projections;

      // Spatial hash of one master surface's segments.
      unsigned int              hashed_surface = 0;
      double                    cell_size = 1., cell_width_x = 1.;
      long                      n_cells_x = 1;
      std::uint64_t             hash_mask = 0;
      std::vector<unsigned int> bucket_start, bucket_fill, bucket_entries;
      std::vector<double>       capture;
      /// Per segment of the hashed surface: d, unit outward n, 1/|d|².
      std::vector<dealii::Tensor<1, 2>> seg_d, seg_n;
      std::vector<double>               seg_inv_len2;
      /// Per segment: the hash keys of its cells (at most 4) and how many.
      std::vector<std::uint64_t> seg_keys;
      std::vector<unsigned int>  seg_n_keys;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
