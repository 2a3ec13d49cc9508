#include <deal.II/base/exceptions.h>

#include <grainshear/output/run_summary.h>

#include <algorithm>
#include <cmath>
#include <iomanip>

namespace GrainShear
{
  namespace Output
  {
    void
    write_run_summary(std::ostream                  &out,
                      const std::vector<HistoryRow> &rows,
                      const RunFacts                &facts)
    {
      AssertThrow(!rows.empty(),
                  dealii::ExcMessage("write_run_summary: no history rows."));
      const HistoryRow &first = rows.front(), &last = rows.back();
      const double      E0 = first.kinetic_energy - first.half_kick_energy +
                        first.stored_energy + first.cohesive_stored_energy;
      // Percent of E0; an empty run (E0 = 0) reports absolute values.
      const double to_percent = E0 > 0 ? 100. / E0 : 1.;
      double max_error = 0, max_work = 0, max_excess = 0, max_crack_work = 0;
      for (const HistoryRow &r : rows)
        {
          max_error = std::max(max_error, std::abs(r.energy_balance_error));
          max_work  = std::max(max_work, r.contact_work);
          max_crack_work = std::max(max_crack_work, r.crack_contact_work);
          max_excess =
            std::max(max_excess,
                     r.kinetic_energy + r.stored_energy +
                       r.cohesive_stored_energy - E0 - r.boundary_work);
        }
      // Round-off of a sum of O(E0) terms is no creation of energy.
      const auto clean = [&](const double x) {
        return std::abs(x * to_percent) < 1e-9 ? 0. : x * to_percent;
      };
      out << std::setprecision(4);
      out << "status = "
          << (facts.stop_reason.empty() ? std::string("completed") :
                                          "stopped: " + facts.stop_reason)
          << '\n'
          << "steps = " << last.step << '\n'
          << "end time (us) = " << 1e6 * last.time << '\n'
          << "time step, reference mesh (ns) = "
          << 1e9 * facts.initial_time_step << '\n'
          << "time step, final (ns) = " << 1e9 * facts.final_time_step << '\n'
          << "rear normal velocity, final (m/s) = " << last.normal_velocity_rear
          << '\n'
          << "rear transverse velocity, final (m/s) = "
          << last.transverse_velocity_rear << '\n'
          << "E0 (J/m) = " << E0 << '\n'
          << "max |energy balance error| (% E0) = " << clean(max_error) << '\n'
          << "max (E_kin + E_stored - E0 - W_boundary) (% E0) = "
          << clean(max_excess) << '\n'
          << "max contact work (% E0) = " << clean(max_work) << '\n'
          << "contact work, final (% E0) = " << clean(last.contact_work) << '\n'
          << "contact loss, final (% E0) = " << clean(last.contact_loss) << '\n'
          << "contact unconverged steps = " << last.contact_unconverged_steps
          << '\n'
          << "plastic work, final (% E0) = " << clean(last.plastic_work) << '\n'
          << "cohesive dissipation, final (% E0) = "
          << clean(last.cohesive_dissipated_energy) << '\n'
          << "cracked fraction failed, final = " << last.cracked_fraction_failed
          << '\n'
          << "failed facets, final = " << last.n_failed_facets << '\n'
          << "max crack-face contact work (% E0) = " << clean(max_crack_work)
          << '\n'
          << "crack-face contact work, final (% E0) = "
          << clean(last.crack_contact_work) << '\n'
          << "crack-face contact loss, final (% E0) = "
          << clean(last.crack_contact_loss) << '\n'
          << "largest crack-face depth (um) = " << 1e6 * last.crack_face_depth
          << '\n';
      // Adapted meshes (Solver/Mesh refinement) only.
      const auto cells = [](const HistoryRow &r) {
        return r.n_cells[0] + r.n_cells[1] + r.n_cells[2];
      };
      unsigned int most_cells = 0;
      for (const HistoryRow &r : rows)
        most_cells = std::max(most_cells, cells(r));
      if (facts.adaptive_mesh || most_cells != cells(first) ||
          last.remeshing_energy != 0.)
        out << "cells, first / largest / final = " << cells(first) << " / "
            << most_cells << " / " << cells(last) << '\n'
            << "target cells, final = " << last.n_cells[0] << '\n'
            << "remeshing energy, final (% E0) = "
            << clean(last.remeshing_energy) << '\n';
      if (last.thermal_expansion_work != 0.)
        out << "thermal expansion work, final (% E0) = "
            << clean(last.thermal_expansion_work) << '\n';
      for (const auto &[name, value] : facts.more)
        out << name << " = " << value << '\n';
    }
  } // namespace Output
} // namespace GrainShear
