#ifndef grainshear_physics_bulk_force_h
#define grainshear_physics_bulk_force_h

#include <deal.II/base/tensor.h>

#include <grainshear/materials/law_table.h>
#include <grainshear/physics/dof_tables.h>
#include <grainshear/physics/state_records.h>
#include <grainshear/physics/f_bar.h>

#include <cmath>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Internal forces of the bulk, total Lagrangian:
     *   f_a = −Σ_q P(F_q) ∇_X N_a(X_q) JxW_q,  F_q = I + Σ_a u_a ⊗ ∇_X
     * N_a(X_q), with 2x2 Gauss points. Reference gradients and JxW never change
     * between mesh changes, so reinit() stores them in flat arrays once and the
     * step only gathers, calls the law (in batches of points of one law,
     * through the Materials::BulkLaw interface), and scatters. Nothing is
     * allocated after reinit().
     *
     * The cells of a law whose Materials::LawTable::kinematics() is F-bar
     * (the steel's option) hand the law F̄_q instead of F_q and scatter the
     * exact derivative of Σ_q W(F̄_q) JxW_q (physics/f_bar.h); the reference
     * gradients at the cell centre are stored for them.
     *
     * Two kernels compute the same forces (to round-off):
     * - Kernel::batched (the default): batches of Lanes::width consecutive
     *   cells (in kernel order) side by side, one cell per lane
     *   (materials/lanes.h): the gather into structure-of-arrays, F (and
     *   F̄), the law through Materials::BulkLaw::update_lanes() and the
     *   element forces are lane-parallel; only the scatter into @p f and
     *   the sums go cell by cell, in the scalar kernel's order. A batch may
     *   span laws that share a lane_group() (the grains of the
     *   anisotropic specimen); a batch that straddles two groups is run
     *   once per group with the other lanes idle.
     * - Kernel::scalar: the straightforward kernel, one cell after the
     *   other, the law through Materials::BulkLaw::update() on 64 cells at
     *   a time; kept as the reference the batched kernel is tested against
     *   (tests/bulk_kernel_simd_vs_scalar.cc) and timed against
     *   (contrib/benchmark_elastic.cc).
     * The tables are stored once, in the batched layout (cell k is lane
     * k % width of batch k / width), and both kernels read them.
     */
    class BulkForce
    {
    public:
      static constexpr unsigned int n_q = 4; ///< Gauss points per cell

      /// Which kernel add_internal_forces() runs (class documentation).
      enum class Kernel
      {
        scalar,
        batched
      };

      /**
       * The kernel a new BulkForce starts with: batched, or scalar if the
       * environment variable GRAINSHEAR_BULK_KERNEL is "scalar" (to rerun
       * any test or run with the reference kernel).
       */
      static Kernel
      default_kernel();

      /// Select the kernel of add_internal_forces().
      void
      set_kernel(const Kernel k)
      {
        kernel = k;
      }
      Kernel
      get_kernel() const
      {
        return kernel;
      }

      /**
       * Build the tables for the locally owned cells of @p dofs. Cells are
       * grouped into those that read no ghost DoF and the others
       * (Cells), and by law within each; @p law_of_cell gives, per owned cell (DofTables order),
       * the index into @p laws.
       */
      void
      reinit(const DofTables                 &dofs,
             const Materials::LawTable       &laws,
             const std::vector<unsigned int> &law_of_cell);

      /**
       * Couple to a nodal temperature field: the laws then see T interpolated
       * to the Gauss points, and the plastic heating δ Ẇ^p N_a JxW is added to
       * the nodal heat power. Call after reinit(); @p temperature_dofs must be
       * built on the same triangulation (same owned-cell order).
       */
      void
      couple_temperature(const DofTables &temperature_dofs);

      /// Local sums of one force evaluation.
      struct Sums
      {
        double       stored_energy = 0; ///< Σ W JxW (J/m)
        double       plastic_power = 0; ///< Σ Ẇ^p JxW (W/m)
        /// Σ ∂W/∂T (T − T_last) JxW (J/m): the work of the thermal strains
        /// since the last evaluation with Δt > 0 (laws with
        /// has_thermal_strain(); zero otherwise).
        double thermal_expansion_work = 0;
        unsigned int n_failed      = 0; ///< points whose law update failed
        /// A cell (index into DofTables::active_cells) of the first batch
        /// with a failed point, if n_failed > 0.
        unsigned int failed_cell = 0;
      };

      /**
       * Add the internal forces of all owned cells for displacement @p u
       * (ghosted, local storage) into @p f (local storage, ghosts included;
       * the caller compresses), advancing the laws' history over @p dt.
       * If coupled, @p temperature (ghosted) is what the laws see and the
       * plastic heating is added into @p heat_power (local storage, ghosts
       * included; the caller compresses).
       */
      /// Which owned cells add_internal_forces() evaluates: all, those
      /// that read no ghost DoF of @p u (interior), or the others
      /// (boundary): the interior ones can run while the ghost values are
      /// still being exchanged.
      enum class Cells
      {
        all,
        interior,
        boundary
      };

      Sums
      add_internal_forces(const VectorType &u,
                          VectorType       &f,
                          const double      dt,
                          const VectorType *temperature = nullptr,
                          VectorType       *heat_power  = nullptr,
                          const Cells       cells       = Cells::all);

      /// Equivalent plastic strain and its rate of the last evaluation,
      /// averaged over owned cell @p c (owned-cell number).
      std::pair<double, double>
      cell_plastic_strain(const unsigned int c) const;

      /// Largest ε̇^p (1/s) at the points of owned cell @p c, last evaluation.
      double
      max_plastic_strain_rate(const unsigned int c) const;

      /// Plastic work rate (W/m^3) of the last evaluation, averaged over cell @p c.
      double
      cell_plastic_work_rate(const unsigned int c) const;

      /**
       * Sum over the cells in @p cells (owned-cell numbers) of their force
       * contributions to the nodes flagged in @p node_mask (4 bits per cell):
       * the force those cells exert on those nodes (N/m), local to this rank.
       */
      Tensor<1, 2>
      force_on_nodes(const VectorType                 &u,
                     const std::vector<unsigned int>  &cells,
                     const std::vector<unsigned char> &node_mask) const;

      /// Cell-averaged Cauchy stress {σxx, σyy, σxy, σzz} (Pa) of owned cell k
      /// (for F-bar cells the law's σ at F̄_q).
      std::array<double, 4>
      cell_cauchy_stress(const VectorType &u, const unsigned int k) const;

      /// Smallest det F over the owned cells' points, and the cell where it
      /// occurs.
      std::pair<double, unsigned int>
      min_jacobian(const VectorType &u) const;

      /// Accept the history written by the last add_internal_forces() call as
      /// the old history of the next one (swap of the old/new pair).
      void
      commit_state()
      {
        state_old.swap(state_new);
      }

      /**
       * Owned cell @p c's committed law history (n_q points in QGauss<2>(2)
       * order, the law's history doubles of each point together) and then
       * the last evaluation's ε^p, ε̇^p and Ẇ^p at its points: what a
       * checkpoint or a mesh change carries (physics/history_transfer.h).
       */
      std::vector<double>
      cell_record(const unsigned int c) const;
      /// Set what cell_record() returns (old and new history alike).
      void
      set_cell_record(const unsigned int c, const ArrayView<const double> &values);

      /// The committed law history and the last evaluation's plastic
      /// fields of every owned cell, keyed by cell (checkpoints).
      void
      save_state(const DofTables &dofs, StateRecords &records) const;
      /// What save_state() wrote, for the cells this rank owns now.
      void
      load_state(const DofTables &dofs, const StateRecords &records);

      /// Number of points (all laws) owned by this rank.
      unsigned int
      n_points() const
      {
        return n_q * n_cells;
      }

      /// Bytes held by the tables (for the benchmark's memory per element).
      std::size_t
      memory_consumption() const;

    private:
      static constexpr unsigned int width = Lanes::width;

      /// The two kernels of add_internal_forces(), on kernel cells
      /// cell_begin ... cell_end − 1.
      Sums
      add_internal_forces_scalar(const VectorType &u,
                                 VectorType       &f,
                                 const double      dt,
                                 const VectorType *temperature,
                                 VectorType       *heat_power,
                                 const unsigned int cell_begin,
                                 const unsigned int cell_end);
      Sums
      add_internal_forces_batched(const VectorType &u,
                                  VectorType       &f,
                                  const double      dt,
                                  const VectorType *temperature,
                                  VectorType       *heat_power,
                                 const unsigned int cell_begin,
                                 const unsigned int cell_end);

      /// Index of value @p i of kernel cell @p k in a table with
      /// @p per_cell values per cell, in the batched layout.
      static std::size_t
      lane_index(const unsigned int k,
                 const unsigned int per_cell,
                 const unsigned int i)
      {
        return (std::size_t(k / width) * per_cell + i) * width + k % width;
      }

      /// JxW at point q of kernel cell k.
      double
      jxw(const unsigned int k, const unsigned int q) const
      {
        return JxW[lane_index(k, n_q, q)];
      }

      /// First history double of kernel cell k.
      std::size_t
      state_offset(const unsigned int k) const
      {
        const Block &b = blocks[block_of_kernel[k]];
        return b.state_begin + std::size_t(k - b.begin) * n_q * b.n_state;
      }

      /// A run of consecutive cells (in kernel order) that share one law.
      struct Block
      {
        unsigned int law;
        unsigned int begin, end;  ///< kernel cell range
        std::size_t  state_begin; ///< first history double of the block
        unsigned int n_state;     ///< history doubles per point
        bool         f_bar;       ///< F-bar kinematics (else full)
      };

      /// F at the 4 points of kernel cell k from nodal displacements, and
      /// if @p F0 is given, F at the cell centre.
      void
      deformation_gradients(const double      *u_local,
                            const unsigned int k,
                            Tensor<2, 2>      *F,
                            Tensor<2, 2>      *F0 = nullptr) const;

      /**
       * Stress of one cell's points through its law (no history: output
       * only). @p F receives the deformation gradients the law saw (F̄_q for
       * F-bar cells), @p P the law's stresses; if @p F0 and @p alpha are
       * given, also the centre gradient and the F-bar factors α_q.
       */
      void
      cell_stress(const double      *u_local,
                  const unsigned int k,
                  Tensor<2, 2>      *F,
                  Tensor<2, 2>      *P,
                  double            *sigma_zz,
                  Tensor<2, 2>      *F0    = nullptr,
                  double            *alpha = nullptr) const;

      /// A run of consecutive blocks whose laws share a lane_group() and
      /// whose kinematics agree: the batched kernel's unit.
      struct LaneRun
      {
        unsigned int begin, end; ///< kernel cell range
        bool         f_bar;
        bool         has_state; ///< its laws carry history
      };

      Kernel                     kernel  = default_kernel();
      std::vector<LaneRun>       lane_runs;
      const Materials::LawTable *laws    = nullptr;
      unsigned int               n_cells = 0;
      /// Kernel cells 0 ... n_interior − 1 read no ghost DoF.
      unsigned int n_interior = 0;
      std::vector<Block>         blocks;
      std::vector<unsigned int>
        cell_of_kernel; ///< owned-cell number of kernel cell
      std::vector<unsigned int> kernel_of_cell; ///< inverse of cell_of_kernel
      std::vector<unsigned int> law_of_kernel;  ///< law of each kernel cell
      std::vector<unsigned int> indices; ///< 8 per kernel cell, [node][comp]
      // Batched layout (lane_index()), padded to whole batches with zeros.
      /// Per cell: per point, node: dN/dX, dN/dY (n_q 8 values).
      std::vector<double> gradients;
      /// Per cell, per node: dN/dX, dN/dY at X_0 (8 values).
      std::vector<double> centre_gradients;
      std::vector<double> JxW; ///< per cell, point (m^2 per m)
      std::vector<double> state_old, state_new; ///< law history, by block
      std::vector<unsigned int> block_of_kernel; ///< block of each kernel cell
      /// History written (and discarded) by the output-only evaluations.
      mutable std::vector<double> scratch_state;
      /// Per point, of the last evaluation: ε^p, ε̇^p (1/s), Ẇ^p (W/m^3).
      std::vector<double> plastic_strain, plastic_strain_rate, plastic_work_rate;

      /// Per point: T of the last evaluation (NaN before the first), for
      /// the work of the thermal strains (empty without them).
      std::vector<double> point_temperature;
      /// The temperature of the last evaluation, for the output-only
      /// evaluations (cell_stress()).
      const VectorType *last_temperature = nullptr;
      /// Books ∂W/∂T (T − T_last) JxW at point q of kernel cell k and
      /// remembers T.
      void
      book_thermal_strain(const unsigned int k,
                          const unsigned int q,
                          const double       T,
                          const double       dW_dT,
                          const double       dt,
                          Sums              &sums)
      {
        double &last = point_temperature[std::size_t(k) * n_q + q];
        if (dt > 0. && std::isfinite(last))
          sums.thermal_expansion_work += dW_dT * (T - last) * jxw(k, q);
        last = T;
      }

      // Temperature coupling (empty when not coupled).
      std::vector<unsigned int> temperature_indices; ///< 4 per kernel cell
      std::vector<double>       heating_fraction;    ///< δ per kernel cell
      double                    shape_at_points[n_q][4]; ///< N_a(X_q)

      // Batch scratch, sized once in reinit().
      static constexpr unsigned int chunk_cells = 64;
      std::vector<Tensor<2, 2>>     F_batch, P_batch;
      std::vector<double>           sigma_zz_batch, energy_batch, temperature_batch,
        temperature_derivative_batch;
      // F-bar batch scratch: α_q per point; F_0 and T_0 per cell.
      std::vector<double>           alpha_batch;
      std::vector<Tensor<2, 2>>     F0_batch, T0_batch;
    };
  } // namespace Physics
} // namespace GrainShear

#endif
