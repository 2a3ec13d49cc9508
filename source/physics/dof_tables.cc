#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_tools.h>

#include <grainshear/physics/dof_tables.h>

#include <algorithm>

namespace GrainShear
{
  namespace Physics
  {
    DofTables::DofTables(const parallel::distributed::Triangulation<2> &tria,
                         const unsigned int                             n_components)
      : fe(FE_Q<2>(1), n_components)
      , dof_handler(tria)
      , n_components(n_components)
    {}

    void
    DofTables::reinit(const WeldPredicate &weld)
    {
      dof_handler.distribute_dofs(fe);
      locally_owned = dof_handler.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant);
      ghosts = locally_relevant;

      constraints.clear();
      constraints.reinit(locally_relevant);
      // Boundary ids 0 and 1 are x = 0 and x = L (Geometry::BoundaryId).
      std::vector<GridTools::PeriodicFacePair<DoFHandler<2>::cell_iterator>>
        pairs;
      GridTools::collect_periodic_faces(dof_handler, 0, 1, 0, pairs);
      if (weld)
        pairs.erase(std::remove_if(pairs.begin(),
                                   pairs.end(),
                                   [&](const auto &pair) {
                                     return !weld(pair.cell[0], pair.cell[1]);
                                   }),
                    pairs.end());
      DoFTools::make_periodicity_constraints<2, 2, double>(pairs, constraints);
      constraints.close();
      build_tables();
    }

    void
    DofTables::add_ghost_indices(
      const std::vector<types::global_dof_index> &extra)
    {
      IndexSet added(dof_handler.n_dofs());
      for (const auto i : extra)
        {
          const auto m = locally_relevant.is_element(i) ? master(i) : i;
          if (!locally_owned.is_element(m))
            added.add_index(m);
        }
      added.compress();
      ghosts.add_indices(added);
      build_tables();
    }

    void
    DofTables::build_tables()
    {
      partitioner = std::make_shared<Utilities::MPI::Partitioner>(
        locally_owned, ghosts, dof_handler.get_communicator());

      active_cells.clear();
      cell_indices.clear();
      std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            active_cells.push_back(cell);
            cell->get_dof_indices(dofs);
            std::array<unsigned int, 8> local{}; // 4 nodes x at most 2 components
            for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
              {
                const auto ci = fe.system_to_component_index(i);
                local[n_components * ci.second + ci.first] =
                  resolved_local_index(dofs[i]);
              }
            cell_indices.insert(cell_indices.end(),
                                local.begin(),
                                local.begin() + 4 * n_components);
          }
    }

    types::global_dof_index
    DofTables::master(const types::global_dof_index i) const
    {
      if (const auto *entries = constraints.get_constraint_entries(i))
        return (*entries)[0].first;
      return i;
    }

    unsigned int
    DofTables::resolved_local_index(const types::global_dof_index i) const
    {
      types::global_dof_index master = i;
      if (const auto *entries = constraints.get_constraint_entries(i))
        {
          AssertThrow(entries->size() == 1 &&
                        std::abs((*entries)[0].second - 1.) < 1e-12 &&
                        constraints.get_inhomogeneity(i) == 0.,
                      ExcMessage(
                        "DofTables supports only identity (periodic) "
                        "constraints; found a weighted constraint on DoF " +
                        std::to_string(i) + "."));
          master = (*entries)[0].first;
          AssertThrow(!constraints.is_constrained(master),
                      ExcMessage("Chained periodicity constraint on DoF " +
                                 std::to_string(i) + "."));
        }
      AssertThrow(ghosts.is_element(master) || locally_owned.is_element(master),
                  ExcMessage("DoF " + std::to_string(master) +
                             " is neither owned nor a ghost on this rank."));
      return partitioner->global_to_local(master);
    }

    void
    DofTables::initialize_vector(VectorType &v) const
    {
      v.reinit(partitioner);
    }

    void
    DofTables::distribute_slaves(VectorType &v) const
    {
      v.zero_out_ghost_values();
      constraints.distribute(v);
      v.update_ghost_values();
    }
  } // namespace Physics
} // namespace GrainShear
