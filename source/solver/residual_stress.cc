#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <grainshear/solver/residual_stress.h>

#include <cmath>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    void
    ResidualStressParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Solver");
      prm.enter_subsection("Residual stress");
      prm.add_parameter(
        "Enabled",
        enabled,
        "Start the impact run from the residual thermal stresses of the "
        "specimen (paper Sec. 1, item 4; doc/residual_stress.md): the grains "
        "are cooled from Stress-free temperature to Physics/Heat/Initial "
        "temperature with their anisotropic expansion (Materials/Ceramic/"
        "Thermal expansion a, c) and intact grain boundaries, and the "
        "quasi-static equilibrium is solved (CG with algebraic multigrid) "
        "before the first step. Needs anisotropic grains and contact at the "
        "specimen's interfaces (the specimen is cooled on its own).",
        Patterns::Bool());
      prm.add_parameter(
        "Stress-free temperature",
        stress_free_temperature,
        "T_sf (K): the temperature below which the grains no longer relax "
        "by creep after sintering, where the specimen is stress free.",
        Patterns::Double(0.));
      prm.add_parameter(
        "Tie stiffness factor",
        tie_stiffness_factor,
        "With Materials/Grain boundaries/Activation = extrinsic: the "
        "stiffness of a tied grain-boundary point in the static problem, "
        "as a multiple of E/l (E the grain boundaries' Young's modulus, l "
        "the facet length); the residual state is that of rigid ties to "
        "about 1/factor (the rms stress of the 2 um test specimen moves by "
        "0.07 % from 100 to 1000). Stiffer springs cost CG iterations where "
        "the partition cuts grain boundaries (there 75 on 1 rank and 146 on "
        "2 at 100, 21 and 469 at 1000). Intrinsic boundaries use their own "
        "initial stiffness.",
        Patterns::Double(1.));
      prm.add_parameter("Tolerance",
                        tolerance,
                        "CG stops when the residual is below this fraction "
                        "of the norm of the thermal load.",
                        Patterns::Double(1e-15, 1e-2));
      prm.add_parameter("Maximum iterations",
                        max_iterations,
                        "CG iterations allowed per solve; more is an error.",
                        Patterns::Integer(1));
      prm.add_parameter(
        "Release rounds",
        release_rounds,
        "Solves at most: after each, the grain boundaries whose effective "
        "traction reaches their strength T_max are released (they carry "
        "compression only) and the equilibrium is solved again. 1: report "
        "the overloaded boundaries without releasing them.",
        Patterns::Integer(1));
      prm.leave_subsection();
      prm.leave_subsection();
    }

    namespace
    {
      /// Strain (xx, yy, 2 xy) of shape function i of an FESystem of two
      /// FE_Q components with gradient g.
      std::array<double, 3>
      shape_strain(const unsigned int component, const Tensor<1, 2> &g)
      {
        return component == 0 ? std::array<double, 3>{{g[0], 0., g[1]}} :
                                std::array<double, 3>{{0., g[1], g[0]}};
      }

      /// Per spring point, what the rounds track.
      struct PointState
      {
        bool   released    = false;
        bool   closed      = false; ///< released and its jump closes
        double normal_jump = 0.;
      };

      /// The 8 x 8 stiffness of one Lobatto point e of facet @p r with
      /// stiffnesses (kn, kt): w gᵀ Q g, g = (−N of side 0, +N of side 1).
      FullMatrix<double>
      point_matrix(const Physics::CohesiveForce::FacetRecord &r,
                   const unsigned int                         e,
                   const double                               kn,
                   const double                               kt)
      {
        const Tensor<1, 2> n = r.normal;
        const Tensor<1, 2> t({-n[1], n[0]});
        const double       w = 0.5 * r.length;
        double             Q[2][2];
        for (unsigned int i = 0; i < 2; ++i)
          for (unsigned int j = 0; j < 2; ++j)
            Q[i][j] = kn * n[i] * n[j] + kt * t[i] * t[j];
        FullMatrix<double> K(8, 8);
        for (unsigned int s = 0; s < 2; ++s)
          for (unsigned int a = 0; a < 2; ++a)
            for (unsigned int i = 0; i < 2; ++i)
              for (unsigned int s2 = 0; s2 < 2; ++s2)
                for (unsigned int b = 0; b < 2; ++b)
                  for (unsigned int j = 0; j < 2; ++j)
                    {
                      const double g = (s == 0 ? -1. : 1.) * r.shape[e][s][a];
                      const double g2 =
                        (s2 == 0 ? -1. : 1.) * r.shape[e][s2][b];
                      K(4 * s + 2 * a + i, 4 * s2 + 2 * b + j) =
                        w * g * g2 * Q[i][j];
                    }
        return K;
      }

      std::vector<types::global_dof_index>
      facet_dofs(const Physics::CohesiveForce::FacetRecord &r)
      {
        std::vector<types::global_dof_index> d(8);
        for (unsigned int s = 0; s < 2; ++s)
          for (unsigned int a = 0; a < 2; ++a)
            for (unsigned int i = 0; i < 2; ++i)
              d[4 * s + 2 * a + i] = r.dofs[s][a][i];
        return d;
      }
    } // namespace

    std::vector<types::global_dof_index>
    translation_pin(const Physics::DofTables &dofs,
                    const std::vector<bool>  &in_body)
    {
      const MPI_Comm          comm   = dofs.dof_handler.get_communicator();
      types::global_dof_index best_x = numbers::invalid_dof_index,
                              best_y = numbers::invalid_dof_index;
      for (unsigned int c = 0; c < dofs.active_cells.size(); ++c)
        if (in_body[c])
          for (const unsigned int v : dofs.active_cells[c]->vertex_indices())
            {
              const auto x = dofs.active_cells[c]->vertex_dof_index(v, 0);
              const auto y = dofs.active_cells[c]->vertex_dof_index(v, 1);
              if (dofs.constraints.is_constrained(x) ||
                  dofs.constraints.is_constrained(y))
                continue;
              if (x < best_x)
                {
                  best_x = x;
                  best_y = y;
                }
            }
      const auto global_x = Utilities::MPI::min(best_x, comm);
      AssertThrow(global_x != numbers::invalid_dof_index,
                  ExcMessage("Residual stress: the body has no node to hold."));
      const auto global_y = Utilities::MPI::min(
        best_x == global_x ? best_y : numbers::invalid_dof_index, comm);
      return {global_x, global_y};
    }

    ResidualStressReport
    solve_residual_stress(
      const Physics::DofTables                             &dofs,
      const std::vector<Materials::PlaneStrainStiffness>   &stiffness,
      const std::vector<Materials::PlaneStrainEigenstress> &eigenstress,
      const std::vector<bool>                              &in_body,
      const std::vector<types::global_dof_index>           &fixed_dofs,
      const GrainBoundarySprings                           *springs,
      const ResidualStressParameters                       &parameters,
      Physics::VectorType                                  &u)
    {
      const MPI_Comm     comm    = dofs.dof_handler.get_communicator();
      const unsigned int n_cells = dofs.active_cells.size();
      AssertThrow(stiffness.size() == n_cells &&
                    eigenstress.size() == n_cells && in_body.size() == n_cells,
                  ExcMessage("solve_residual_stress: one stiffness, "
                             "eigenstress and flag per owned cell."));

      // u = 0 outside the body and at the fixed DoFs; periodicity as in
      // the dynamic run.
      AffineConstraints<double>            constraints(dofs.ghosts);
      std::vector<types::global_dof_index> cell_dofs(dofs.fe.n_dofs_per_cell());
      for (unsigned int c = 0; c < n_cells; ++c)
        if (!in_body[c])
          {
            dofs.active_cells[c]->get_dof_indices(cell_dofs);
            for (const auto i : cell_dofs)
              if (!dofs.constraints.is_constrained(i) &&
                  !constraints.is_constrained(i))
                constraints.add_line(i);
          }
      for (const auto i : fixed_dofs)
        if (dofs.ghosts.is_element(i) && !dofs.constraints.is_constrained(i) &&
            !constraints.is_constrained(i))
          constraints.add_line(i);
      constraints.merge(
        dofs.constraints,
        AffineConstraints<double>::MergeConflictBehavior::left_object_wins,
        true);
      constraints.close();

      // Sparsity: cells and grain-boundary springs (their rows may belong
      // to other ranks: the pattern is distributed to the owners).
      DynamicSparsityPattern dsp(dofs.ghosts);
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          dofs.active_cells[c]->get_dof_indices(cell_dofs);
          constraints.add_entries_local_to_global(cell_dofs, dsp, false);
        }
      const unsigned int n_local_facets = springs ? springs->facets->size() : 0;
      for (unsigned int k = 0; k < n_local_facets; ++k)
        constraints.add_entries_local_to_global(
          facet_dofs((*springs->facets)[k]), dsp, false);
      SparsityTools::distribute_sparsity_pattern(dsp,
                                                 dofs.locally_owned,
                                                 comm,
                                                 dofs.ghosts);

      TrilinosWrappers::SparseMatrix matrix;
      TrilinosWrappers::MPI::Vector  rhs(dofs.locally_owned, comm);
      TrilinosWrappers::MPI::Vector  solution(dofs.locally_owned, comm);
      TrilinosWrappers::MPI::Vector  ghosted(dofs.locally_owned,
                                            dofs.ghosts,
                                            comm);

      const QGauss<2>           quadrature(2);
      FEValues<2>               fe_values(dofs.fe,
                            quadrature,
                            update_gradients | update_JxW_values);
      const unsigned int        n_dofs = dofs.fe.n_dofs_per_cell();
      std::vector<unsigned int> component(n_dofs);
      for (unsigned int i = 0; i < n_dofs; ++i)
        component[i] = dofs.fe.system_to_component_index(i).first;

      std::vector<PointState> points(2 * n_local_facets);
      ResidualStressReport    report;

      for (unsigned int round = 0; round < parameters.release_rounds; ++round)
        {
          matrix.reinit(dofs.locally_owned, dofs.locally_owned, dsp, comm);
          rhs = 0.;
          FullMatrix<double> cell_matrix(n_dofs, n_dofs);
          Vector<double>     cell_rhs(n_dofs);
          for (unsigned int c = 0; c < n_cells; ++c)
            {
              const auto &cell = dofs.active_cells[c];
              fe_values.reinit(cell);
              cell->get_dof_indices(cell_dofs);
              const auto &D = stiffness[c].in_plane;
              const auto &s = eigenstress[c].in_plane;
              cell_matrix   = 0.;
              cell_rhs      = 0.;
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const auto bi = shape_strain(
                      component[i],
                      fe_values.shape_grad_component(i, q, component[i]));
                    const double JxW = fe_values.JxW(q);
                    cell_rhs(i) +=
                      (bi[0] * s[0] + bi[1] * s[1] + bi[2] * s[2]) * JxW;
                    for (unsigned int j = 0; j < n_dofs; ++j)
                      {
                        const auto bj = shape_strain(
                          component[j],
                          fe_values.shape_grad_component(j, q, component[j]));
                        double sum = 0.;
                        for (unsigned int a = 0; a < 3; ++a)
                          for (unsigned int b = 0; b < 3; ++b)
                            sum += bi[a] * D[a][b] * bj[b];
                        cell_matrix(i, j) += sum * JxW;
                      }
                  }
              constraints.distribute_local_to_global(
                cell_matrix, cell_rhs, cell_dofs, matrix, rhs);
            }
          for (unsigned int k = 0; k < n_local_facets; ++k)
            for (unsigned int e = 0; e < 2; ++e)
              {
                const PointState &p  = points[2 * k + e];
                const auto       &kk = springs->stiffness[k];
                const double kn = (!p.released || p.closed) ? kk.normal : 0.;
                const double kt = p.released ? 0. : kk.tangential;
                constraints.distribute_local_to_global(
                  point_matrix((*springs->facets)[k], e, kn, kt),
                  facet_dofs((*springs->facets)[k]),
                  matrix);
              }
          matrix.compress(VectorOperation::add);
          rhs.compress(VectorOperation::add);
          report.load_norm = rhs.l2_norm();

          TrilinosWrappers::PreconditionAMG                 amg;
          TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
          amg_data.elliptic              = true;
          amg_data.higher_order_elements = false;
          amg_data.smoother_sweeps       = 2;
          amg_data.aggregation_threshold = 0.02;
          DoFTools::extract_constant_modes(dofs.dof_handler,
                                           ComponentMask(2, true),
                                           amg_data.constant_modes);
          amg.initialize(matrix, amg_data);

          SolverControl control(parameters.max_iterations,
                                parameters.tolerance *
                                  std::max(report.load_norm, 1e-300));
          SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
          solution = 0.;
          try
            {
              if (report.load_norm > 0.)
                cg.solve(matrix, solution, rhs, amg);
            }
          catch (const SolverControl::NoConvergence &e)
            {
              AssertThrow(false,
                          ExcMessage(
                            "Solver/Residual stress: CG did not converge in " +
                            std::to_string(e.last_step) +
                            " iterations (Maximum iterations); residual " +
                            std::to_string(e.last_residual / report.load_norm) +
                            " of the load."));
            }
          report.iterations.push_back(control.last_step());
          constraints.distribute(solution);
          ghosted = solution;

          // Release the overloaded facets (their points together).
          unsigned int n_new = 0, n_overloaded = 0;
          for (unsigned int k = 0; k < n_local_facets; ++k)
            {
              const auto &r       = (*springs->facets)[k];
              const auto &kk      = springs->stiffness[k];
              bool        release = false;
              for (unsigned int e = 0; e < 2; ++e)
                {
                  Tensor<1, 2> jump;
                  for (unsigned int s = 0; s < 2; ++s)
                    for (unsigned int a = 0; a < 2; ++a)
                      for (unsigned int i = 0; i < 2; ++i)
                        jump[i] += (s == 0 ? -1. : 1.) * r.shape[e][s][a] *
                                   ghosted(r.dofs[s][a][i]);
                  const Tensor<1, 2> t({-r.normal[1], r.normal[0]});
                  PointState        &p = points[2 * k + e];
                  p.normal_jump        = jump * r.normal;
                  if (p.released)
                    p.closed = p.normal_jump < 0.;
                  else if (springs->effective_traction(
                             kk.normal * p.normal_jump,
                             kk.tangential * (jump * t)) >=
                           springs->max_traction[k])
                    release = true;
                }
              if (release)
                {
                  ++n_overloaded;
                  if (!points[2 * k].released)
                    {
                      ++n_new;
                      report.released_facets.push_back(r.facet_id);
                    }
                  for (unsigned int e = 0; e < 2; ++e)
                    points[2 * k + e].released = true;
                }
            }
          if (round == 0)
            report.n_overloaded_intact =
              Utilities::MPI::sum(n_overloaded, comm);
          if (parameters.release_rounds == 1 ||
              Utilities::MPI::sum(n_new, comm) == 0)
            break;
        }
      // Points released in the last round's check stay in the list (a
      // facet the last solve overloads is released in the run at once).
      report.n_released = Utilities::MPI::sum(
        static_cast<unsigned int>(report.released_facets.size()), comm);
      report.n_facets = Utilities::MPI::sum(n_local_facets, comm);

      // Stresses of the body cells, small strain: σ = D ε − s*.
      double                    volume = 0., mises_sq = 0., mises_max = 0.;
      std::array<double, 4>     integral{};
      std::vector<Tensor<1, 2>> grad(4);
      for (unsigned int c = 0; c < n_cells; ++c)
        if (in_body[c])
          {
            const auto &cell = dofs.active_cells[c];
            fe_values.reinit(cell);
            cell->get_dof_indices(cell_dofs);
            std::array<double, 4> cell_stress{};
            double                cell_volume = 0.;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                std::array<double, 3> eps{};
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const auto b = shape_strain(
                      component[i],
                      fe_values.shape_grad_component(i, q, component[i]));
                    for (unsigned int a = 0; a < 3; ++a)
                      eps[a] += b[a] * ghosted(cell_dofs[i]);
                  }
                const auto &D = stiffness[c];
                const auto &s = eigenstress[c];
                for (unsigned int a = 0; a < 3; ++a)
                  cell_stress[a] +=
                    (D.in_plane[a][0] * eps[0] + D.in_plane[a][1] * eps[1] +
                     D.in_plane[a][2] * eps[2] - s.in_plane[a]) *
                    fe_values.JxW(q);
                cell_stress[3] += (D.zz_row[0] * eps[0] + D.zz_row[1] * eps[1] +
                                   D.zz_row[2] * eps[2] - s.zz) *
                                  fe_values.JxW(q);
                cell_volume += fe_values.JxW(q);
              }
            for (unsigned int a = 0; a < 4; ++a)
              integral[a] += cell_stress[a];
            for (auto &x : cell_stress)
              x /= cell_volume;
            const double sx = cell_stress[0], sy = cell_stress[1],
                         sxy = cell_stress[2], sz = cell_stress[3];
            const double mises =
              std::sqrt(0.5 * ((sx - sy) * (sx - sy) + (sy - sz) * (sy - sz) +
                               (sz - sx) * (sz - sx)) +
                        3. * sxy * sxy);
            mises_sq += mises * mises * cell_volume;
            mises_max = std::max(mises_max, mises);
            volume += cell_volume;
          }
      volume = Utilities::MPI::sum(volume, comm);
      for (unsigned int a = 0; a < 4; ++a)
        report.mean_stress[a] = Utilities::MPI::sum(integral[a], comm) / volume;
      report.rms_von_mises =
        std::sqrt(Utilities::MPI::sum(mises_sq, comm) / volume);
      report.max_von_mises = Utilities::MPI::max(mises_max, comm);

      // Into the dynamic run's layout: every owned entry (periodic slaves
      // too), then the ghosts and the extras.
      for (unsigned int k = 0; k < u.locally_owned_size(); ++k)
        u.local_element(k) = solution(dofs.partitioner->local_to_global(k));
      u.update_ghost_values();
      return report;
    }
  } // namespace Solver
} // namespace GrainShear
