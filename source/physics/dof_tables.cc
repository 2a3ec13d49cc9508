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
      // Hanging nodes first, then periodicity (as step-45): close() then
      // writes every constraint in terms of unconstrained DoFs.
      DoFTools::make_hanging_node_constraints(dof_handler, constraints);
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
      any_hanging = Utilities::MPI::max(hanging_dof.empty() ? 0u : 1u,
                                        dof_handler.get_communicator()) > 0;
    }

    namespace
    {
      /// An identity constraint x_i = x_m (periodicity), as opposed to a
      /// weighted one (a hanging node).
      bool
      is_identity(const AffineConstraints<double> &constraints,
                  const types::global_dof_index    i)
      {
        const auto *entries = constraints.get_constraint_entries(i);
        return entries != nullptr && entries->size() == 1 &&
               std::abs((*entries)[0].second - 1.) < 1e-12 &&
               constraints.get_inhomogeneity(i) == 0.;
      }
    } // namespace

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

      // The hanging DoFs the owned cells read, and their masters: the
      // masters lie on the coarse neighbour across the owned cell's face,
      // a ghost at worst, so they are local entries.
      hanging_dof.clear();
      hanging_begin.assign(1, 0);
      hanging_master.clear();
      hanging_weight.clear();
      hanging_flag.assign(partitioner->locally_owned_size() +
                            partitioner->n_ghost_indices(),
                          false);
      for (const auto &cell : active_cells)
        {
          cell->get_dof_indices(dofs);
          for (const auto i : dofs)
            {
              if (!constraints.is_constrained(i) || is_identity(constraints, i))
                continue;
              const unsigned int h = partitioner->global_to_local(i);
              if (hanging_flag[h])
                continue;
              hanging_flag[h] = true;
              hanging_dof.push_back(h);
              for (const auto &[m, w] : *constraints.get_constraint_entries(i))
                {
                  AssertThrow(ghosts.is_element(m) ||
                                locally_owned.is_element(m),
                              ExcMessage("The master DoF " + std::to_string(m) +
                                         " of hanging DoF " + std::to_string(i) +
                                         " is not a local entry."));
                  hanging_master.push_back(partitioner->global_to_local(m));
                  hanging_weight.push_back(w);
                }
              hanging_begin.push_back(hanging_master.size());
            }
        }
    }

    void
    DofTables::condense(VectorType &f) const
    {
      double *const x = f.begin();
      for (unsigned int i = 0; i < hanging_dof.size(); ++i)
        {
          const double value = x[hanging_dof[i]];
          for (unsigned int j = hanging_begin[i]; j < hanging_begin[i + 1]; ++j)
            x[hanging_master[j]] += hanging_weight[j] * value;
          x[hanging_dof[i]] = 0.;
        }
    }

    void
    DofTables::distribute_hanging(VectorType &v) const
    {
      double *const x = v.begin();
      for (unsigned int i = 0; i < hanging_dof.size(); ++i)
        {
          double value = 0.;
          for (unsigned int j = hanging_begin[i]; j < hanging_begin[i + 1]; ++j)
            value += hanging_weight[j] * x[hanging_master[j]];
          x[hanging_dof[i]] = value;
        }
    }

    bool
    DofTables::cell_reads_ghosts(const unsigned int k) const
    {
      const unsigned int n_owned = partitioner->locally_owned_size();
      for (unsigned int i = 0; i < 4 * n_components; ++i)
        {
          const unsigned int j = cell_indices[4 * n_components * k + i];
          if (j >= n_owned || hanging_flag[j])
            return true;
        }
      return false;
    }

    types::global_dof_index
    DofTables::master(const types::global_dof_index i) const
    {
      if (!constraints.is_constrained(i))
        return i;
      AssertThrow(is_identity(constraints, i),
                  ExcMessage("DoF " + std::to_string(i) +
                             " is a hanging node: a coupling beyond the cell "
                             "neighbourhood (contact surface, grain boundary) "
                             "cannot use it."));
      return (*constraints.get_constraint_entries(i))[0].first;
    }

    unsigned int
    DofTables::resolved_local_index(const types::global_dof_index i) const
    {
      types::global_dof_index master = i;
      if (is_identity(constraints, i))
        {
          master = (*constraints.get_constraint_entries(i))[0].first;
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

    void
    check_matching_numbering(const DofTables &vector, const DofTables &scalar)
    {
      AssertThrow(scalar.n_components == 1 &&
                    vector.dof_handler.n_dofs() ==
                      vector.n_components * scalar.dof_handler.n_dofs(),
                  ExcMessage("check_matching_numbering: the tables do not "
                             "belong to one triangulation."));
      for (unsigned int c = 0; c < vector.active_cells.size(); ++c)
        for (const unsigned int a : vector.active_cells[c]->vertex_indices())
          for (unsigned int k = 0; k < vector.n_components; ++k)
            AssertThrow(scalar_dof(vector.active_cells[c]->vertex_dof_index(a, k),
                                   vector.n_components) ==
                          scalar.active_cells[c]->vertex_dof_index(a, 0),
                        ExcMessage("The temperature DoFs are not numbered like "
                                   "the displacement DoFs; the interface "
                                   "conduction relies on it (scalar_dof())."));
    }
  } // namespace Physics
} // namespace GrainShear
