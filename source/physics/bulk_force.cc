#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <grainshear/physics/bulk_force.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <limits>
#include <numeric>

namespace GrainShear
{
  namespace Physics
  {
    namespace
    {
      using Lanes::Double;
      using LaneTensor = Tensor<2, 2, Double>;
      constexpr unsigned int width = Lanes::width;
      constexpr unsigned int n_q   = BulkForce::n_q;

      /**
       * The lane-parallel steps of one batch of the batched kernel, on the
       * tables in the batched layout (BulkForce::lane_index()); @p g,
       * @p g0 and @p jw point to the batch's gradients, centre gradients
       * and JxW.
       *
       * deformation_gradients(): from the gathered displacements
       * @p u_lanes (value i = 2 a + d of node a, component d, at
       * u_lanes[i][lane]; zero in idle lanes, so their F is I), F at the
       * points into @p in, or for F-bar F̄ (FBar::modify_deformation_gradients)
       * and F_0, α_q into @p F0 and @p alpha.
       */
      GRAINSHEAR_LANE_TARGETS void
      lane_deformation_gradients(const double u_lanes[8][width],
                                 const double *g,
                                 const double *g0,
                                 const bool    f_bar,
                                 Materials::LaneInput &in,
                                 double                F0[4][width],
                                 double                alpha[n_q][width])
      {
        Double u[8];
        for (unsigned int i = 0; i < 8; ++i)
          u[i] = Lanes::load(u_lanes[i]);
        LaneTensor F[n_q];
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const double *gq = g + q * 8 * width;
            Double        F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
            for (unsigned int a = 0; a < 4; ++a)
              {
                const Double gx = Lanes::load(gq + 2 * a * width),
                             gy = Lanes::load(gq + (2 * a + 1) * width);
                F00 += u[2 * a] * gx;
                F01 += u[2 * a] * gy;
                F10 += u[2 * a + 1] * gx;
                F11 += u[2 * a + 1] * gy;
              }
            F[q][0][0] = F00;
            F[q][0][1] = F01;
            F[q][1][0] = F10;
            F[q][1][1] = F11;
          }
        if (f_bar)
          {
            LaneTensor centre;
            Double     F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
            for (unsigned int a = 0; a < 4; ++a)
              {
                const Double gx = Lanes::load(g0 + 2 * a * width),
                             gy = Lanes::load(g0 + (2 * a + 1) * width);
                F00 += u[2 * a] * gx;
                F01 += u[2 * a] * gy;
                F10 += u[2 * a + 1] * gx;
                F11 += u[2 * a + 1] * gy;
              }
            centre[0][0] = F00;
            centre[0][1] = F01;
            centre[1][0] = F10;
            centre[1][1] = F11;
            Double a[n_q];
            FBar::modify_deformation_gradients<n_q>(centre, F, a);
            for (unsigned int c = 0; c < 4; ++c)
              Lanes::store(centre[c / 2][c % 2], F0[c]);
            for (unsigned int q = 0; q < n_q; ++q)
              Lanes::store(a[q], alpha[q]);
          }
        for (unsigned int q = 0; q < n_q; ++q)
          for (unsigned int c = 0; c < 4; ++c)
            Lanes::store(F[q][c / 2][c % 2], in.deformation_gradient[q][c]);
      }

