#ifndef grainshear_physics_contact_interfaces_h
#define grainshear_physics_contact_interfaces_h

#include <deal.II/base/tensor.h>

#include <grainshear/physics/contact.h>
#include <grainshear/physics/dof_tables.h>

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Solver-side coupling of the contact kernel (ContactKernel, contact.h)
     * to the distributed mesh: see doc/contact_kernel.md, section "Solver
     * coupling".
     *
     * A contact surface is the set of boundary faces with one boundary id
     * (Geometry::BoundaryId: target_top = 5, specimen_bottom = 6,
     * specimen_top = 7, flyer_bottom = 8); an interface is a pair of
     * surfaces, lower and upper. Two MPI routes (doc/contact_kernel.md,
     * "Ghost band"):
     *  - redundancy (collect() without a reach, or a reach that takes in
     *    the whole surfaces on every rank): every rank has every surface DoF
     *    as a ghost, gathers the same kernel input in the same (geometric,
     *    hence rank-independent) order, runs the same kernel and applies the
     *    increments to its local entries (owned and ghost alike, so the
     *    ghosts stay consistent without communication);
     *  - a ghost band: each rank has as ghosts only the surface nodes within
     *    the reach (in x, periodic) of the surface nodes it owns, runs the
     *    kernel on those pieces of the surfaces, applies the increments to
     *    its owned entries and updates the ghosts; sums and maxima over the
     *    surfaces are reductions over the nodes each rank owns.
     *
     * Kernel nodes: vertices of a surface at the same reference point
     * (modulo the period L) are merged into one kernel node: the periodic
     * image x = L of x = 0 (same master DoF), and the two (or more) vertices
     * where a grain boundary meets the surface (grains own their vertices).
     * The kernel cannot take zero-length segments, and a merged node moves
     * as the mass-weighted mean of its members: mass Σ m_j, position and
     * velocity the centre of mass; its Δv is added to every member, which
     * conserves momentum exactly and leaves the members' relative motion
     * (a grain boundary opening at the surface) untouched.
     *
     * Call order (time loop, after every mesh change):
     *   dofs.reinit(weld);
     *   extra = contact.collect(dofs, specs, L);            // collective
     *   dofs.add_ghost_indices(extra);   // (with the other couplings' extras)
     *   initialize vectors; assemble_lumped_mass(dofs, rho, mass);
     *   mass.update_ghost_values();
     *   contact.reinit(dofs, contact_parameters, mass);
     * per step (velocity Verlet):
     *   v = v^n + ½Δt M⁻¹ f^n (owned);  u = u^n + Δt v (owned);
     *   contact.correct(u, v, Δt);                  // collective (ghosts)
     *   if (contact.penetration_exceeded(tol)) stop with
     *     contact.penetration_diagnostic();
     *   f^{n+1} from u (ghosts already current), v^{n+1} = v + ½Δt M⁻¹ f^{n+1}
     */
    class ContactInterfaces
    {
    public:
      /// An interface: a pair of contact surfaces given by boundary ids.
      struct InterfaceSpec
      {
        std::string        name;
        types::boundary_id lower_surface, upper_surface;
      };

      /// What measure() returns per interface (same on all ranks).
      struct InterfaceMeasures
      {
        /// Share (0..1) of the reference length of the two surfaces whose
        /// nodes are in contact (status slave or master), mean of the two.
        double contact_area_fraction = 0.;
        /// Nominal normal traction (Pa, compressive > 0): the y force the
        /// lower body exerts on the upper one, / L.
        double normal_traction = 0.;
        /// Nominal shear traction (Pa) on the specimen (material id 1; the
        /// upper body if neither side is the specimen): the x force the
        /// other body exerts on it, / L; > 0 drags the specimen towards +x.
        double shear_traction = 0.;
        /// |τ| / σ_n, 0 if σ_n <= 0 (no contact).
        double friction_coefficient = 0.;
        /// Mean x displacement of the upper surface minus that of the
        /// lower one (m), length-weighted means over the surface nodes.
        double sliding = 0.;
        /// Largest penetration left (m, >= 0) on either surface.
        double max_penetration = 0.;
      };

      /**
       * Phase 1 (collective). From the boundary faces of the locally owned
       * cells with the surfaces' boundary ids, gather on every rank the
       * surface vertices (reference positions, periodic masters of their x
       * and y DoFs), build the ordered node chains, and return the global DoF
       * indices (periodic masters, sorted, unique) every rank must have as
       * ghosts: pass them to dofs.add_ghost_indices(). @p period is L (m),
       * 0 for no periodicity. A surface absent from the mesh (no faces)
       * leaves its interface inactive (measures all 0).
       */
      /**
       * With @p sliding > 0 (m): the ghost band. Each rank keeps, of each
       * interface, the nodes of both surfaces whose reference x lies within
       * the reach R = 6 h_max + @p sliding of a node with a DoF it owns
       * (h_max the longest face of the interface's surfaces; minimum image
       * in x), and returns only their DoFs. @p sliding bounds how far the
       * two surfaces slide against each other in the run: correct() stops
       * the run if a band no longer holds what its owned nodes can reach.
       * Where the reach takes in whole surfaces on every rank, or with
       * @p sliding = 0, every rank has everything (redundancy, as above).
       */
      std::vector<types::global_dof_index>
      collect(const DofTables                  &dofs,
              const std::vector<InterfaceSpec> &interfaces,
              const double                      period,
              const double                      sliding = 0.);

      /// Whether the ghost band is in use (the same on every rank).
      bool
      banded() const
      {
        return band_mode;
      }

      /// Kernel nodes this rank holds (the band; all nodes without one).
      unsigned int
      n_local_nodes() const;

      /// Whether this rank holds kernel node @p k (its members have local
      /// indices): every node without the band, the band's nodes with it.
      bool
      holds_node(const unsigned int k) const
      {
        return !band_mode || node_in_band[k];
      }

      /// Ghost band: whether this rank is the one that counts kernel node
      /// @p k in sums over the surfaces (it owns the node's first member);
      /// exactly one rank does. Without the band every rank counts every
      /// node (each evaluates everything redundantly).
      bool
      counts_node(const unsigned int k) const
      {
        return !band_mode || node_counted[k];
      }

      /**
       * Phase 2, after dofs.add_ghost_indices() and after the lumped
       * @p mass is assembled with its ghosts updated: local indices, node
       * masses, kernel reinit. Resets work().
       */
      void
      reinit(const DofTables         &dofs,
             const ContactParameters &parameters,
             const VectorType        &mass);

      /**
       * One contact correction (collective: updates the ghosts of @p u and
       * @p v). On entry the owned entries of @p u = u^n + Δt v^{n+½} and
       * @p v = v^{n+½} are the contact-free prediction and @p f holds the
       * owned forces f^n of the predictor (for the energy terms); on return
       * Δv is added to v and Δt Δv plus the position-only correction Δs to
       * u on all local entries (owned and ghost), so both vectors are
       * ghost-consistent. Returns the largest penetration left (m).
       */
      double
      correct(VectorType &u, VectorType &v, const VectorType &f, const double dt);

      /**
       * End-of-step velocity projection (ContactKernel::project_velocities;
       * collective: updates the ghosts of @p v), after the second half kick:
       * on entry @p u is u^(n+1) with current ghosts (as correct() left it)
       * and the owned entries of @p v are v^(n+1); on return the
       * approaching normal velocity of the contacts of the step is gone
       * from all local entries of @p v. The kinetic energy it removes is
       * counted in loss(), its impulses in the node forces of result().
       * Nothing is done with Physics/Contact/Velocity projection = false.
       */
      void
      project_velocities(const VectorType &u, VectorType &v, const double dt);

      /**
       * Energy the contact removed from the bodies, accumulated since
       * reinit() (J/m; collective): the change of the scheme's energy the
       * corrections and projections cause, with the sign turned, L − W with
       * W = work() and L = Σ ½ m |Δv|² + ½ Δt f^n · Δv + f^n · Δs
       * (velocity Verlet, to the order of the scheme: ΔE = W − L), less the
       * reversible part of the nodes pressed now (the last projection's
       * ½ m |Δv|²). It is the perfectly plastic impact of node pairs
       * meeting (¼ m v² for two equal nodes), the friction dissipation
       * (−W) with μ > 0, and what the rough sliding loses; ≥ 0 when no
       * contact creates energy (doc/contact_kernel.md, "Energy").
       */
      double
      loss(const MPI_Comm comm) const;

      /// Steps whose sweeps ended with a penetration above the tolerance,
      /// since reinit().
      unsigned int
      n_unconverged_steps() const
      {
        return account.unconverged_steps;
      }

      /**
       * With Physics/Contact/Debug log: one CSV line per contact of the
       * last correct() (step, time (us), boundary id and reference and
       * current x (um) of the slave, master nodes, xi, start gap, depth and
       * position-only shift (um), normal and tangential impulse (N s/m),
       * work (J/m), sweeps).
       */
      void
      write_log(std::ostream &out, const unsigned int step, const double time) const;

      /// Header of write_log()'s lines.
      static constexpr const char *log_header =
        "step,time_us,surface,slave_x_ref_um,slave_x_um,master_a,master_b,xi,"
        "start_gap_um,depth_um,shift_um,normal_impulse,tangential_impulse,"
        "work_J_per_m,sweeps";

      /// Per interface, from the last correct(); @p u must have current
      /// ghost values (it has right after correct()).
      std::vector<InterfaceMeasures>
      measure(const VectorType &u) const;

      const std::vector<InterfaceSpec> &
      interfaces() const
      {
        return specs;
      }

      /// Whether the last correct() left a penetration > @p tolerance (m).
      bool
      penetration_exceeded(const double tolerance) const;

      /// Where the largest penetration of the last correct() is: interface,
      /// surface, reference x and y (µm), depth (m), sweeps, convergence.
      std::string
      penetration_diagnostic() const;

      /**
       * Contact state for field output, in the displacement layout of the
       * DofTables (@p field initialized by dofs.initialize_vector()): at the
       * surface DoFs, component x holds the status bits of the last
       * correct() (ContactStatus: 1 slave, 2 master, 4 slipping; 0 no
       * contact), component y the nodal contact pressure (Pa): normal force
       * / tributary reference length; 0 elsewhere. Owned and ghost entries
       * are set. For DataOut: add_data_vector(dofs.dof_handler, field,
       * {"contact_status", "contact_pressure"}) with two scalar
       * interpretations, after dofs.distribute_slaves(field).
       */
      void
      status_field(VectorType &field) const;

      /**
       * Work of the contact forces accumulated since reinit() (J per m of
       * thickness): Σ over the corrections and the surface DoFs of
       * m Δv · (v + Δv), the impulse m Δv times the corrected velocity,
       * i.e. the force m Δv / Δt times the displacement increment
       * Δt (v + Δv) it acts along in the step; the same product for the
       * end-of-step projections. Zero where the two sides move together
       * (frictionless matching contact, persistent or at impact);
       * −(friction dissipation) when sliding with μ > 0. This is the term
       * for the solver's energy balance.
       */
      double
      work() const
      {
        return account.work;
      }

      /// The work of the last step alone: its correct() and its
      /// project_velocities() (J/m).
      double
      last_work() const
      {
        return account.step_work;
      }

      /// The energy account (checkpoints; nothing else lasts from one step
      /// to the next).
      void
      save_state(StateRecords &records) const
      {
        account.save(records);
      }
      void
      load_state(const StateRecords &records)
      {
        account.load(records);
      }

      /// Number of kernel nodes (all surfaces) and of surface DoF members.
      unsigned int
      n_nodes() const
      {
        return node_reference.size();
      }

      /// The last kernel result (per surface, per node: status, forces).
      const ContactResult &
      result() const
      {
        return kernel_result;
      }

      /// Members of kernel node @p k (the surface vertices merged into it):
      /// [member_begin(k), member_begin(k + 1)).
      unsigned int
      member_begin(const unsigned int k) const
      {
        return member_start[k];
      }

      /// Global x DoF (periodic master) of member @p j.
      types::global_dof_index
      member_dof(const unsigned int j) const
      {
        return member_dof_x[j];
      }

      /// Per kernel node: its tributary reference length on its surface (m).
      std::vector<double>
      node_tributary_lengths() const;

    private:
      /// The kernel nodes' positions and velocities (mass-weighted means of
      /// their members) from the local entries of @p u and @p v.
      void
      gather_nodes(const VectorType &u, const VectorType &v);

      /// A surface of the kernel: one boundary id.
      struct Surface
      {
        types::boundary_id     boundary_id;
        types::material_id     body = 0;
        ContactSurface         kernel; ///< nodes: ids into the node arrays
        std::vector<double>    tributary_length; ///< per surface node (m)
        double                 length = 0.; ///< Σ tributary lengths (m)
        int                    kernel_index = -1; ///< in the kernel list
        /// Ghost band: per surface node, the kernel surface (piece) that
        /// holds it and its position there, or −1 (not in the band).
        std::vector<int>       piece, position_in_piece;
        /// Ghost band: its pieces (kernel surfaces), and the reach (m).
        std::vector<unsigned int> pieces;
        double                 reach = 0.;
      };

      /// Ghost band: split the surfaces into the pieces this rank holds
      /// (collect()); returns the nodes of the band (pieces and their end
      /// neighbours).
      std::vector<char>
      select_band(const DofTables &dofs, const double sliding);

      /// Ghost band: correct() and project_velocities() (collective).
      double
      correct_band(VectorType &u, VectorType &v, const VectorType &f, const double dt);
      void
      project_velocities_band(const VectorType &u, VectorType &v, const double dt);

      /// Ghost band: measure() (collective).
      std::vector<InterfaceMeasures>
      measure_band(const VectorType &u) const;

      /// Ghost band: stop if a band piece's end has come within the contact
      /// distance of a node this rank owns (the band did not follow).
      void
      check_band() const;

      /// Ghost band: the largest penetration over the nodes this rank
      /// counts, and whether its sweeps converged, reduced over the ranks.
      void
      reduce_penetration(const MPI_Comm comm);

      std::vector<InterfaceSpec> specs;
      /// Per spec: index of its lower and upper surface in @p surfaces, and
      /// whether both exist.
      std::vector<std::array<unsigned int, 2>> spec_surfaces;
      std::vector<bool>                        spec_active;
      std::vector<Surface>                     surfaces;
      double                                   period = 0.;

      /// Per kernel node: reference position (x wrapped to [0, L)) and its
      /// members [member_start[k], member_start[k + 1]).
      std::vector<Tensor<1, 2>>            node_reference;
      std::vector<unsigned int>            member_start;
      /// Per member: global DoFs (x, y; periodic masters). Members share
      /// the node's reference position (a member at x = L is wrapped to 0).
      std::vector<types::global_dof_index> member_dof_x, member_dof_y;
      /// Per member after reinit(): local indices and masses.
      std::vector<unsigned int>            member_local_x, member_local_y;
      std::vector<double>                  member_mass;
      /// Per kernel node.
      std::vector<double>                  node_mass;
      std::vector<Tensor<1, 2>>            node_position, node_velocity;
      /// Kernel node of each entry of kernel_result.node_ids is the entry.
      ContactKernel              kernel;
      ContactResult              kernel_result;
      bool                       kernel_active = false;
      bool                       velocity_projection = true;
      ContactAccount             account;

      /// Ghost band (band_mode): the kernel surfaces (pieces) of this rank
      /// and their Surface; per node whether it is in the band, and whether
      /// this rank counts it in sums (its first member is owned); per
      /// member whether this rank owns its x DoF.
      bool                         band_mode = false;
      std::vector<ContactSurface>  piece_surfaces;
      std::vector<unsigned int>    surface_of_piece;
      std::vector<char>            node_in_band, node_counted, member_owned;
      std::vector<ContactPair>     piece_pairs;
      /// Ghost band: the reduced largest penetration and convergence of the
      /// last correct(), and where (for the diagnostic: surface, position).
      double                       band_max_penetration = 0.;
      bool                         band_converged       = true;
      MPI_Comm                     communicator         = MPI_COMM_WORLD;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
