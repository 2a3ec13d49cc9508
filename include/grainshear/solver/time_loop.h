#ifndef grainshear_solver_time_loop_h
#define grainshear_solver_time_loop_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>
#include <grainshear/materials/law_table.h>
#include <grainshear/output/field_output.h>
#include <grainshear/output/histories.h>
#include <grainshear/parameters/run_parameters.h>
#include <grainshear/physics/absorbing_boundary.h>
#include <grainshear/physics/bulk_force.h>
#include <grainshear/physics/cohesive_force.h>
#include <grainshear/physics/contact_conduction.h>
#include <grainshear/physics/contact_interfaces.h>
#include <grainshear/physics/crack_face_contact.h>
#include <grainshear/physics/dof_tables.h>
#include <grainshear/physics/grain_boundary_conduction.h>
#include <grainshear/physics/grain_boundary_ties.h>
#include <grainshear/physics/heat_conduction.h>
#include <grainshear/solver/residual_stress.h>
#include <grainshear/solver/time_stepping.h>

#include <array>
#include <cstdint>
#include <functional>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;
    using Physics::VectorType;

    /// Mean edge length P / 4 of a quadrilateral (deal.II vertex order):
    /// the element size h_k of Solver/Mesh refinement.
    double
    quad_size(const std::array<Point<2>, 4> &x);

    /// Thrown when a run goes unstable; the message says where and when.
    class SimulationUnstable : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /**
     * The explicit dynamic simulation (step-69 style): owns the mesh, the
     * offline tables and the fields, and advances them by central differences
     * (velocity Verlet) with lumped mass:
     *   v^{n+½} = v^n + ½Δt M⁻¹ (f^n − C (v^n − v∞))
     *   u^{n+1} = u^n + Δt v^{n+½}
     *   (M + ½Δt C) v^{n+1} = M v^{n+½} + ½Δt (f^{n+1} + C v∞)
     * where f is the internal force (bulk and cohesive grain boundaries)
     * and C the diagonal absorbing-boundary damping (Eqs. 8-11), implicit so
     * it does not shrink Δt. Contact (Sec. 2.4) corrects v^{n+½} and u^{n+1}
     * after the prediction (Taylor & Flanagan's predictor-corrector).
     */
    class TimeLoop
    {
    public:
      TimeLoop(const Parameters::RunParameters &run,
               const MPI_Comm                   comm,
               std::ostream                    &screen);

      /// Mesh, tables, initial conditions and Δt; prints what it built.
      void
      setup();

      /// Advance to the end time writing histories, fields and progress.
      /// Throws SimulationUnstable (after writing what it has) on NaN or an
      /// inverted element.
      void
      run();

      /**
       * Continue from the checkpoint directory @p checkpoint (after setup()
       * with the parameters the checkpoint was written with; collective):
       * the state, the accumulated works, the history rows and output
       * counters; run() then appends to the histories from where the
       * checkpoint left them. Any number of ranks. Throws
       * Physics::CheckpointError if the checkpoint is not of this setup.
       */
      void
      resume(const std::string &checkpoint);

      /// No timing table at destruction (after an input error in setup()).
      void
      disable_timing_output()
      {
        timer.disable_output();
      }

      /// Test hook (the suite's unstable-run test): after step @p step, put
      /// a NaN into the velocity of one specimen node, so that the run must
      /// stop, say where and when and save its fields.
      void
      inject_non_finite_at(const unsigned int step)
      {
        inject_non_finite_at_step = step;
      }

      /**
       * Adapt the mesh of the anvils by the plastic work rate (Solver/Mesh
       * refinement; doc/adaptivity.md): flag, save the state, refine and
       * coarsen (p4est's 2:1 balance, repartitioned with weights), rebuild
       * the offline data, restore the state. Collective; returns whether
       * the mesh changed. run() calls it every Interval steps.
       */
      bool
      adapt_mesh();

      /// Refine Solver/Mesh refinement's surface layer to Maximum levels
      /// (nothing if it is 0 or adaptivity is off). run() calls it before
      /// the first step of a run that is not resumed.
      void
      refine_surface_layer();

      /// The same with the decision per owned cell (DofTables order) given
      /// by @p decide instead of the criterion (tests); specimen cells are
      /// never changed.
      bool
      adapt_mesh(const std::function<RefinementDecision(unsigned int)> &decide);

      /// One time step (no output, no checks): for tests and benchmarks.
      void
      advance();

      /// Measure the history quantities of the current state (collective).
      Output::HistoryRow
      measure();

      /// Internal forces of the current displacement, with the ghost
      /// exchange before and the compress after (one step's force work).
      void
      compute_internal_forces(const double dt);

      /// The bulk kernel alone on this rank (no communication, no history
      /// commit): what the benchmark times as "kernel".
      void
      evaluate_bulk_kernel();

      double
      time() const
      {
        return current_time;
      }
      unsigned int
      step_number() const
      {
        return step;
      }
      const StableTimeStep &
      time_step() const
      {
        return stable_step;
      }
      const std::vector<Output::HistoryRow> &
      histories() const
      {
        return history_rows;
      }
      const Physics::DofTables &
      dof_tables() const
      {
        return dofs;
      }
      const Physics::BulkForce &
      bulk_force() const
      {
        return bulk;
      }
      /// The bulk kernel, to select its variant (benchmarks, tests).
      Physics::BulkForce &
      bulk_force()
      {
        return bulk;
      }
      /// The grain boundaries (valid with a polycrystal specimen).
      const Physics::CohesiveForce &
      cohesive_force() const
      {
        return cohesive;
      }
      bool
      has_grain_boundaries() const
      {
        return with_cohesive;
      }
      /// The extrinsic ties (valid with Activation = extrinsic).
      const Physics::GrainBoundaryTies &
      grain_boundary_ties() const
      {
        return ties;
      }
      bool
      has_ties() const
      {
        return with_ties;
      }
      /// The contact interfaces (valid if any interface is contact).
      const Physics::ContactInterfaces &
      contact_interfaces() const
      {
        return contact;
      }
      bool
      has_contact() const
      {
        return with_contact;
      }
      /// The crack-face contact (valid with Crack face contact = true).
      const Physics::CrackFaceContact &
      crack_face_contact() const
      {
        return crack;
      }
      bool
      has_crack_face_contact() const
      {
        return with_crack;
      }
      const VectorType &
      velocity() const
      {
        return v;
      }
      const VectorType &
      temperature_field() const
      {
        return temperature;
      }
      const Physics::DofTables &
      temperature_dof_tables() const
      {
        return temperature_dofs;
      }
      /// Per grain id, its mesh-independent label (Geometry::StackMesh::
      /// grain_label; empty for a structured specimen).
      const std::vector<std::uint64_t> &
      grain_labels() const
      {
        return grain_label;
      }
      /// Number of active cells (all ranks).
      types::global_cell_index
      n_cells() const
      {
        return triangulation.n_global_active_cells();
      }

    private:
      /**
       * The solver's lifecycle (as step-69 separates offline data from
       * state): build_mesh() makes the triangulation and what is known per
       * coarse cell; setup_offline_data() builds everything that is fixed
       * until the mesh changes (DoF tables, ghost sets, laws per cell,
       * lumped and inverse mass, damping, interface cells, contact
       * surfaces, grain-boundary tables, Δt) and sizes the state vectors;
       * initialize_state() sets the initial conditions. A mesh change
       * (adapt_mesh()) keeps the mesh's coarse data, saves the state,
       * changes the mesh, runs setup_offline_data() again and restores the
       * state.
       */
      void
      build_mesh();
      void
      setup_offline_data();
      void
      initialize_state();
      /// What setup() built, on rank 0.
      void
      print_setup_report();

      /// h* of owned cell @p c (m): Solver/Mesh refinement's target size
      /// for its plastic work rate, its initial size in the ceramic.
      double
      target_size(const unsigned int c) const;
      /// How far the displacements of the family of owned cell @p c are
      /// from their parent's bilinear interpolant: the largest difference
      /// at the nodes coarsening would remove over the parent's size (a
      /// strain; infinite if the family is not all active and owned here).
      /// @p owned_index maps active cell indices to owned-cell numbers.
      double
      coarsening_strain_error(const unsigned int               c,
                              const std::vector<unsigned int> &owned_index) const;
      /// Whether refining owned steel cell @p c would make p4est's 2:1
      /// balance refine the specimen across a bonded interface.
      bool
      refinement_reaches_specimen(const unsigned int c) const;
      /// The reference heights (m) of the interfaces of the stack that are
      /// @p kind ("bonded" or "contact").
      std::vector<double>
      interface_heights(const std::string &kind) const;
      /// Whether owned steel cell @p c is in Solver/Mesh refinement's
      /// surface layer along a contact surface.
      bool
      in_surface_layer(const unsigned int c) const;
      /// The vertices of owned cell @p c in the current configuration.
      std::array<Point<2>, 4>
      current_vertices(const unsigned int c) const;
      /// E_kin − E_half-kick + E_stored + ψ_coh (J/m, collective): what a
      /// mesh change may alter.
      double
      mechanical_energy() const;

      /// A coupling that keeps a state of its own (grain boundaries, ties,
      /// contact, crack faces): its checkpoint section, save and load.
      struct CouplingState
      {
        std::string                                       name;
        std::function<void(Physics::StateRecords &)>       save;
        std::function<void(const Physics::StateRecords &)> load;
      };
      /// The couplings of this run that keep a state, in the order their
      /// states must be loaded (checkpoints and mesh changes).
      std::vector<CouplingState>
      coupling_states();

      /// The cooling pre-step (Solver/Residual stress): u of the specimen
      /// in equilibrium with the grains' residual eigenstrain and intact
      /// grain boundaries (source/solver/cooling_pre_step.cc).
      void
      cool_specimen();
      /// The pre-step's figures for the setup report and the run summary.
      std::vector<std::pair<std::string, double>>
      residual_stress_figures() const;

      /// Couplings beyond the cell neighbourhood (grain boundaries, contact
      /// interfaces): their partner DoFs become extra ghosts, then their
      /// tables are built. Before any vector is initialized.
      void
      setup_couplings(const std::vector<unsigned int> &grain_of_coarse);
      /// The crack-face contact after the prediction (and the interface
      /// contact): new failures in, correction, penetration stop.
      void
      correct_crack_faces(const double dt);
      /// Stop (SimulationUnstable, after writing the fields) on an inverted
      /// element (det F <= 0 at a point), a non-finite nodal value (which
      /// node, which cell) or, with @p with_history_row, a non-finite value
      /// in the last history row.
      void
      check_stability(const bool with_history_row);
      /// The first non-finite nodal value (displacement, velocity, force,
      /// temperature) among the DoFs this rank owns: what, which node, which
      /// cell; empty if there is none.
      std::string
      non_finite_node() const;
      /// What inject_non_finite_at() does.
      void
      inject_non_finite_value();
      /// "specimen cell at (x, y) um (reference)" for a locally owned cell
      /// (index into dofs.active_cells), for the stop diagnostics.
      std::string
      cell_description(const unsigned int cell) const;
      /// Why a material law could not update a point of @p cell: its nodes'
      /// displacements are not finite, the cell is inverted in the current
      /// configuration, or (neither) the local solve did not converge.
      std::string
      law_failure_cause(const unsigned int cell) const;
      /// The smallest element transit time h / c_max over all ranks, with
      /// its cell; in the current configuration X + u if @p displacement.
      StableTimeStep
      smallest_transit_time(const VectorType *displacement) const;
      /// Re-evaluate Δt from the current configuration (every Solver/Time
      /// stepping/Stable step interval steps); prints changes above 10 %.
      void
      update_time_step();
      void
      write_fields();
      /// The whole state into Output/Directory/checkpoint-STEP/
      /// (Solver::write_checkpoint()), with @p history_offset the bytes of
      /// histories.csv written so far.
      void
      write_checkpoint(const std::uint64_t history_offset);
      /// The run summary (Output/Summary file) from the history rows, on
      /// rank 0; @p stop_reason empty for a run that reached its end.
      void
      write_summary(const std::string &stop_reason) const;
      std::vector<Output::CellField>
      cell_fields() const;

      const Parameters::RunParameters &run_parameters;
      const MPI_Comm                   comm;
      ConditionalOStream               pcout;
      TimerOutput                      timer;

      parallel::distributed::Triangulation<2> triangulation;
      Physics::DofTables                      dofs;             ///< displacement
      Physics::DofTables                      temperature_dofs; ///< temperature
      Materials::LawTable                     laws;
      Physics::BulkForce                      bulk;
      Physics::AbsorbingBoundary              boundaries;
      Physics::CohesiveForce                  cohesive;
      Physics::GrainBoundaryTies              ties; ///< extrinsic activation
      bool                                    with_ties = false;
      Physics::ContactInterfaces              contact;
      Physics::CrackFaceContact               crack; ///< failed facets' faces
      bool                                    with_crack = false;
      std::vector<std::uint64_t>              new_failures; ///< scratch
      bool                                    with_cohesive = false;
      bool                                    with_contact  = false;
      /// Which of the two interfaces (target, flyer) is a contact one, in
      /// the order of contact.interfaces().
      std::vector<unsigned int>               contact_slot;
      Physics::CohesiveForce::Sums            cohesive_sums; ///< local, last
      /// Communication volume of this rank (setup_couplings(); setup
      /// report, contrib/benchmark_exchange.sh): ghost and import entries of
      /// the displacement partitioner with the couplings' extra ghosts
      /// ([0], [1]) and of the cell neighbourhood alone ([2], [3]); bytes
      /// received in the couplings' setup exchanges ([4]); ghost and import
      /// entries with the grain boundaries' extra ghosts alone ([5], [6]).
      std::array<std::uint64_t, 7>            exchange_volume{};
      /// Exchanges of the displacement partitioner per step (ghost updates
      /// and compress() of u, v, f, the tie corrections).
      unsigned int
      exchanges_per_step() const;
      unsigned int                            field_outputs = 0;

      std::vector<unsigned int>
        grain_of_cell; ///< per owned cell; invalid in steel
      std::vector<unsigned int> law_of_cell; ///< per owned cell

      VectorType u, v, f; ///< displacement, velocity, force (ghosted layout)
      VectorType inverse_mass; ///< 1/m (0 on periodic slaves)
      VectorType mass;
      VectorType rear_weights; ///< boundary weights on y = 0
      VectorType temperature;  ///< nodal T (K), ghosted
      VectorType heat_power;   ///< nodal plastic heating δ Ẇ^p (W/m)
      Physics::HeatConduction heat;
      /// Heat across intact grain boundaries and closed contacts (doc/model.md,
      /// "Heat across interfaces"), on when either conducts.
      Physics::GrainBoundaryConduction grain_boundary_heat;
      Physics::ContactConduction       contact_heat;
      bool       interface_heat = false;
      /// Whether grain_boundary_heat knows the facets failed before the
      /// last mesh change or restart (set at the first step after it).
      bool       grain_boundary_heat_synced = false;
      VectorType interface_power; ///< W/m, owned entries
      double     interface_heat_step = 0; ///< 2/λ of the interfaces (s)

      /// One conduction step with the interfaces' heat transfer.
      void
      conduct_across_interfaces(const double dt);

      std::vector<unsigned int> interface_cells; ///< specimen cells on y = H1
      std::vector<unsigned char>
        interface_nodes;                     ///< their nodes on y = H1 (bits)
      std::vector<unsigned int> damped_dofs; ///< owned DoFs with C > 0
      std::vector<unsigned char>
        component_of_dof; ///< 0: x, 1: y, per owned DoF

      std::vector<std::string> mesh_report; ///< what the mesh builder said
      ResidualStressReport     residual_stress; ///< of cool_specimen()
      /// Cohesive dissipation at the start (J/m): the facets cracked in
      /// cooling; the histories count dissipation from there.
      double cooling_dissipation = 0.;
      /// Per coarse cell its grain (invalid in steel), from the mesh builder.
      std::vector<unsigned int> grain_of_coarse_cell;
      /// Per coarse cell the numbering of its grain-boundary pairs
      /// (StackMesh::coarse_cell_numbering).
      std::vector<unsigned int> coarse_cell_numbering;
      std::vector<double> density_of_cell; ///< per owned cell (kg/m^3)
      /// The grain boundaries' stiffest spring and the steps with and
      /// without it, as setup_offline_data() found them (for the report).
      Physics::CohesiveForce::StiffnessLimit cohesive_springs;
      double bulk_time_step = 0, intrinsic_time_step = 0;
      /// Per grain, a label independent of the mesh (strengths per boundary).
      std::vector<std::uint64_t> grain_label;

      StableTimeStep stable_step;
      std::vector<double> wave_speed_of_cell; ///< c_max per owned cell (m/s)
      double initial_time_step  = 0; ///< Δt of the reference mesh (s)
      double reported_time_step = 0; ///< Δt last printed (s)
      double cohesive_omega_squared = 0; ///< ω² of the stiffest spring
      std::unique_ptr<std::ofstream> contact_log; ///< Physics/Contact/Debug log
      double         current_time  = 0;
      unsigned int   step          = 0;
      double         stored_energy = 0; ///< local, of the last force evaluation
      double         plastic_power = 0; ///< local Σ Ẇ^p JxW of the last evaluation
      double         plastic_work  = 0; ///< local, accumulated ∫ Ẇ^p dV dt
      /// local, accumulated ∫ ∂W/∂T dT dV: the work of the thermal strains
      double         thermal_expansion_work = 0;
      double         boundary_work = 0; ///< local, accumulated
      double         boundary_power = 0; ///< local, at the current step
      /// Change of mechanical_energy() by the mesh changes so far (global).
      double         remeshing_energy = 0;
      /// Local ½ Σ m |½Δt f/m|² of the step's second half kick: what the
      /// full-step kinetic energy holds beyond the leapfrog's conserved one.
      double         half_kick_energy = 0;
      /// Largest crack-face depth left after a correction so far (m).
      double largest_crack_face_depth = 0;
      std::vector<double> velocity_before_kick; ///< owned v before that kick
      double         initial_energy = 0; ///< global
      std::vector<Output::HistoryRow>      history_rows;
      /// Times of the next history row, field output and checkpoint, and of
      /// the last field output (s); kept by checkpoints.
      double next_history = 0, next_field = 0, next_checkpoint = 0,
             last_field = -1;
      /// Set by resume(): the bytes of histories.csv to continue after.
      std::uint64_t resumed_history_offset = 0;
      bool          resumed                = false;
      unsigned int  inject_non_finite_at_step = numbers::invalid_unsigned_int;
      /// The field writer's part of the checkpoint, until run() makes it.
      std::unique_ptr<Physics::StateRecords> resumed_field_state;
      std::unique_ptr<Output::FieldWriter> field_writer;
    };
  } // namespace Solver
} // namespace GrainShear

#endif
