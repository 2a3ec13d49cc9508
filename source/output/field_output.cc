#include <deal.II/base/utilities.h>

#include <deal.II/numerics/data_out.h>
#include <grainshear/output/field_output.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/vector.hpp>

#include <sstream>
#include <grainshear/output/run_directory.h>

#include <filesystem>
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
      prm.add_parameter("Overwrite",
                        overwrite,
                        "false: refuse to run into a Directory that holds an "
                        "earlier run's output (histories.csv, the summary, "
                        "parameters.prm, field files, checkpoints). true: "
                        "remove those "
                        "files first, so no stale field file or history row "
                        "stays next to the new ones (other files are left).",
                        Patterns::Bool());
      prm.add_parameter("Checkpoint interval",
                        checkpoint_interval_us,
                        "Simulated time between checkpoints (µs): the whole "
                        "state, written into Directory/checkpoint-STEP/ (the "
                        "last two are kept), from which grainshear --resume "
                        "Directory continues the run, also on another number "
                        "of MPI ranks; 0: none.",
                        Patterns::Double(0.));
      prm.add_parameter("Checkpoint wall interval",
                        checkpoint_wall_interval_min,
                        "Wall-clock time between checkpoints (minutes), for "
                        "runs on machines that may be stopped; 0: none. With "
                        "both intervals set, either one triggers a checkpoint.",
                        Patterns::Double(0.));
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
          // Each piece, its record and the index written atomically (a
          // killed run leaves no truncated file under a final name): the
          // names of DataOut::write_vtu_with_pvtu_record.
          const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
          const unsigned int digits  = Utilities::needed_digits(n_ranks - 1);
          const std::string  stem =
            "fields_" + Utilities::int_to_string(counter, 5);
          const auto piece = [&](const unsigned int rank) {
            return stem + "." + Utilities::int_to_string(rank, digits) + ".vtu";
          };
          write_atomically(dir + "/" + piece(Utilities::MPI::this_mpi_process(comm)),
                           [&](std::ostream &out) { data_out.write_vtu(out); });
          // The record names the pieces only once all of them are there.
          MPI_Barrier(comm);
          const std::string pvtu = stem + ".pvtu";
          pvd_records.emplace_back(1e6 * time, pvtu);
          if (root)
            {
              std::vector<std::string> pieces;
              for (unsigned int r = 0; r < n_ranks; ++r)
                pieces.push_back(piece(r));
              write_atomically(dir + "/" + pvtu, [&](std::ostream &out) {
                data_out.write_pvtu_record(out, pieces);
              });
              write_atomically(dir + "/fields.pvd", [&](std::ostream &out) {
                DataOutBase::write_pvd_record(out, pvd_records);
              });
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
          // Written under .part names, renamed once complete (collective
          // writes: all ranks are done when the calls return).
          data_out.write_hdf5_parallel(filter, dir + "/" + h5 + ".part", comm);
          xdmf_entries.push_back(
            data_out.create_xdmf_entry(filter, h5, 1e6 * time, comm));
          data_out.write_xdmf_file(xdmf_entries,
                                   dir + "/fields.xdmf.part",
                                   comm);
          if (root)
            for (const std::string &name : {h5, std::string("fields.xdmf")})
              {
                std::error_code error;
                std::filesystem::rename(dir + "/" + name + ".part",
                                        dir + "/" + name,
                                        error);
                if (error)
                  throw OutputDirectoryError("Cannot rename " + dir + "/" +
                                             name + ".part (" +
                                             error.message() + ").");
              }
        }
      ++counter;
    }

    void
    FieldWriter::save_state(Physics::StateRecords &records) const
    {
      records.put_value("field outputs", counter);
      records.put_file_list("pvd", pvd_records);
      std::ostringstream                   bytes;
      boost::archive::binary_oarchive      archive(bytes);
      archive << xdmf_entries;
      records.put_value("xdmf", bytes.str());
    }

    void
    FieldWriter::load_state(const Physics::StateRecords &records)
    {
      counter     = records.get_value<unsigned int>("field outputs");
      pvd_records = records.get_file_list("pvd");
      std::istringstream              bytes(records.get_text("xdmf"));
      boost::archive::binary_iarchive archive(bytes);
      archive >> xdmf_entries;
    }
  } // namespace Output
} // namespace GrainShear
