#ifndef grainshear_output_field_output_h
#define grainshear_output_field_output_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>

#include <grainshear/physics/state_records.h>

#include <string>
#include <utility>
#include <vector>

namespace GrainShear
{
  namespace Output
  {
    /// Subsection "Output": where, what and how often (paper units: µs).
    struct OutputParameters
    {
      std::string directory           = "output";
      double      history_interval_us = 0.002;
      double      field_interval_us   = 0.;
      std::string field_format        = "vtu";
      double      progress_interval_s = 10.;
      bool        print_timings       = true;
      std::string summary_file        = "summary.txt";
      /// Whether a run may go into a directory that holds an earlier run's
      /// output (whose files it then removes first).
      bool overwrite = false;
      /// Checkpoints (a whole state to resume from, grainshear --resume):
      /// every this much simulated time (µs) and/or wall time (minutes);
      /// 0 switches either off.
      double checkpoint_interval_us       = 0.;
      double checkpoint_wall_interval_min = 0.;
      /// Not a parameter: set by the driver, written as the first line of
      /// histories.csv ("# " + provenance): code version and revision, the
      /// parameter file and the hash of the parameters used.
      std::string provenance;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// A named per-cell quantity (indexed by active_cell_index) for the field
    /// files.
    using CellField = std::pair<std::string, dealii::Vector<float>>;

    /**
     * Writes the fields (displacement, velocity and per-cell data) as
     * VTU/PVTU pieces with a PVD index ("fields.pvd"), and/or one HDF5 file
     * per output time with an XDMF index ("fields.xdmf"), as chosen by
     * Output/Field format. Rank 0 writes the index files.
     */
    class FieldWriter
    {
    public:
      FieldWriter(const OutputParameters &parameters, const MPI_Comm comm);

      void
      write(
        const dealii::DoFHandler<2>                              &dof_handler,
        const dealii::LinearAlgebra::distributed::Vector<double> &displacement,
        const dealii::LinearAlgebra::distributed::Vector<double> &velocity,
        const dealii::DoFHandler<2> &temperature_dof_handler,
        const dealii::LinearAlgebra::distributed::Vector<double> &temperature,
        const std::vector<CellField>                             &cell_fields,
        const double                                              time,
        const dealii::LinearAlgebra::distributed::Vector<double> *contact =
          nullptr);

      /// Which files were written (the PVD and XDMF indices), for
      /// checkpoints: saved by rank 0, restored on every rank.
      void
      save_state(Physics::StateRecords &records) const;
      void
      load_state(const Physics::StateRecords &records);

    private:
      const OutputParameters                      parameters;
      const MPI_Comm                              comm;
      unsigned int                                counter = 0;
      std::vector<std::pair<double, std::string>> pvd_records;
      std::vector<dealii::XDMFEntry>              xdmf_entries;
    };
  } // namespace Output
} // namespace GrainShear

#endif
