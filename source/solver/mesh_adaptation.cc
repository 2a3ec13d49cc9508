// The time loop's mesh changes (TimeLoop::adapt_mesh()): flag, save the
// state, refine and coarsen, rebuild the offline data, restore the state.
// doc/adaptivity.md describes the choices.

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/cell_data_transfer.templates.h>
#include <deal.II/distributed/solution_transfer.h>
#include <grainshear/geometry/polycrystal.h>
#include <grainshear/geometry/stack.h>
#include <grainshear/physics/history_transfer.h>
#include <grainshear/physics/lumped_mass.h>
#include <grainshear/solver/time_loop.h>

#include <iomanip>
#include <limits>
#include <sstream>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    double
    quad_size(const std::array<Point<2>, 4> &x)
    {
      // deal.II vertex order: edges 0-1, 1-3, 3-2, 2-0.
      return 0.25 * (x[0].distance(x[1]) + x[1].distance(x[3]) +
                     x[3].distance(x[2]) + x[2].distance(x[0]));
    }

    double
    TimeLoop::target_size(const unsigned int c) const
    {
      const auto             &cell = dofs.active_cells[c];
      std::array<Point<2>, 4> x;
      for (unsigned int a = 0; a < 4; ++a)
        x[a] = cell->vertex(a);
      const double initial_size = quad_size(x) * double(1u << cell->level());
      if (cell->material_id() == Geometry::Body::specimen)
        return initial_size;
      return run_parameters.mesh_refinement.target_size(
        bulk.cell_plastic_work_rate(c), initial_size);
    }

    std::array<Point<2>, 4>
    TimeLoop::current_vertices(const unsigned int c) const
    {
      const auto             &cell = dofs.active_cells[c];
      std::array<Point<2>, 4> x;
      for (unsigned int a = 0; a < 4; ++a)
        {
          x[a] = cell->vertex(a);
          for (unsigned int d = 0; d < 2; ++d)
            x[a][d] += u.local_element(dofs.index(c, a, d));
        }
      return x;
    }

    bool
    TimeLoop::refinement_reaches_specimen(const unsigned int c) const
    {
      // Across a bonded interface p4est keeps neighbours within one level
      // (also at vertices), and the specimen stays at level 0: a cell of
      // level l may be refined only if its children, of level l + 1, keep
      // the bands of levels 1 ... l in between, of widths h_0/2, h_0/4 ...:
      // a distance from the interface of at least h_0 (1 − 2^−l).
      const auto &cell  = dofs.active_cells[c];
      const int   level = cell->level();
      if (level == 0)
        return false;
      const std::vector<double> interfaces = interface_heights("bonded");
      std::array<Point<2>, 4> x;
      for (unsigned int a = 0; a < 4; ++a)
        x[a] = cell->vertex(a);
      const double initial_size = quad_size(x) * double(1u << level);
      const double needed = initial_size * (1. - std::pow(0.5, level)) -
                            1e-6 * initial_size;
      for (const double y : interfaces)
        for (const auto &p : x)
          if (std::abs(p[1] - y) < needed)
            return true;
      return false;
    }

    std::vector<double>
    TimeLoop::interface_heights(const std::string &kind) const
    {
      const auto         &stack = run_parameters.stack;
      std::vector<double> heights;
      if (stack.target_interface == kind)
        heights.push_back(1e-6 * stack.anvil_height_um);
      if (stack.with_flyer && stack.flyer_interface == kind)
        heights.push_back(
          1e-6 * (stack.anvil_height_um + stack.specimen_height_um + stack.gap_um));
      return heights;
    }

    bool
    TimeLoop::in_surface_layer(const unsigned int c) const
    {
      const double layer = 1e-6 * run_parameters.mesh_refinement.surface_layer_um;
      if (!(layer > 0))
        return false;
      const auto &cell = dofs.active_cells[c];
      for (const double y : interface_heights("contact"))
        for (unsigned int a = 0; a < 4; ++a)
          if (std::abs(cell->vertex(a)[1] - y) < layer)
            return true;
      return false;
    }

    void
    TimeLoop::refine_surface_layer()
    {
      const auto &prm = run_parameters.mesh_refinement;
      if (!prm.enabled || !(prm.surface_layer_um > 0))
        return;
      for (unsigned int l = 0; l < prm.max_levels; ++l)
        adapt_mesh();
      pcout << "Surface layer of " << prm.surface_layer_um << " um refined to "
            << prm.max_levels
            << " levels: " << triangulation.n_global_active_cells()
            << " cells, time step " << 1e9 * stable_step.dt << " ns"
            << std::endl;
    }

    double
    TimeLoop::mechanical_energy() const
    {
      double local = stored_energy - half_kick_energy;
      for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
        local +=
          0.5 * mass.local_element(i) * v.local_element(i) * v.local_element(i);
      if (with_cohesive)
        local += cohesive_sums.stored_energy;
      return Utilities::MPI::sum(local, comm);
    }

    double
    TimeLoop::coarsening_strain_error(
      const unsigned int               c,
      const std::vector<unsigned int> &owned_index) const
    {
      // The family of cell c: the parent's corners are the children's
      // corners of the same number; the other 5 nodes are what coarsening
      // removes, and their displacements must lie on the parent's bilinear
      // interpolant for the coarse cell to have the children's strain.
      const auto parent = dofs.active_cells[c]->parent();
      std::array<unsigned int, 4> child_cell;
      for (unsigned int i = 0; i < 4; ++i)
        {
          const auto child = parent->child(i);
          if (!child->is_active() || !child->is_locally_owned())
            return std::numeric_limits<double>::infinity();
          child_cell[i] = owned_index[child->active_cell_index()];
        }
      const auto value = [&](const unsigned int k,
                             const unsigned int a,
                             const unsigned int d) {
        return u.local_element(dofs.index(k, a, d));
      };
      double largest = 0;
      for (unsigned int i = 0; i < 4; ++i)
        for (unsigned int a = 0; a < 4; ++a)
          {
            const double xi  = 0.5 * ((i % 2) + (a % 2));
            const double eta = 0.5 * ((i / 2) + (a / 2));
            for (unsigned int d = 0; d < 2; ++d)
              {
                double interpolant = 0;
                for (unsigned int b = 0; b < 4; ++b)
                  interpolant += ((b % 2) ? xi : 1. - xi) *
                                 ((b / 2) ? eta : 1. - eta) *
                                 value(child_cell[b], b, d);
                largest = std::max(largest,
                                   std::abs(value(child_cell[i], a, d) -
                                            interpolant));
              }
          }
      std::array<Point<2>, 4> x;
      for (unsigned int b = 0; b < 4; ++b)
        x[b] = parent->vertex(b);
      return largest / quad_size(x);
    }

    bool
    TimeLoop::adapt_mesh()
    {
      const auto &prm = run_parameters.mesh_refinement;
      u.update_ghost_values();
      dofs.distribute_hanging(u);
      std::vector<unsigned int> owned_index(triangulation.n_active_cells(),
                                            numbers::invalid_unsigned_int);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        owned_index[dofs.active_cells[c]->active_cell_index()] = c;
      return adapt_mesh([&](const unsigned int c) {
        const auto &cell = dofs.active_cells[c];
        if (cell->material_id() == Geometry::Body::specimen)
          return RefinementDecision::keep;
        if (in_surface_layer(c))
          return cell->level() < int(prm.max_levels) ?
                   RefinementDecision::refine :
                   RefinementDecision::keep;
        const auto decision = refinement_decision(prm,
                                                  quad_size(current_vertices(c)),
                                                  target_size(c),
                                                  cell->level());
        if (decision == RefinementDecision::coarsen &&
            coarsening_strain_error(c, owned_index) >
              prm.coarsening_strain_tolerance)
          return RefinementDecision::keep;
        return decision;
      });
    }

    namespace
    {
      /// One rank's saved sections, as bytes (for an all-gather).
      std::string
      to_bytes(const Physics::StateRecords &records)
      {
        std::ostringstream out(std::ios::binary);
        records.write(out);
        return out.str();
      }
    } // namespace

    bool
    TimeLoop::adapt_mesh(
      const std::function<RefinementDecision(unsigned int)> &decide)
    {
      TimerOutput::Scope scope(timer, "Mesh - adaptation");
      const auto        &prm = run_parameters.mesh_refinement;

      // Refinement keeps the discrete body: new vertices at the midpoints
      // of the straight reference edges, not on the charts of the rough
      // surfaces (which would move material in or out, kink the current
      // surface by the chart's sagitta and make the contact push it back;
      // the profiles are given at the initial surface nodes anyway).
      triangulation.set_all_manifold_ids(numbers::flat_manifold_id);

      // 1. Flags. The ceramic never changes: its grain boundaries, their
      // facets and strengths stay as they are (and their keys with them).
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        {
          const auto &cell = dofs.active_cells[c];
          if (cell->material_id() == Geometry::Body::specimen)
            continue;
          const RefinementDecision d = decide(c);
          if (d == RefinementDecision::refine &&
              cell->level() < int(prm.max_levels) &&
              !refinement_reaches_specimen(c))
            cell->set_refine_flag();
          else if (d == RefinementDecision::coarsen && cell->level() > 0)
            cell->set_coarsen_flag();
        }
      triangulation.prepare_coarsening_and_refinement();
      // p4est's 2:1 balance may ask for more: it must never reach the
      // specimen (its mesh is fixed) beyond the cells next to it.
      unsigned int n_flagged[3] = {0, 0, 0}; // refined, coarsened, specimen
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            if (cell->refine_flag_set())
              ++n_flagged[cell->material_id() == Geometry::Body::specimen ? 2 : 0];
            else if (cell->coarsen_flag_set())
              ++n_flagged[1];
          }
      Utilities::MPI::sum(ArrayView<const unsigned int>(n_flagged, 3),
                          comm,
                          ArrayView<unsigned int>(n_flagged, 3));
      AssertThrow(n_flagged[2] == 0,
                  ExcMessage("Mesh refinement: the 2:1 balance would refine " +
                             std::to_string(n_flagged[2]) +
                             " specimen cells, whose mesh must not change."));
      if (n_flagged[0] + n_flagged[1] == 0)
        return false;

      const double                   energy_before = mechanical_energy();
      const types::global_cell_index cells_before =
        triangulation.n_global_active_cells();

      // 2. Save the state. Nodal fields with their periodic slaves and
      // hanging nodes current (the transfer reads every DoF of a cell).
      dofs.distribute_slaves(u);
      dofs.distribute_slaves(v);
      temperature_dofs.distribute_slaves(temperature);
      parallel::distributed::SolutionTransfer<2, VectorType> nodal_transfer(
        dofs.dof_handler);
      parallel::distributed::SolutionTransfer<2, VectorType>
        temperature_transfer(temperature_dofs.dof_handler);
      nodal_transfer.prepare_for_coarsening_and_refinement(
        std::vector<const VectorType *>{&u, &v});
      temperature_transfer.prepare_for_coarsening_and_refinement(temperature);

      // Quadrature-point history: physics/history_transfer.h.
      using Records = std::vector<std::vector<double>>;
      Records records(triangulation.n_active_cells());
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        records[dofs.active_cells[c]->active_cell_index()] = bulk.cell_record(c);
      parallel::distributed::CellDataTransfer<2, 2, Records> history_transfer(
        triangulation,
        /*transfer_variable_size_data=*/true,
        [](const Triangulation<2>::cell_iterator &,
           const std::vector<double> &parent) {
          return Physics::HistoryTransfer::refine(parent);
        },
        [](const Triangulation<2>::cell_iterator &,
           const Records &children) {
          return Physics::HistoryTransfer::coarsen(children);
        });
      history_transfer.prepare_for_coarsening_and_refinement(records);

      // Velocities: interpolated where cells persist or refine (which keeps
      // the momentum of a parallelogram exactly), but by momentum where
      // cells coarsen (physics/history_transfer.h): the cells' nodal
      // momenta follow the cells, refined children get none (an empty
      // record: they take the interpolation).
      Records momenta(triangulation.n_active_cells());
      {
        const auto masses = Physics::cell_lumped_masses(dofs, density_of_cell);
        for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
          {
            auto &p = momenta[dofs.active_cells[c]->active_cell_index()];
            p.resize(8);
            for (unsigned int a = 0; a < 4; ++a)
              for (unsigned int d = 0; d < 2; ++d)
                p[2 * a + d] =
                  masses[4 * c + a] * v.local_element(dofs.index(c, a, d));
          }
      }
      parallel::distributed::CellDataTransfer<2, 2, Records> momentum_transfer(
        triangulation,
        /*transfer_variable_size_data=*/true,
        [](const Triangulation<2>::cell_iterator &, const std::vector<double> &) {
          return Records(4);
        },
        [](const Triangulation<2>::cell_iterator &, const Records &children) {
          return Physics::HistoryTransfer::coarsen_momenta(children);
        });
      momentum_transfer.prepare_for_coarsening_and_refinement(momenta);

      // The couplings' states are keyed independently of the partition
      // (facets, sums): every rank gets every rank's pieces, as a
      // checkpoint read back on the same ranks would.
      const auto couplings = coupling_states();
      std::vector<Physics::StateRecords> restored;
      const unsigned int rank    = Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
      for (const auto &coupling : couplings)
        {
          Physics::StateRecords state;
          state.name = coupling.name;
          coupling.save(state);
          const auto all = Utilities::MPI::all_gather(comm, to_bytes(state));
          std::vector<Physics::StateRecords> pieces(all.size());
          for (unsigned int r = 0; r < all.size(); ++r)
            {
              std::istringstream in(all[r], std::ios::binary);
              pieces[r].read(in, coupling.name + " (mesh change)");
            }
          restored.push_back(
            Physics::StateRecords::merge(pieces, rank, n_ranks, coupling.name));
        }

      // 3. Refine, coarsen and repartition, a plastic steel cell weighing
      // more than an elastic one.
      std::vector<double> weight_of_cell(triangulation.n_active_cells(), 1.);
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        if (dofs.active_cells[c]->material_id() != Geometry::Body::specimen &&
            bulk.max_plastic_strain_rate(c) > 0.)
          weight_of_cell[dofs.active_cells[c]->active_cell_index()] =
            prm.plastic_cell_weight;
      const boost::signals2::scoped_connection weights =
        triangulation.signals.weight.connect(
          [&](const Triangulation<2>::cell_iterator &cell,
              const Triangulation<2>::CellStatus     status) -> unsigned int {
            const auto active =
              (status == Triangulation<2>::CELL_COARSEN) ? cell->child(0) : cell;
            return std::lround(1000. *
                               weight_of_cell[active->active_cell_index()]);
          });
      triangulation.execute_coarsening_and_refinement();

      // 4. The offline data of the new mesh, then the state into it.
      {
        TimerOutput::Scope inner(timer, "Mesh - offline data of a new mesh");
        setup_offline_data();
      }
      for (VectorType *field : {&u, &v})
        field->zero_out_ghost_values();
      std::vector<VectorType *> nodal{&u, &v};
      nodal_transfer.interpolate(nodal);
      temperature.zero_out_ghost_values();
      temperature_transfer.interpolate(temperature);
      for (VectorType *field : {&u, &v})
        {
          field->update_ghost_values();
          dofs.distribute_hanging(*field);
        }
      temperature.update_ghost_values();
      temperature_dofs.distribute_hanging(temperature);

      momenta.assign(triangulation.n_active_cells(), {});
      momentum_transfer.unpack(momenta);
      {
        const auto masses = Physics::cell_lumped_masses(dofs, density_of_cell);
        std::vector<double> cell_momentum(8 * dofs.active_cells.size());
        for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
          {
            const auto &p = momenta[dofs.active_cells[c]->active_cell_index()];
            for (unsigned int a = 0; a < 4; ++a)
              for (unsigned int d = 0; d < 2; ++d)
                cell_momentum[8 * c + 2 * a + d] =
                  p.empty() ? masses[4 * c + a] *
                                v.local_element(dofs.index(c, a, d)) :
                              p[2 * a + d];
          }
        Physics::velocity_from_cell_momenta(dofs, cell_momentum, mass, v);
      }

      records.assign(triangulation.n_active_cells(), {});
      history_transfer.unpack(records);
      const auto restore_history = [&]() {
        for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
          bulk.set_cell_record(
            c, records[dofs.active_cells[c]->active_cell_index()]);
      };
      restore_history();
      for (unsigned int i = 0; i < couplings.size(); ++i)
        couplings[i].load(restored[i]);

      // The forces of the new mesh at the same instant: no time passes, so
      // the laws answer elastically from their history (Δt = 0), which the
      // evaluation must not overwrite (its ε̇^p, Ẇ^p would read 0).
      // The last half kick's energy (the kinetic energy's correction term)
      // stays what the step made it: recomputing it as ½ m |½Δt f/m|² of
      // the new forces would count the nodes a contact holds against their
      // force (which the step's own value leaves out) and book that as a
      // loss of the mesh change.
      const double half_kick_before = half_kick_energy;
      compute_internal_forces(0.);
      restore_history();
      half_kick_energy = half_kick_before;

      // The step of the new mesh (setup_offline_data() took the reference
      // one), in the current configuration.
      initial_time_step = stable_step.dt;
      update_time_step();

      const double change = mechanical_energy() - energy_before;
      remeshing_energy += change;
      pcout << "Mesh at t = " << std::setprecision(4) << 1e6 * current_time
              << " us (step " << step << "): " << n_flagged[0]
              << " cells refined, " << n_flagged[1] << " coarsened, "
              << cells_before << " -> " << triangulation.n_global_active_cells()
              << " cells; dt " << 1e9 * stable_step.dt
              << " ns; energy change " << std::setprecision(3) << change
              << " J/m" << std::endl;
      return true;
    }
  } // namespace Solver
} // namespace GrainShear