      /**
       * The element forces of a batch from the law's stresses: value
       * i = 2 a + d (node a, component d) of Σ_q P_q ∇N_a(X_q) JxW_q, plus
       * T_0 ∇N_a(X_0) for F-bar (FBar::effective_stresses()), into
       * force[i][lane], with the scalar kernel's order of operations; and
       * per lane Σ_q W_q JxW_q and Σ_q Ẇ^p_q JxW_q.
       */
      GRAINSHEAR_LANE_TARGETS void
      lane_element_forces(const Materials::LaneInput  &in,
                          const Materials::LaneOutput &out,
                          const double                *g,
                          const double                *g0,
                          const double                *jw_lanes,
                          const bool                   f_bar,
                          const double                 F0_lanes[4][width],
                          const double                 alpha_lanes[n_q][width],
                          double                       force[8][width],
                          double                       energy[width],
                          double                       plastic_power[width])
      {
        LaneTensor P[n_q];
        Double     jw[n_q];
        for (unsigned int q = 0; q < n_q; ++q)
          {
            jw[q] = Lanes::load(jw_lanes + q * width);
            for (unsigned int c = 0; c < 4; ++c)
              P[q][c / 2][c % 2] = Lanes::load(out.first_piola[q][c]);
          }
        LaneTensor T0;
        if (f_bar)
          {
            LaneTensor F0, F_bar[n_q];
            Double     alpha[n_q];
            for (unsigned int c = 0; c < 4; ++c)
              F0[c / 2][c % 2] = Lanes::load(F0_lanes[c]);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                alpha[q] = Lanes::load(alpha_lanes[q]);
                for (unsigned int c = 0; c < 4; ++c)
                  F_bar[q][c / 2][c % 2] =
                    Lanes::load(in.deformation_gradient[q][c]);
              }
            T0 = FBar::effective_stresses<n_q>(F0, F_bar, alpha, jw, P);
          }
        Double fx[4] = {0., 0., 0., 0.}, fy[4] = {0., 0., 0., 0.};
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const double *gq  = g + q * 8 * width;
            const Double  P00 = P[q][0][0] * jw[q], P01 = P[q][0][1] * jw[q],
                         P10 = P[q][1][0] * jw[q], P11 = P[q][1][1] * jw[q];
            for (unsigned int a = 0; a < 4; ++a)
              {
                const Double gx = Lanes::load(gq + 2 * a * width),
                             gy = Lanes::load(gq + (2 * a + 1) * width);
                fx[a] += P00 * gx + P01 * gy;
                fy[a] += P10 * gx + P11 * gy;
              }
          }
        if (f_bar)
          for (unsigned int a = 0; a < 4; ++a)
            {
              const Double gx = Lanes::load(g0 + 2 * a * width),
                           gy = Lanes::load(g0 + (2 * a + 1) * width);
              fx[a] += T0[0][0] * gx + T0[0][1] * gy;
              fy[a] += T0[1][0] * gx + T0[1][1] * gy;
            }
        for (unsigned int a = 0; a < 4; ++a)
          {
            Lanes::store(fx[a], force[2 * a]);
            Lanes::store(fy[a], force[2 * a + 1]);
          }
        Double W = 0., Wp = 0.;
        for (unsigned int q = 0; q < n_q; ++q)
          {
            W += Lanes::load(out.stored_energy_density[q]) * jw[q];
            Wp += Lanes::load(out.plastic_work_rate[q]) * jw[q];
          }
        Lanes::store(W, energy);
        Lanes::store(Wp, plastic_power);
      }
    } // namespace

    BulkForce::Kernel
    BulkForce::default_kernel()
    {
      const char *choice = std::getenv("GRAINSHEAR_BULK_KERNEL");
      return (choice != nullptr && std::string(choice) == "scalar") ?
               Kernel::scalar :
               Kernel::batched;
    }

    void
    BulkForce::reinit(const DofTables                 &dofs,
                      const Materials::LawTable       &law_table,
                      const std::vector<unsigned int> &law_of_cell)
    {
      laws    = &law_table;
      n_cells = dofs.active_cells.size();
      AssertDimension(law_of_cell.size(), n_cells);

      // Kernel order: first the interior cells (no ghost DoF), then the
      // cells that touch a ghost DoF, each sorted by law (stable, so mesh
      // order within a law); on one rank every cell is interior.
      // (A hanging DoF counts as a ghost: it is set after the exchange.)
      std::vector<bool> touches_ghost(n_cells, false);
      for (unsigned int c = 0; c < n_cells; ++c)
        touches_ghost[c] = dofs.cell_reads_ghosts(c);
      cell_of_kernel.resize(n_cells);
      std::iota(cell_of_kernel.begin(), cell_of_kernel.end(), 0u);
      std::stable_sort(cell_of_kernel.begin(),
                       cell_of_kernel.end(),
                       [&](const unsigned int a, const unsigned int b) {
                         return touches_ghost[a] != touches_ghost[b] ?
                                  touches_ghost[b] :
                                  law_of_cell[a] < law_of_cell[b];
                       });
      n_interior = std::count(touches_ghost.begin(), touches_ghost.end(), false);
      kernel_of_cell.resize(n_cells);
      law_of_kernel.resize(n_cells);
      for (unsigned int k = 0; k < n_cells; ++k)
        {
          kernel_of_cell[cell_of_kernel[k]] = k;
          law_of_kernel[k]                  = law_of_cell[cell_of_kernel[k]];
        }

      blocks.clear();
      std::size_t n_state_total = 0;
      for (unsigned int k = 0; k < n_cells; ++k)
        if (blocks.empty() || blocks.back().law != law_of_kernel[k])
          {
            if (!blocks.empty())
              n_state_total +=
                std::size_t(blocks.back().end - blocks.back().begin) * n_q *
                blocks.back().n_state;
            const unsigned int n_state =
              law_table.law(law_of_kernel[k]).n_state_variables();
            const bool f_bar = law_table.kinematics(law_of_kernel[k]) ==
                               Materials::Kinematics::f_bar;
            blocks.push_back(
              {law_of_kernel[k], k, k + 1, n_state_total, n_state, f_bar});
          }
        else
          blocks.back().end = k + 1;
      if (!blocks.empty())
        n_state_total += std::size_t(blocks.back().end - blocks.back().begin) *
                         n_q * blocks.back().n_state;

      block_of_kernel.resize(n_cells);
      unsigned int max_state = 0;
      for (unsigned int b = 0; b < blocks.size(); ++b)
        {
          max_state = std::max(max_state, blocks[b].n_state);
          for (unsigned int k = blocks[b].begin; k < blocks[b].end; ++k)
            block_of_kernel[k] = b;
        }
      scratch_state.resize(n_q * max_state);

      // Lane runs: consecutive blocks whose laws can share lanes.
      lane_runs.clear();
      for (const Block &b : blocks)
        if (!lane_runs.empty() && lane_runs.back().f_bar == b.f_bar &&
            law_table.law(law_of_kernel[lane_runs.back().begin]).lane_group() ==
              law_table.law(b.law).lane_group())
          {
            lane_runs.back().end = b.end;
            lane_runs.back().has_state |= b.n_state > 0;
          }
        else
          lane_runs.push_back({b.begin, b.end, b.f_bar, b.n_state > 0});

      state_old.assign(n_state_total, 0.);
      for (const Block &b : blocks)
        for (unsigned int p = 0; p < (b.end - b.begin) * n_q * b.n_state;
             p += b.n_state)
          law_table.law(b.law).initialize_state(
            ArrayView<double>(state_old.data() + b.state_begin + p, b.n_state));
      state_new = state_old;

      // Reference gradients and JxW at the 2x2 Gauss points, and the
      // gradients at the cell centre (for F-bar), once per mesh.
      const QGauss<2> quadrature(2);
      FEValues<2>     fe_values(dofs.fe,
                            quadrature,
                            update_gradients | update_JxW_values);
      const Quadrature<2> centre(Point<2>(0.5, 0.5));
      FEValues<2>         fe_centre(dofs.fe, centre, update_gradients);
      const std::size_t n_padded = std::size_t(n_cells + width - 1) / width * width;
      indices.resize(8 * n_cells);
      gradients.assign(n_padded * n_q * 4 * 2, 0.);
      centre_gradients.assign(n_padded * 4 * 2, 0.);
      JxW.assign(n_padded * n_q, 0.);
      for (unsigned int k = 0; k < n_cells; ++k)
        {
          const unsigned int c = cell_of_kernel[k];
          fe_values.reinit(dofs.active_cells[c]);
          fe_centre.reinit(dofs.active_cells[c]);
          for (unsigned int i = 0; i < dofs.fe.n_dofs_per_cell(); ++i)
            {
              const auto ci = dofs.fe.system_to_component_index(i);
              if (ci.first != 0)
                continue;
              const Tensor<1, 2> g = fe_centre.shape_grad_component(i, 0, 0);
              centre_gradients[lane_index(k, 8, 2 * ci.second)]     = g[0];
              centre_gradients[lane_index(k, 8, 2 * ci.second + 1)] = g[1];
            }
          for (unsigned int i = 0; i < 8; ++i)
            indices[8 * k + i] = dofs.cell_indices[8 * c + i];
          for (unsigned int q = 0; q < n_q; ++q)
            {
              JxW[lane_index(k, n_q, q)] = fe_values.JxW(q);
              for (unsigned int i = 0; i < dofs.fe.n_dofs_per_cell(); ++i)
                {
                  const auto ci = dofs.fe.system_to_component_index(i);
                  if (ci.first != 0)
                    continue;
                  const Tensor<1, 2> g =
                    fe_values.shape_grad_component(i, q, 0);
                  gradients[lane_index(k, n_q * 8, q * 8 + 2 * ci.second)] =
                    g[0];
                  gradients[lane_index(k, n_q * 8, q * 8 + 2 * ci.second + 1)] =
                    g[1];
                }
            }
        }

      const unsigned int n_batch = chunk_cells * n_q;
      F_batch.resize(n_batch);
      P_batch.resize(n_batch);
      sigma_zz_batch.resize(n_batch);
      energy_batch.resize(n_batch);
      temperature_derivative_batch.resize(n_batch);
      temperature_batch.resize(n_batch);
      alpha_batch.resize(n_batch);
      F0_batch.resize(chunk_cells);
      T0_batch.resize(chunk_cells);
      plastic_strain.assign(std::size_t(n_cells) * n_q, 0.);
      plastic_strain_rate.assign(std::size_t(n_cells) * n_q, 0.);
      plastic_work_rate.assign(std::size_t(n_cells) * n_q, 0.);
      temperature_indices.clear();
      heating_fraction.clear();
    }

    inline void
    BulkForce::deformation_gradients(const double      *u_local,
                                     const unsigned int k,
                                     Tensor<2, 2>      *F,
                                     Tensor<2, 2>      *F0) const
    {
      const unsigned int *idx = &indices[8 * k];
      double              ux[4], uy[4];
      for (unsigned int a = 0; a < 4; ++a)
        {
          ux[a] = u_local[idx[2 * a]];
          uy[a] = u_local[idx[2 * a + 1]];
        }
      // Value i of point q at g[(8 q + i) width] (batched layout).
      const double *g = &gradients[lane_index(k, n_q * 8, 0)];
      for (unsigned int q = 0; q < n_q; ++q, g += 8 * width)
        {
          double F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
          for (unsigned int a = 0; a < 4; ++a)
            {
              F00 += ux[a] * g[2 * a * width];
              F01 += ux[a] * g[(2 * a + 1) * width];
              F10 += uy[a] * g[2 * a * width];
              F11 += uy[a] * g[(2 * a + 1) * width];
            }
          F[q][0][0] = F00;
          F[q][0][1] = F01;
          F[q][1][0] = F10;
          F[q][1][1] = F11;
        }
      if (F0 != nullptr)
        {
          const double *g0 = &centre_gradients[lane_index(k, 8, 0)];
          double        F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
          for (unsigned int a = 0; a < 4; ++a)
            {
              F00 += ux[a] * g0[2 * a * width];
              F01 += ux[a] * g0[(2 * a + 1) * width];
              F10 += uy[a] * g0[2 * a * width];
              F11 += uy[a] * g0[(2 * a + 1) * width];
            }
          (*F0)[0][0] = F00;
          (*F0)[0][1] = F01;
          (*F0)[1][0] = F10;
          (*F0)[1][1] = F11;
        }
    }

    void
    BulkForce::couple_temperature(const DofTables &temperature_dofs)
    {
      AssertDimension(temperature_dofs.active_cells.size(), n_cells);
      temperature_indices.resize(4 * n_cells);
      heating_fraction.resize(n_cells);
      for (unsigned int k = 0; k < n_cells; ++k)
        {
          for (unsigned int a = 0; a < 4; ++a)
            temperature_indices[4 * k + a] =
              temperature_dofs.index(cell_of_kernel[k], a);
          heating_fraction[k] = laws->thermal(law_of_kernel[k]).taylor_quinney;
        }
      bool expands = false;
      for (unsigned int i = 0; i < laws->n_laws(); ++i)
        expands = expands || laws->law(i).has_thermal_strain();
      point_temperature.assign(expands ? n_q * n_cells : 0,
                               std::numeric_limits<double>::quiet_NaN());
      // Q1 shape values at the 2x2 Gauss points: the same on every cell.
      const QGauss<2> quadrature(2);
      for (unsigned int q = 0; q < n_q; ++q)
        for (unsigned int a = 0; a < 4; ++a)
          shape_at_points[q][a] =
            temperature_dofs.fe.shape_value(a, quadrature.point(q));
    }

    BulkForce::Sums
    BulkForce::add_internal_forces(const VectorType &u,
                                   VectorType       &f,
                                   const double      dt,
                                   const VectorType *temperature,
                                   VectorType       *heat_power,
                                   const Cells       cells)
    {
      const unsigned int begin = (cells == Cells::boundary) ? n_interior : 0;
      const unsigned int end   = (cells == Cells::interior) ? n_interior : n_cells;
      last_temperature = temperature;
      return kernel == Kernel::batched ?
               add_internal_forces_batched(u, f, dt, temperature, heat_power,
                                           begin, end) :
               add_internal_forces_scalar(u, f, dt, temperature, heat_power,
                                          begin, end);
    }

    BulkForce::Sums
    BulkForce::add_internal_forces_scalar(const VectorType &u,
                                          VectorType       &f,
                                          const double      dt,
                                          const VectorType *temperature,
                                          VectorType       *heat_power,
                                          const unsigned int cell_begin,
                                          const unsigned int cell_end)
    {
      const double *u_local = u.begin();
      double       *f_local = f.begin();
      const bool    coupled = temperature != nullptr && !temperature_indices.empty();
      Assert(!coupled || heat_power != nullptr, ExcInternalError());
      Sums sums;

      for (const Block &block : blocks)
        {
          const Materials::BulkLaw &law   = laws->law(block.law);
          const unsigned int        begin = std::max(block.begin, cell_begin);
          const unsigned int        end   = std::min(block.end, cell_end);
          for (unsigned int first = begin; first < end; first += chunk_cells)
            {
              const unsigned int last = std::min(first + chunk_cells, end);
              const unsigned int n_p = (last - first) * n_q;
              const std::size_t  p0  = std::size_t(first) * n_q;
              if (block.f_bar)
                for (unsigned int k = first; k < last; ++k)
                  {
                    const unsigned int i = k - first;
                    deformation_gradients(u_local,
                                          k,
                                          &F_batch[i * n_q],
                                          &F0_batch[i]);
                    FBar::modify_deformation_gradients<n_q>(
                      F0_batch[i], &F_batch[i * n_q], &alpha_batch[i * n_q]);
                  }
              else
                for (unsigned int k = first; k < last; ++k)
                  deformation_gradients(u_local,
                                        k,
                                        &F_batch[(k - first) * n_q]);
              if (coupled)
                for (unsigned int k = first; k < last; ++k)
                  {
                    const unsigned int *ti = &temperature_indices[4 * k];
                    for (unsigned int q = 0; q < n_q; ++q)
                      {
                        double T = 0;
                        for (unsigned int a = 0; a < 4; ++a)
                          T += shape_at_points[q][a] *
                               temperature->local_element(ti[a]);
                        temperature_batch[(k - first) * n_q + q] = T;
                      }
                  }

              const std::size_t s0 =
                block.state_begin +
                std::size_t(first - block.begin) * n_q * block.n_state;
              Materials::BulkInput in;
              in.deformation_gradient =
                ArrayView<const Tensor<2, 2>>(F_batch.data(), n_p);
              if (coupled)
                in.temperature =
                  ArrayView<const double>(temperature_batch.data(), n_p);
              in.time_step = dt;
              Materials::BulkOutput out;
              out.first_piola = ArrayView<Tensor<2, 2>>(P_batch.data(), n_p);
              out.sigma_zz    = ArrayView<double>(sigma_zz_batch.data(), n_p);
              out.stored_energy_density =
                ArrayView<double>(energy_batch.data(), n_p);
              out.plastic_work_rate =
                ArrayView<double>(plastic_work_rate.data() + p0, n_p);
              out.plastic_strain =
                ArrayView<double>(plastic_strain.data() + p0, n_p);
              out.plastic_strain_rate =
                ArrayView<double>(plastic_strain_rate.data() + p0, n_p);
              const bool book = coupled && law.has_thermal_strain();
              if (book)
                out.temperature_derivative =
                  ArrayView<double>(temperature_derivative_batch.data(), n_p);
              const unsigned int n_failed =
                law.update(in,
                           ArrayView<const double>(state_old.data() + s0,
                                                   n_p * block.n_state),
                           ArrayView<double>(state_new.data() + s0,
                                             n_p * block.n_state),
                           out);
              // BulkLaw::update() counts failed points only: the scalar
              // kernel names its chunk's first cell (the batched kernel the
              // failed lane's).
              if (n_failed > 0 && sums.n_failed == 0)
                sums.failed_cell = cell_of_kernel[first];
              sums.n_failed += n_failed;

              // F-bar: the law's P̄_q become the effective P_q, plus the
              // centre stress T_0 of each cell.
              if (block.f_bar)
                for (unsigned int k = first; k < last; ++k)
                  {
                    const unsigned int i = k - first;
                    const double       jw[n_q] = {jxw(k, 0), jxw(k, 1), jxw(k, 2), jxw(k, 3)};
                    T0_batch[i] = FBar::effective_stresses<n_q>(
                      F0_batch[i],
                      &F_batch[i * n_q],
                      &alpha_batch[i * n_q],
                      jw,
                      &P_batch[i * n_q]);
                  }

              // Scatter f_a -= Σ_q P ∇N_a JxW (+ T_0 ∇N_a(X_0) for F-bar),
              // and δ Ẇ^p N_a JxW as heat.
              for (unsigned int k = first; k < last; ++k)
                {
                  const Tensor<2, 2> *P  = &P_batch[(k - first) * n_q];
                  const double       *W  = &energy_batch[(k - first) * n_q];
                  const double       *Wp = &plastic_work_rate[std::size_t(k) * n_q];
                  const double *g  = &gradients[lane_index(k, n_q * 8, 0)];
                  const double  jw[n_q] = {jxw(k, 0), jxw(k, 1), jxw(k, 2), jxw(k, 3)};
                  double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};
                  for (unsigned int q = 0; q < n_q; ++q, g += 8 * width)
                    {
                      sums.stored_energy += W[q] * jw[q];
                      sums.plastic_power += Wp[q] * jw[q];
                      if (book)
                        book_thermal_strain(
                          k,
                          q,
                          temperature_batch[(k - first) * n_q + q],
                          temperature_derivative_batch[(k - first) * n_q + q],
                          dt,
                          sums);
                      const double P00 = P[q][0][0] * jw[q],
                                   P01 = P[q][0][1] * jw[q],
                                   P10 = P[q][1][0] * jw[q],
                                   P11 = P[q][1][1] * jw[q];
                      for (unsigned int a = 0; a < 4; ++a)
                        {
                          const double gx = g[2 * a * width],
                                       gy = g[(2 * a + 1) * width];
                          fx[a] += P00 * gx + P01 * gy;
                          fy[a] += P10 * gx + P11 * gy;
                        }
                    }
                  if (block.f_bar)
                    {
                      const Tensor<2, 2> &T0 = T0_batch[k - first];
                      const double *g0 = &centre_gradients[lane_index(k, 8, 0)];
                      for (unsigned int a = 0; a < 4; ++a)
                        {
                          const double gx = g0[2 * a * width],
                                       gy = g0[(2 * a + 1) * width];
                          fx[a] += T0[0][0] * gx + T0[0][1] * gy;
                          fy[a] += T0[1][0] * gx + T0[1][1] * gy;
                        }
                    }
                  const unsigned int *idx = &indices[8 * k];
                  for (unsigned int a = 0; a < 4; ++a)
                    {
                      f_local[idx[2 * a]] -= fx[a];
                      f_local[idx[2 * a + 1]] -= fy[a];
                    }
                  if (coupled && heating_fraction[k] > 0)
                    {
                      const unsigned int *ti = &temperature_indices[4 * k];
                      for (unsigned int q = 0; q < n_q; ++q)
                        if (Wp[q] != 0)
                          for (unsigned int a = 0; a < 4; ++a)
                            heat_power->local_element(ti[a]) +=
                              heating_fraction[k] * Wp[q] * shape_at_points[q][a] * jw[q];
                    }
                }
            }
        }
      return sums;
    }

    BulkForce::Sums
    BulkForce::add_internal_forces_batched(const VectorType &u,
                                           VectorType       &f,
                                           const double      dt,
                                           const VectorType *temperature,
                                           VectorType       *heat_power,
                                          const unsigned int cell_begin,
                                          const unsigned int cell_end)
    {
      const double *u_local = u.begin();
      double       *f_local = f.begin();
      const bool    coupled = temperature != nullptr && !temperature_indices.empty();
      Assert(!coupled || heat_power != nullptr, ExcInternalError());
      Sums sums;

      Materials::LaneInput  in;
      Materials::LaneOutput out;
      alignas(64) double    u_lanes[8][width];
      alignas(64) double    force[8][width];
      alignas(64) double    F0[4][width];
      alignas(64) double    alpha[n_q][width];
      alignas(64) double    energy[width], plastic_power[width];
      in.has_temperature = coupled;
      in.time_step       = dt;
      std::fill(in.old_state, in.old_state + width, nullptr);
      std::fill(in.new_state, in.new_state + width, nullptr);

      for (const LaneRun &run : lane_runs)
        {
          const unsigned int begin = std::max(run.begin, cell_begin);
          const unsigned int end   = std::min(run.end, cell_end);
          if (begin >= end)
            continue;
          const Block *block = &blocks[block_of_kernel[begin]];
          for (unsigned int first = begin; first < end;)
            {
              // Batch b; lanes lo ... hi − 1 are this run's cells, the
              // others idle (F = I, the law of lane lo, results dropped).
              const unsigned int b  = first / width;
              const unsigned int lo = first % width;
              const unsigned int hi = std::min(width, end - b * width);
              const unsigned int k0 = b * width;
              first                 = k0 + hi;
              in.lane_begin         = lo;
              in.lane_end           = hi;
              for (unsigned int l = 0; l < width; ++l)
                {
                  const unsigned int k = (l >= lo && l < hi) ? k0 + l : k0 + lo;
                  in.law[l]            = &laws->law(law_of_kernel[k]);
                }
              if (run.has_state)
                {
                  for (unsigned int l = lo; l < hi; ++l)
                    {
                      const unsigned int k = k0 + l;
                      while (k >= block->end)
                        ++block;
                      const std::size_t o =
                        block->state_begin +
                        std::size_t(k - block->begin) * n_q * block->n_state;
                      in.old_state[l] = state_old.data() + o;
                      in.new_state[l] = state_new.data() + o;
                    }
                  for (unsigned int l = 0; l < width; ++l)
                    if (l < lo || l >= hi)
                      {
                        in.old_state[l] = in.old_state[lo];
                        in.new_state[l] = scratch_state.data();
                      }
                }

              // Gather (idle lanes: u = 0, so F = I).
              if (lo != 0 || hi != width)
                std::fill(&u_lanes[0][0], &u_lanes[0][0] + 8 * width, 0.);
              for (unsigned int l = lo; l < hi; ++l)
                {
                  const unsigned int *idx = &indices[8 * (k0 + l)];
                  for (unsigned int i = 0; i < 8; ++i)
                    u_lanes[i][l] = u_local[idx[i]];
                }
              const double *g  = &gradients[lane_index(k0, n_q * 8, 0)];
              const double *g0 = &centre_gradients[lane_index(k0, 8, 0)];
              const double *jw = &JxW[lane_index(k0, n_q, 0)];
              lane_deformation_gradients(u_lanes, g, g0, run.f_bar, in, F0, alpha);
              if (coupled)
                for (unsigned int l = 0; l < width; ++l)
                  {
                    const unsigned int k = (l >= lo && l < hi) ? k0 + l : k0 + lo;
                    const unsigned int *ti = &temperature_indices[4 * k];
                    for (unsigned int q = 0; q < n_q; ++q)
                      {
                        double T = 0;
                        for (unsigned int a = 0; a < 4; ++a)
                          T += shape_at_points[q][a] *
                               temperature->local_element(ti[a]);
                        in.temperature[q][l] = T;
                      }
                  }

              out.first_failed_lane       = lo;
              const unsigned int n_failed = in.law[lo]->update_lanes(in, out);
              if (n_failed > 0 && sums.n_failed == 0)
                sums.failed_cell = cell_of_kernel[k0 + out.first_failed_lane];
              sums.n_failed += n_failed;

              lane_element_forces(in, out, g, g0, jw, run.f_bar, F0, alpha,
                                  force, energy, plastic_power);

              // Scatter and sums cell by cell, in kernel order.
              for (unsigned int l = lo; l < hi; ++l)
                {
                  const unsigned int k  = k0 + l;
                  const std::size_t  p0 = std::size_t(k) * n_q;
                  sums.stored_energy += energy[l];
                  sums.plastic_power += plastic_power[l];
                  if (coupled && in.law[l]->has_thermal_strain())
                    for (unsigned int q = 0; q < n_q; ++q)
                      book_thermal_strain(k,
                                          q,
                                          in.temperature[q][l],
                                          out.temperature_derivative[q][l],
                                          dt,
                                          sums);
                  for (unsigned int q = 0; q < n_q; ++q)
                    {
                      plastic_strain[p0 + q]      = out.plastic_strain[q][l];
                      plastic_strain_rate[p0 + q] = out.plastic_strain_rate[q][l];
                      plastic_work_rate[p0 + q]   = out.plastic_work_rate[q][l];
                    }
                  const unsigned int *idx = &indices[8 * k];
                  for (unsigned int i = 0; i < 8; ++i)
                    f_local[idx[i]] -= force[i][l];
                  if (coupled && heating_fraction[k] > 0)
                    {
                      const unsigned int *ti = &temperature_indices[4 * k];
                      for (unsigned int q = 0; q < n_q; ++q)
                        if (out.plastic_work_rate[q][l] != 0)
                          for (unsigned int a = 0; a < 4; ++a)
                            heat_power->local_element(ti[a]) +=
                              heating_fraction[k] * out.plastic_work_rate[q][l] *
                              shape_at_points[q][a] * jw[q * width + l];
                    }
                }
            }
        }
      return sums;
    }

    std::pair<double, double>
    BulkForce::cell_plastic_strain(const unsigned int c) const
    {
      const std::size_t p0 = std::size_t(kernel_of_cell[c]) * n_q;
      double            e = 0, rate = 0, volume = 0;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          const double w = jxw(kernel_of_cell[c], q);
          e += w * plastic_strain[p0 + q];
          rate += w * plastic_strain_rate[p0 + q];
          volume += w;
        }
      return {e / volume, rate / volume};
    }

    double
    BulkForce::max_plastic_strain_rate(const unsigned int c) const
    {
      const double *rate =
        &plastic_strain_rate[std::size_t(kernel_of_cell[c]) * n_q];
      return *std::max_element(rate, rate + n_q);
    }

    double
    BulkForce::cell_plastic_work_rate(const unsigned int c) const
    {
      const std::size_t p0 = std::size_t(kernel_of_cell[c]) * n_q;
      double            wp = 0, volume = 0;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          wp += jxw(kernel_of_cell[c], q) * plastic_work_rate[p0 + q];
          volume += jxw(kernel_of_cell[c], q);
        }
      return wp / volume;
    }

    void
    BulkForce::cell_stress(const double      *u_local,
                           const unsigned int k,
                           Tensor<2, 2>      *F,
                           Tensor<2, 2>      *P,
                           double            *sigma_zz,
                           Tensor<2, 2>      *F0,
                           double            *alpha) const
    {
      double       energy[n_q], plastic[n_q];
      const Block *block = &blocks[block_of_kernel[k]];
      if (block->f_bar)
        {
          Tensor<2, 2> centre;
          double       a[n_q];
          deformation_gradients(u_local, k, F, &centre);
          FBar::modify_deformation_gradients<n_q>(centre, F, a);
          if (F0 != nullptr)
            *F0 = centre;
          if (alpha != nullptr)
            std::copy(a, a + n_q, alpha);
        }
      else
        deformation_gradients(u_local, k, F);
      const Materials::BulkLaw &law = laws->law(law_of_kernel[k]);
      // History laws are evaluated from their committed (old) state; the
      // result is for output only and is discarded.
      const std::size_t   s0 =
        block->state_begin +
        std::size_t(k - block->begin) * n_q * block->n_state;
      Materials::BulkInput in;
      in.deformation_gradient = ArrayView<const Tensor<2, 2>>(F, n_q);
      // The thermal strains need T (the last evaluation's field).
      double T[n_q];
      if (last_temperature != nullptr && !temperature_indices.empty() &&
          law.has_thermal_strain())
        {
          for (unsigned int q = 0; q < n_q; ++q)
            {
              T[q] = 0;
              for (unsigned int a = 0; a < 4; ++a)
                T[q] += shape_at_points[q][a] *
                        last_temperature->local_element(
                          temperature_indices[4 * k + a]);
            }
          in.temperature = ArrayView<const double>(T, n_q);
        }
      Materials::BulkOutput out;
      out.first_piola           = ArrayView<Tensor<2, 2>>(P, n_q);
      out.sigma_zz              = ArrayView<double>(sigma_zz, n_q);
      out.stored_energy_density = ArrayView<double>(energy, n_q);
      out.plastic_work_rate     = ArrayView<double>(plastic, n_q);
      law.update(in,
                 ArrayView<const double>(state_old.data() + s0,
                                         n_q * block->n_state),
                 ArrayView<double>(scratch_state.data(), n_q * block->n_state),
                 out);
    }

    Tensor<1, 2>
    BulkForce::force_on_nodes(const VectorType                 &u,
                              const std::vector<unsigned int>  &cells,
                              const std::vector<unsigned char> &node_mask) const
    {
      Tensor<1, 2> force;
      for (unsigned int i = 0; i < cells.size(); ++i)
        {
          const unsigned int k = kernel_of_cell[cells[i]];
          const bool         f_bar = blocks[block_of_kernel[k]].f_bar;
          Tensor<2, 2>       F[n_q], P[n_q], F0, T0;
          double             sigma_zz[n_q], alpha[n_q];
          cell_stress(u.begin(), k, F, P, sigma_zz, &F0, alpha);
          const double *g  = &gradients[lane_index(k, n_q * 8, 0)];
          const double *g0 = &centre_gradients[lane_index(k, 8, 0)];
          const double  jw[n_q] = {jxw(k, 0), jxw(k, 1), jxw(k, 2), jxw(k, 3)};
          if (f_bar)
            T0 = FBar::effective_stresses<n_q>(F0, F, alpha, jw, P);
          for (unsigned int q = 0; q < n_q; ++q, g += 8 * width)
            for (unsigned int a = 0; a < 4; ++a)
              if (node_mask[i] & (1u << a))
                for (unsigned int d = 0; d < 2; ++d)
                  force[d] -= (P[q][d][0] * g[2 * a * width] +
                               P[q][d][1] * g[(2 * a + 1) * width]) *
                              jw[q];
          if (f_bar)
            for (unsigned int a = 0; a < 4; ++a)
              if (node_mask[i] & (1u << a))
                for (unsigned int d = 0; d < 2; ++d)
                  force[d] -= T0[d][0] * g0[2 * a * width] +
                              T0[d][1] * g0[(2 * a + 1) * width];
        }
      return force;
    }

    std::array<double, 4>
    BulkForce::cell_cauchy_stress(const VectorType  &u,
                                  const unsigned int c) const
    {
      const unsigned int k = kernel_of_cell[c];
      Tensor<2, 2>       F[n_q], P[n_q];
      double             sigma_zz[n_q];
      cell_stress(u.begin(), k, F, P, sigma_zz);
      std::array<double, 4> sigma{{0, 0, 0, 0}};
      double                volume = 0;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          // σ = P Fᵀ / J
          const double       J = determinant(F[q]);
          const Tensor<2, 2> s = P[q] * transpose(F[q]) / J;
          const double       w = jxw(k, q);
          sigma[0] += w * s[0][0];
          sigma[1] += w * s[1][1];
          sigma[2] += w * 0.5 * (s[0][1] + s[1][0]);
          sigma[3] += w * sigma_zz[q];
          volume += w;
        }
      for (double &s : sigma)
        s /= volume;
      return sigma;
    }

    std::pair<double, unsigned int>
    BulkForce::min_jacobian(const VectorType &u) const
    {
      std::pair<double, unsigned int> result{std::numeric_limits<double>::max(),
                                             0};
      Tensor<2, 2>                    F[n_q];
      for (unsigned int k = 0; k < n_cells; ++k)
        {
          deformation_gradients(u.begin(), k, F);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double J = determinant(F[q]);
              if (std::isnan(J))
                return {J, cell_of_kernel[k]};
              if (J < result.first)
                result = {J, cell_of_kernel[k]};
            }
        }
      return result;
    }

    std::size_t
    BulkForce::memory_consumption() const
    {
      return sizeof(unsigned int) *
               (indices.size() + cell_of_kernel.size() + kernel_of_cell.size() +
                law_of_kernel.size()) +
             sizeof(double) * (gradients.size() + centre_gradients.size() +
                               JxW.size() +
                               state_old.size() + state_new.size());
    }

    std::vector<double>
    BulkForce::cell_record(const unsigned int c) const
    {
      const unsigned int k     = kernel_of_cell[c];
      const Block       &block = blocks[block_of_kernel[k]];
      const std::size_t  s0    = state_offset(k);
      std::vector<double> values(state_old.begin() + s0,
                                 state_old.begin() + s0 + n_q * block.n_state);
      for (const auto *field :
           {&plastic_strain, &plastic_strain_rate, &plastic_work_rate})
        values.insert(values.end(),
                      field->begin() + std::size_t(k) * n_q,
                      field->begin() + std::size_t(k + 1) * n_q);
      return values;
    }

    void
    BulkForce::set_cell_record(const unsigned int             c,
                               const ArrayView<const double> &values)
    {
      const unsigned int k       = kernel_of_cell[c];
      const std::size_t  n_state = n_q * blocks[block_of_kernel[k]].n_state;
      AssertThrow(values.size() == n_state + 3 * n_q,
                  ExcMessage("A bulk history record of " +
                             std::to_string(values.size()) +
                             " values for a cell whose law keeps " +
                             std::to_string(n_state + 3 * n_q) + "."));
      const std::size_t s0 = state_offset(k);
      std::copy(values.begin(), values.begin() + n_state, state_old.begin() + s0);
      std::copy(values.begin(), values.begin() + n_state, state_new.begin() + s0);
      auto from = values.begin() + n_state;
      for (auto *field : {&plastic_strain, &plastic_strain_rate, &plastic_work_rate})
        {
          std::copy(from, from + n_q, field->begin() + std::size_t(k) * n_q);
          from += n_q;
        }
    }

    void
    BulkForce::save_state(const DofTables &dofs, StateRecords &records) const
    {
      for (unsigned int c = 0; c < n_cells; ++c)
        records.put(StateRecords::cell_key(dofs.active_cells[c]->id()),
                    cell_record(c));
    }

    void
    BulkForce::load_state(const DofTables &dofs, const StateRecords &records)
    {
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          const unsigned int k = kernel_of_cell[c];
          const auto &values   = records.get(
            StateRecords::cell_key(dofs.active_cells[c]->id()),
            n_q * blocks[block_of_kernel[k]].n_state + 3 * n_q);
          set_cell_record(c, values);
        }
    }
  } // namespace Physics
} // namespace GrainShear
