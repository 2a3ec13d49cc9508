#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <grainshear/output/histories.h>

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace GrainShear
{
  namespace Output
  {
    std::vector<std::string>
    history_columns()
    {
      return {"step",
              "time_us",
              "normal_velocity_rear_m_per_s",
              "transverse_velocity_rear_m_per_s",
              "normal_free_surface_velocity_m_per_s",
              "transverse_free_surface_velocity_m_per_s",
              "interface_normal_traction_GPa",
              "interface_shear_traction_GPa",
              "kinetic_energy_J_per_m",
              "stored_energy_J_per_m",
              "boundary_work_J_per_m",
              "plastic_work_J_per_m",
              "heat_content_J_per_m",
              "energy_balance_error_J_per_m",
              "max_temperature_target_K",
              "max_temperature_specimen_K",
              "max_temperature_flyer_K",
              "max_plastic_strain_rate_target_per_s",
              "max_plastic_strain_rate_flyer_per_s",
              "cohesive_stored_energy_J_per_m",
              "cohesive_dissipated_energy_J_per_m",
              "grain_boundary_friction_work_J_per_m",
              "cracked_fraction_softening",
              "cracked_fraction_failed",
              "failed_facets",
              "contact_work_J_per_m",
              "contact_loss_J_per_m",
              "crack_contact_work_J_per_m",
              "crack_contact_loss_J_per_m",
              "contact_unconverged_steps",
              "contact_area_percent_target",
              "contact_normal_traction_GPa_target",
              "contact_shear_traction_GPa_target",
              "effective_friction_target",
              "sliding_um_target",
              "contact_area_percent_flyer",
              "contact_normal_traction_GPa_flyer",
              "contact_shear_traction_GPa_flyer",
              "effective_friction_flyer",
              "sliding_um_flyer",
              "half_kick_energy_J_per_m",
              "crack_face_depth_um",
              "min_shape_quality_target",
              "min_shape_quality_specimen",
              "min_shape_quality_flyer",
              "min_element_quality_target",
              "min_element_quality_specimen",
              "min_element_quality_flyer",
              "cells_target",
              "cells_specimen",
              "cells_flyer",
              "remeshing_energy_J_per_m",
              "thermal_expansion_work_J_per_m"};
    }

    std::vector<double>
    history_values(const HistoryRow &r)
    {
      // The free surface of an elastic far field moves at twice the particle
      // velocity of the incident wave (doc/model.md).
      return {double(r.step),
              1e6 * r.time,
              r.normal_velocity_rear,
              r.transverse_velocity_rear,
              2. * r.normal_velocity_rear,
              2. * r.transverse_velocity_rear,
              1e-9 * r.interface_normal_traction,
              1e-9 * r.interface_shear_traction,
              r.kinetic_energy,
              r.stored_energy,
              r.boundary_work,
              r.plastic_work,
              r.heat_content,
              r.energy_balance_error,
              r.max_temperature[0],
              r.max_temperature[1],
              r.max_temperature[2],
              r.max_plastic_strain_rate[0],
              r.max_plastic_strain_rate[2],
              r.cohesive_stored_energy,
              r.cohesive_dissipated_energy,
              r.grain_boundary_friction_work,
              r.cracked_fraction_softening,
              r.cracked_fraction_failed,
              double(r.n_failed_facets),
              r.contact_work,
              r.contact_loss,
              r.crack_contact_work,
              r.crack_contact_loss,
              double(r.contact_unconverged_steps),
              100. * r.contact[0].area_fraction,
              1e-9 * r.contact[0].normal_traction,
              1e-9 * r.contact[0].shear_traction,
              r.contact[0].friction_coefficient,
              1e6 * r.contact[0].sliding,
              100. * r.contact[1].area_fraction,
              1e-9 * r.contact[1].normal_traction,
              1e-9 * r.contact[1].shear_traction,
              r.contact[1].friction_coefficient,
              1e6 * r.contact[1].sliding,
              r.half_kick_energy,
              1e6 * r.crack_face_depth,
              r.min_shape_quality[0],
              r.min_shape_quality[1],
              r.min_shape_quality[2],
              r.min_element_quality[0],
              r.min_element_quality[1],
              r.min_element_quality[2],
              double(r.n_cells[0]),
              double(r.n_cells[1]),
              double(r.n_cells[2]),
              r.remeshing_energy,
              r.thermal_expansion_work};
    }

    HistoryWriter::HistoryWriter(const std::string &filename,
                                 const MPI_Comm     comm,
                                 const std::string &provenance)
    {
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      file.open(filename);
      AssertThrow(file,
                  dealii::ExcMessage("Cannot write the history file " +
                                     filename));
      std::string header;
      if (!provenance.empty())
        header = "# " + provenance + '\n';
      const auto columns = history_columns();
      for (unsigned int i = 0; i < columns.size(); ++i)
        header += (i ? "," : "") + columns[i];
      put(header + '\n');
    }

    HistoryWriter::HistoryWriter(const std::string  &filename,
                                 const MPI_Comm      comm,
                                 const std::uint64_t offset)
    {
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      std::error_code error;
      const auto size = std::filesystem::file_size(filename, error);
      AssertThrow(!error && size >= offset,
                  dealii::ExcMessage("The history file " + filename +
                                     " is shorter than when the checkpoint "
                                     "was written: cannot resume into it."));
      std::filesystem::resize_file(filename, offset, error);
      AssertThrow(!error,
                  dealii::ExcMessage("Cannot cut the history file " + filename +
                                     " back to the checkpoint (" +
                                     error.message() + ")."));
      file.open(filename, std::ios::app);
      AssertThrow(file,
                  dealii::ExcMessage("Cannot write the history file " +
                                     filename));
      bytes = offset;
    }

    std::uint64_t
    HistoryWriter::offset()
    {
      if (!file.is_open())
        return 0;
      file.flush();
      return bytes;
    }

    void
    HistoryWriter::write(const HistoryRow &row)
    {
      if (!file.is_open())
        return;
      const auto         values = history_values(row);
      std::ostringstream line;
      line << std::setprecision(10);
      for (unsigned int i = 0; i < values.size(); ++i)
        line << (i ? "," : "") << values[i];
      line << '\n';
      put(line.str());
    }

    void
    HistoryWriter::put(const std::string &text)
    {
      file << text << std::flush;
      bytes += text.size();
    }
  } // namespace Output
} // namespace GrainShear
