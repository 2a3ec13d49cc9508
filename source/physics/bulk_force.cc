#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <grainshear/physics/bulk_force.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace GrainShear
{
  namespace Physics
  {
    void
    BulkForce::reinit(const DofTables                 &dofs,
                      const Materials::LawTable       &law_table,
                      const std::vector<unsigned int> &law_of_cell)
    {
      laws    = &law_table;
      n_cells = dofs.active_cells.size();
      AssertDimension(law_of_cell.size(), n_cells);

      // Kernel order: cells sorted by law (stable, so mesh order within a law).
      cell_of_kernel.resize(n_cells);
      std::iota(cell_of_kernel.begin(), cell_of_kernel.end(), 0u);
      std::stable_sort(cell_of_kernel.begin(),
                       cell_of_kernel.end(),
                       [&](const unsigned int a, const unsigned int b) {
                         return law_of_cell[a] < law_of_cell[b];
                       });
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
      indices.resize(8 * n_cells);
      gradients.resize(std::size_t(n_cells) * n_q * 4 * 2);
      centre_gradients.resize(std::size_t(n_cells) * 4 * 2);
      JxW.resize(std::size_t(n_cells) * n_q);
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
              centre_gradients[(std::size_t(k) * 4 + ci.second) * 2]     = g[0];
              centre_gradients[(std::size_t(k) * 4 + ci.second) * 2 + 1] = g[1];
            }
          for (unsigned int i = 0; i < 8; ++i)
            indices[8 * k + i] = dofs.cell_indices[8 * c + i];
          for (unsigned int q = 0; q < n_q; ++q)
            {
              JxW[n_q * k + q] = fe_values.JxW(q);
              for (unsigned int i = 0; i < dofs.fe.n_dofs_per_cell(); ++i)
                {
                  const auto ci = dofs.fe.system_to_component_index(i);
                  if (ci.first != 0)
                    continue;
                  const Tensor<1, 2> g =
                    fe_values.shape_grad_component(i, q, 0);
                  const std::size_t o =
                    ((std::size_t(k) * n_q + q) * 4 + ci.second) * 2;
                  gradients[o]     = g[0];
                  gradients[o + 1] = g[1];
                }
            }
        }

      const unsigned int n_batch = chunk_cells * n_q;
      F_batch.resize(n_batch);
      P_batch.resize(n_batch);
      sigma_zz_batch.resize(n_batch);
      energy_batch.resize(n_batch);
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
      const double *g = &gradients[std::size_t(k) * n_q * 8];
      for (unsigned int q = 0; q < n_q; ++q, g += 8)
        {
          double F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
          for (unsigned int a = 0; a < 4; ++a)
            {
              F00 += ux[a] * g[2 * a];
              F01 += ux[a] * g[2 * a + 1];
              F10 += uy[a] * g[2 * a];
              F11 += uy[a] * g[2 * a + 1];
            }
          F[q][0][0] = F00;
          F[q][0][1] = F01;
          F[q][1][0] = F10;
          F[q][1][1] = F11;
        }
      if (F0 != nullptr)
        {
          const double *g0 = &centre_gradients[std::size_t(k) * 8];
          double        F00 = 1., F01 = 0., F10 = 0., F11 = 1.;
          for (unsigned int a = 0; a < 4; ++a)
            {
              F00 += ux[a] * g0[2 * a];
              F01 += ux[a] * g0[2 * a + 1];
              F10 += uy[a] * g0[2 * a];
              F11 += uy[a] * g0[2 * a + 1];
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
                                   VectorType       *heat_power)
    {
      const double *u_local = u.begin();
      double       *f_local = f.begin();
      const bool    coupled = temperature != nullptr && !temperature_indices.empty();
      Assert(!coupled || heat_power != nullptr, ExcInternalError());
      Sums sums;

      for (const Block &block : blocks)
        {
          const Materials::BulkLaw &law = laws->law(block.law);
          for (unsigned int first = block.begin; first < block.end;
               first += chunk_cells)
            {
              const unsigned int last =
                std::min(first + chunk_cells, block.end);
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
              const unsigned int n_failed =
                law.update(in,
                           ArrayView<const double>(state_old.data() + s0,
                                                   n_p * block.n_state),
                           ArrayView<double>(state_new.data() + s0,
                                             n_p * block.n_state),
                           out);
              if (n_failed > 0 && sums.n_failed == 0)
                sums.failed_cell = cell_of_kernel[first];
              sums.n_failed += n_failed;

              // F-bar: the law's P̄_q become the effective P_q, plus the
              // centre stress T_0 of each cell.
              if (block.f_bar)
                for (unsigned int k = first; k < last; ++k)
                  {
                    const unsigned int i = k - first;
                    T0_batch[i] = FBar::effective_stresses<n_q>(
                      F0_batch[i],
                      &F_batch[i * n_q],
                      &alpha_batch[i * n_q],
                      &JxW[std::size_t(k) * n_q],
                      &P_batch[i * n_q]);
                  }

              // Scatter f_a -= Σ_q P ∇N_a JxW (+ T_0 ∇N_a(X_0) for F-bar),
              // and δ Ẇ^p N_a JxW as heat.
              for (unsigned int k = first; k < last; ++k)
                {
                  const Tensor<2, 2> *P  = &P_batch[(k - first) * n_q];
                  const double       *W  = &energy_batch[(k - first) * n_q];
                  const double       *Wp = &plastic_work_rate[std::size_t(k) * n_q];
                  const double       *g  = &gradients[std::size_t(k) * n_q * 8];
                  const double       *jw = &JxW[std::size_t(k) * n_q];
                  double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};
                  for (unsigned int q = 0; q < n_q; ++q, g += 8)
                    {
                      sums.stored_energy += W[q] * jw[q];
                      sums.plastic_power += Wp[q] * jw[q];
                      const double P00 = P[q][0][0] * jw[q],
                                   P01 = P[q][0][1] * jw[q],
                                   P10 = P[q][1][0] * jw[q],
                                   P11 = P[q][1][1] * jw[q];
                      for (unsigned int a = 0; a < 4; ++a)
                        {
                          fx[a] += P00 * g[2 * a] + P01 * g[2 * a + 1];
                          fy[a] += P10 * g[2 * a] + P11 * g[2 * a + 1];
                        }
                    }
                  if (block.f_bar)
                    {
                      const Tensor<2, 2> &T0 = T0_batch[k - first];
                      const double *g0 = &centre_gradients[std::size_t(k) * 8];
                      for (unsigned int a = 0; a < 4; ++a)
                        {
                          fx[a] += T0[0][0] * g0[2 * a] + T0[0][1] * g0[2 * a + 1];
                          fy[a] += T0[1][0] * g0[2 * a] + T0[1][1] * g0[2 * a + 1];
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

    std::pair<double, double>
    BulkForce::cell_plastic_strain(const unsigned int c) const
    {
      const std::size_t p0 = std::size_t(kernel_of_cell[c]) * n_q;
      double            e = 0, rate = 0, volume = 0;
      for (unsigned int q = 0; q < n_q; ++q)
        {
          const double w = JxW[p0 + q];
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
          wp += JxW[p0 + q] * plastic_work_rate[p0 + q];
          volume += JxW[p0 + q];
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
          const double *g  = &gradients[std::size_t(k) * n_q * 8];
          const double *g0 = &centre_gradients[std::size_t(k) * 8];
          const double *jw = &JxW[std::size_t(k) * n_q];
          if (f_bar)
            T0 = FBar::effective_stresses<n_q>(F0, F, alpha, jw, P);
          for (unsigned int q = 0; q < n_q; ++q, g += 8)
            for (unsigned int a = 0; a < 4; ++a)
              if (node_mask[i] & (1u << a))
                for (unsigned int d = 0; d < 2; ++d)
                  force[d] -=
                    (P[q][d][0] * g[2 * a] + P[q][d][1] * g[2 * a + 1]) * jw[q];
          if (f_bar)
            for (unsigned int a = 0; a < 4; ++a)
              if (node_mask[i] & (1u << a))
                for (unsigned int d = 0; d < 2; ++d)
                  force[d] -= T0[d][0] * g0[2 * a] + T0[d][1] * g0[2 * a + 1];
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
          const double       w = JxW[n_q * k + q];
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

    void
    BulkForce::save_state(const DofTables &dofs, StateRecords &records) const
    {
      std::vector<double> values;
      for (const Block &block : blocks)
        for (unsigned int k = block.begin; k < block.end; ++k)
          {
            const std::size_t s0 =
              block.state_begin + std::size_t(k - block.begin) * n_q * block.n_state;
            values.assign(state_old.begin() + s0,
                          state_old.begin() + s0 + n_q * block.n_state);
            for (const auto *field :
                 {&plastic_strain, &plastic_strain_rate, &plastic_work_rate})
              values.insert(values.end(),
                            field->begin() + std::size_t(k) * n_q,
                            field->begin() + std::size_t(k + 1) * n_q);
            records.put(StateRecords::cell_key(
                          dofs.active_cells[cell_of_kernel[k]]->id()),
                        values);
          }
    }

    void
    BulkForce::load_state(const DofTables &dofs, const StateRecords &records)
    {
      for (const Block &block : blocks)
        for (unsigned int k = block.begin; k < block.end; ++k)
          {
            const std::size_t s0 =
              block.state_begin + std::size_t(k - block.begin) * n_q * block.n_state;
            const std::size_t n_state = n_q * block.n_state;
            const auto       &values  = records.get(
              StateRecords::cell_key(dofs.active_cells[cell_of_kernel[k]]->id()),
              n_state + 3 * n_q);
            std::copy(values.begin(), values.begin() + n_state,
                      state_old.begin() + s0);
            std::copy(values.begin(), values.begin() + n_state,
                      state_new.begin() + s0);
            auto from = values.begin() + n_state;
            for (auto *field :
                 {&plastic_strain, &plastic_strain_rate, &plastic_work_rate})
              {
                std::copy(from, from + n_q, field->begin() + std::size_t(k) * n_q);
                from += n_q;
              }
          }
    }
  } // namespace Physics
} // namespace GrainShear
