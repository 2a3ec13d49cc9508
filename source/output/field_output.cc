#include <deal.II/base/utilities.h>

#include <deal.II/numerics/data_out.h>
#include <grainshear/output/field_output.h>

#include <fstream>

namespace GrainShear
{
  namespace Output
  {
    using namespace dealii;

    void
    OutputParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      prm.add_parameter(
        "Directory",
        directory,
        "Directory for histories.csv, the field files and a copy "
        "of the parameters used; created if missing.",
        Patterns::FileName(Patterns::FileName::output));
      prm.add_parameter("History interval",
                        history_interval_us,
                        "Time between rows of histories.csv (µs); a row is "
                        "written at the first step at or after each multiple.",
                        Patterns::Double(1e-9));
      prm.add_parameter("Field interval",
                        field_interval_us,
                        "Time between field outputs (µs); 0 writes the initial "
                        "and the final state only.",
                        Patterns::Double(0.));
      prm.add_parameter("Field format",
                        field_format,
                        "vtu: VTU pieces with PVTU and a PVD index; hdf5: one "
                        "HDF5 file per output time with an XDMF index (for "
                        "large runs); both; or none.",
                        Patterns::Selection("vtu|hdf5|both|none"));
      prm.add_parameter("Progress interval",
                        progress_interval_s,
                        "Wall-clock time between progress lines on screen (s); "
                        "0 switches them off.",
                        Patterns::Double(0.));
      prm.add_parameter("Print timings",
                        print_timings,
                        "Print the table of wall times per stage at the end.",
                        Patterns::Bool());
      prm.add_parameter("Summary file",
                        summary_file,
                        "Name, inside the output directory, of the run summary "
                        "written at the end: the figures of merit of the run "
                        "(final rear velocities, energy balance, contact work "
                        "and losses, damage), one 'name = value' per line, "
                        "four significant digits (for parameter sweeps and "
                        "the test suite); empty: none.",
                        Patterns::Anything());
      prm.leave_subsection();
    }

    FieldWriter::FieldWriter(const OutputParameters &parameters,
                             const MPI_Comm          comm)
      : parameters(parameters)
      , comm(comm)
    {}

    void
    FieldWriter::write(
      const DoFHandler<2>                              &dof_handler,
      const LinearAlgebra::distributed::Vector<double> &displacement,
      const LinearAlgebra::distributed::Vector<double> &velocity,
      const DoFHandler<2>                              &temperature_dof_handler,
      const LinearAlgebra::distributed::Vector<double> &temperature,
      const std::vector<CellField>                     &cell_fields,
      const double                                      time,
      const LinearAlgebra::distributed::Vector<double> *contact)
    {
      if (parameters.field_format == "none")
        return;
      DataOut<2> data_out;
      data_out.attach_dof_handler(dof_handler);
      const std::vector<
        DataComponentInterpretation::DataComponentInterpretation>
        vector_kind(2,
                    DataComponentInterpretation::component_is_part_of_vector);
      data_out.add_data_vector(displacement,
                               std::vector<std::string>(2, "displacement_m"),
                               DataOut<2>::type_dof_data,
                               vector_kind);
      data_out.add_data_vector(velocity,
                               std::vector<std::string>(2, "velocity_m_per_s"),
                               DataOut<2>::type_dof_data,
                               vector_kind);
      data_out.add_data_vector(temperature_dof_handler,
                               temperature,
                               "temperature_K");
      // Contact state in the displacement layout (ContactInterfaces::
      // status_field): x holds the status bits, y the nodal pressure.
      if (contact)
        data_out.add_data_vector(*contact,
                                 std::vector<std::string>{"contact_status",
                                                          "contact_pressure_Pa"},
                                 DataOut<2>::type_dof_data,
                                 std::vector<DataComponentInterpretation::
                                               DataComponentInterpretation>(
                                   2,
                                   DataComponentInterpretation::
                                     component_is_scalar));
      for (const auto &field : cell_fields)
        data_out.add_data_vector(field.second,
                                 field.first,
                                 DataOut<2>::type_cell_data);
      data_out.build_patches();

      const bool         root = Utilities::MPI::this_mpi_process(comm) == 0;
      const std::string &dir  = parameters.directory;
      if (parameters.field_format == "vtu" || parameters.field_format == "both")
        {
          const std::string pvtu = data_out.write_vtu_with_pvtu_record(
            dir + "/", "fields", counter, comm, 5);
          pvd_records.emplace_back(1e6 * time, pvtu);
          if (root)
            {
              std::ofstream pvd(dir + "/fields.pvd");
              DataOutBase::write_pvd_record(pvd, pvd_records);
            }
        }
      if (parameters.field_format == "hdf5" ||
          parameters.field_format == "both")
        {
          DataOutBase::DataOutFilter filter(
            DataOutBase::DataOutFilterFlags(/*filter_duplicate_vertices=*/false,
                                            /*xdmf_hdf5_output=*/true));
          data_out.write_filtered_data(filter);
          const std::string h5 =
            "fields_" + Utilities::int_to_string(counter, 5) + ".h5";
          data_out.write_hdf5_parallel(filter, dir + "/" + h5, comm);
          xdmf_entries.push_back(
            data_out.create_xdmf_entry(filter, h5, 1e6 * time, comm));
          data_out.write_xdmf_file(xdmf_entries, dir + "/fields.xdmf", comm);
        }
      ++counter;
    }
  } // namespace Output
} // namespace GrainShear
