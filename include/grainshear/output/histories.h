#ifndef grainshear_output_histories_h
#define grainshear_output_histories_h

#include <deal.II/base/mpi.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Output
  {
    /**
     * One row of histories.csv: what an experimentalist compares with the
     * rear-surface velocity interferometry, plus the energy budget. Signs:
     * "normal" is positive in the impact direction (−y), "transverse" is +x;
     * tractions on the target, compression positive. Energies per unit
     * out-of-plane length (J/m).
     */
    struct HistoryRow
    {
      unsigned int step                     = 0;
      double       time                     = 0; ///< s
      double       normal_velocity_rear     = 0; ///< mean −v_y on y = 0 (m/s)
      double       transverse_velocity_rear = 0; ///< mean v_x on y = 0 (m/s)
      double       interface_normal_traction =
        0; ///< specimen on target (Pa), compression > 0
      double interface_shear_traction = 0; ///< specimen on target along +x (Pa)
      double kinetic_energy           = 0; ///< J/m
      double stored_energy            = 0; ///< J/m
      double boundary_work = 0; ///< work done by the boundary tractions (J/m)
      double plastic_work  = 0; ///< plastic work dissipated ∫ Ẇ^p dV dt (J/m)
      double heat_content  = 0; ///< Σ C (T − T_initial) (J/m)
      /// Grain boundaries: recoverable energy of the cohesive springs,
      /// cohesive energy dissipated and friction work on failed facets (J/m).
      double cohesive_stored_energy        = 0;
      double cohesive_dissipated_energy    = 0;
      double grain_boundary_friction_work  = 0;
      /// Length of the grain boundaries softening / failed over their total
      /// length, and the number of failed facets.
      double       cracked_fraction_softening = 0;
      double       cracked_fraction_failed    = 0;
      unsigned int n_failed_facets            = 0;
      /// Work of the contact impulses, accumulated (J/m): ≈ 0 for
      /// frictionless contact, −(friction dissipation) with Coulomb μ.
      double contact_work = 0;
      /// Energy the contact removed from the bodies (J/m): the perfectly
      /// plastic first contact of node pairs, friction (−contact_work) and
      /// what rough sliding loses; ≥ 0 (doc/contact_kernel.md, "Energy").
      double contact_loss = 0;
      /// The same two for the crack-face contact of failed grain boundaries
      /// (Physics::CrackFaceContact), accumulated (J/m): the work of its
      /// impulses and the energy it removed.
      double crack_contact_work = 0;
      double crack_contact_loss = 0;
      /// Steps whose contact sweeps left a penetration above the tolerance.
      unsigned int contact_unconverged_steps = 0;
      /// Per contact interface (0: target-specimen, 1: specimen-flyer), zero
      /// for a bonded one (Sec. 3.1, Fig. 8).
      struct ContactMeasures
      {
        double area_fraction        = 0; ///< share of the length in contact
        double normal_traction      = 0; ///< σ_n, compression > 0 (Pa)
        double shear_traction       = 0; ///< τ (Pa)
        double friction_coefficient = 0; ///< μ_eff = |τ| / σ_n
        double sliding              = 0; ///< relative x displacement (m)
      };
      ContactMeasures contact[2];
      /// ½ Σ m |½Δt f/m|², the kinetic energy of the last half kick of
      /// velocity Verlet (J/m). The full-step E_kin exceeds the energy the
      /// scheme conserves, ½ v^(n−½)·M v^(n+½) (exactly, for a linear
      /// system), by this: it is reversible, and large on nodes a contact
      /// holds against their force (doc/contact_kernel.md, "Energy").
      double half_kick_energy = 0;
      /// Largest depth a crack-face node was left at after the crack-face
      /// contact's correction, so far in the run (m); the run stops above
      /// Physics/Contact/Penetration stop × the polycrystal element size.
      double crack_face_depth = 0;
      /// E_kin − E_half-kick + E_stored + ψ_coh + W_plastic + D_coh +
      /// W_friction + L_contact + L_crack − E_0 − W_boundary − W_thermal −
      /// E_remeshing (J/m), E_0 with its own half-kick term.
      double energy_balance_error = 0;
      /// Per body (target, specimen, flyer): largest nodal temperature (K)
      /// and largest equivalent plastic strain rate at a point (1/s).
      double max_temperature[3]         = {0, 0, 0};
      double max_plastic_strain_rate[3] = {0, 0, 0};
      /// Per body: the smallest Q_shape = 16 A / P² of its cells in the
      /// current configuration X + u (Eq. 7's shape factor; 1 for a square,
      /// 0 for a collapsed cell): how far the mesh has distorted (1 for an
      /// absent body).
      double min_shape_quality[3] = {1, 1, 1};
      /// Per body: the smallest element quality Q = Q_shape · Q_size of
      /// Eq. 7 in the current configuration, Q_size for the target size h*
      /// the plastic work rate sets (Solver/Mesh refinement; h* is the
      /// initial size where the steel does not flow).
      double min_element_quality[3] = {1, 1, 1};
      /// Active cells of the mesh (all ranks), per body.
      unsigned int n_cells[3] = {0, 0, 0};
      /// Change of E_kin − E_half-kick + E_stored caused by the mesh changes
      /// so far (J/m): what the transfers of the fields between meshes add;
      /// the energy balance error leaves it out.
      double remeshing_energy = 0;
      /// ∫∫ ∂W/∂T Ṫ dV dt (J/m): the energy the heating put into the
      /// stored energy through the thermal strains (Physics/Heat/Thermal
      /// expansion; 0 without).
      double thermal_expansion_work = 0;
    };

    /// Column names of histories.csv, units in the names.
    std::vector<std::string>
    history_columns();

    /// The values of @p row in the order of history_columns(), in the CSV's
    /// units.
    std::vector<double>
    history_values(const HistoryRow &row);

    /**
     * Writes histories.csv on rank 0: one header row, one row per output
     * time, flushed after each row so a run that stops early keeps its data.
     */
    class HistoryWriter
    {
    public:
      /// Rank 0 opens @p filename; a non-empty @p provenance becomes the
      /// first line, "# " + provenance (readers skip lines that start with
      /// '#'), then the column names.
      HistoryWriter(const std::string &filename,
                    const MPI_Comm     comm,
                    const std::string &provenance = "");

      /// Resuming a run: rank 0 cuts @p filename back to its first
      /// @p offset bytes (what a checkpoint recorded, offset()) and appends.
      HistoryWriter(const std::string  &filename,
                    const MPI_Comm      comm,
                    const std::uint64_t offset);

      /// Bytes written so far (rank 0; 0 elsewhere).
      std::uint64_t
      offset();

      void
      write(const HistoryRow &row);

    private:
      void
      put(const std::string &text);

      std::ofstream file;
      std::uint64_t bytes = 0; ///< written so far (rank 0)
    };
  } // namespace Output
} // namespace GrainShear

#endif
