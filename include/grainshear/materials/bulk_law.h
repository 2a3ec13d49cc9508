#ifndef grainshear_materials_bulk_law_h
#define grainshear_materials_bulk_law_h

#include <deal.II/base/array_view.h>
#include <deal.II/base/tensor.h>

#include <grainshear/materials/lanes.h>

#include <string>

namespace GrainShear
{
  namespace Materials
  {
    using dealii::ArrayView;
    using dealii::Tensor;

    /**
     * What the solver hands a bulk law for a batch of material points
     * (plane strain, total Lagrangian). Every array has one entry per point.
     */
    struct BulkInput
    {
      /// Deformation gradient F (in-plane 2x2 block; F_zz = 1, plane strain).
      ArrayView<const Tensor<2, 2>> deformation_gradient;
      /// Temperature T (K) at the points (may be empty for laws that ignore
      /// it).
      ArrayView<const double> temperature;
      /// Time step Δt (s) from the previous state to this one.
      double time_step = 0.;
    };

    /**
     * What a bulk law returns for a batch of points. The arrays are owned by
     * the caller (allocated once per mesh), so the law never allocates.
     */
    struct BulkOutput
    {
      /// First Piola-Kirchhoff stress P = F S (Pa), in-plane block.
      ArrayView<Tensor<2, 2>> first_piola;
      /// Out-of-plane Cauchy stress σ_zz (Pa), needed for von Mises and output.
      ArrayView<double> sigma_zz;
      /// Stored (elastic) energy per reference volume (J/m^3).
      ArrayView<double> stored_energy_density;
      /// Plastic work rate per reference volume Ẇ^p (W/m^3); zero for elastic
      /// laws.
      ArrayView<double> plastic_work_rate;
      /// Optional (may be empty): equivalent plastic strain ε^p after the
      /// update, and its rate ε̇^p (1/s) over the step; zero for elastic laws.
      ArrayView<double> plastic_strain;
      ArrayView<double> plastic_strain_rate;
      /// Optional (may be empty): ∂W/∂T at fixed F (J/m^3/K), nonzero only
      /// with thermal expansion; the solver books ∂W/∂T ΔT as the work of
      /// thermal expansion.
      ArrayView<double> temperature_derivative;
    };

    class BulkLaw;

    /**
     * A batch of the lane-parallel kernel (Physics::BulkForce,
     * Kernel::batched): the n_q = 4 Gauss points of Lanes::width cells, in
     * structure-of-arrays layout, [point][component][lane] (components of F
     * and P row-major: 00, 01, 10, 11). Only lanes lane_begin ... lane_end - 1
     * are cells of the batch; the others hold F = I (and valid history
     * pointers) so that a law may compute them along and the kernel drops
     * them. The lanes may belong to different laws that share one
     * BulkLaw::lane_group(); @p law names each lane's law.
     */
    struct LaneInput
    {
      static constexpr unsigned int width = Lanes::width;
      static constexpr unsigned int n_q   = 4;

      alignas(64) double deformation_gradient[n_q][4][width];
      /// T (K) at the points; used only if has_temperature.
      alignas(64) double temperature[n_q][width];
      bool         has_temperature = false;
      double       time_step       = 0.;
      unsigned int lane_begin = 0, lane_end = width;
      /// The law of each lane (all lanes, also the unused ones).
      const BulkLaw *law[width];
      /// Per lane, the old and new history of the cell's n_q points
      /// (n_q n_state_variables() doubles, point after point); unused lanes
      /// point to a valid old history and to scratch for the new one.
      const double *old_state[width];
      double       *new_state[width];
    };

    /// What a law returns for a LaneInput, in the same layout.
    struct LaneOutput
    {
      static constexpr unsigned int width = Lanes::width;
      static constexpr unsigned int n_q   = 4;

      alignas(64) double first_piola[n_q][4][width];
      alignas(64) double sigma_zz[n_q][width];
      alignas(64) double stored_energy_density[n_q][width];
      alignas(64) double plastic_work_rate[n_q][width];
      alignas(64) double plastic_strain[n_q][width];
      alignas(64) double plastic_strain_rate[n_q][width];
      /// ∂W/∂T at fixed F (J/m^3/K), as BulkOutput::temperature_derivative.
      alignas(64) double temperature_derivative[n_q][width];
      /// The first lane with a point the law could not update (set by
      /// update_lanes() when it returns a nonzero count), for the stop
      /// diagnostic to name the right cell.
      unsigned int first_failed_lane = 0;
    };

    /**
     * The small interface through which the solver sees a bulk constitutive
     * law: a batch point update, the mass density and the fastest wave speed
     * (for the stable time step). History, if any, is a flat array of
     * n_state_variables() doubles per point, owned by the solver as an
     * old/new pair: the law reads old and writes new, never both.
     */
    class BulkLaw
    {
    public:
      virtual ~BulkLaw() = default;

      /// Human-readable description (name and key constants) for the log.
      virtual std::string
      description() const = 0;

      /// Reference mass density ρ0 (kg/m^3).
      virtual double
      density() const = 0;

      /// Largest in-plane elastic wave speed (m/s), for the stable Δt.
      virtual double
      max_wave_speed() const = 0;

      /// Whether the law's stress depends on the temperature through a
      /// thermal strain (then the solver books the work ∂W/∂T ΔT).
      virtual bool
      has_thermal_strain() const
      {
        return false;
      }

      /// Number of history doubles per material point (0 for elastic laws).
      virtual unsigned int
      n_state_variables() const
      {
        return 0;
      }

      /// Write the initial history of one point into @p state.
      virtual void
      initialize_state(ArrayView<double> state) const
      {
        (void)state;
      }

      /**
       * Update a batch of points. @p old_state and @p new_state hold
       * n_state_variables() doubles per point, point after point.
       * Returns the number of points at which a local iteration failed to
       * converge (0 on success): the caller decides what to do with it.
       */
      virtual unsigned int
      update(const BulkInput        &in,
             ArrayView<const double> old_state,
             ArrayView<double>       new_state,
             BulkOutput             &out) const = 0;

      /**
       * Laws that return the same key here may share the lanes of one
       * LaneInput, and have the same dynamic type: update_lanes() of the
       * first lane's law is called and reads each lane's constants from
       * LaneInput::law. The default, the law itself, shares with no other.
       */
      virtual const void *
      lane_group() const
      {
        return this;
      }

      /**
       * Update the points of a LaneInput (all lanes; only lane_begin ...
       * lane_end − 1 count, and only those are counted as failed).
       * Returns the number of failed points, as update() does.
       *
       * The default is the scalar fallback: each used lane's law runs
       * update() on that cell's points, so every law works in the batched
       * kernel; the elastic laws and the elastic branch of the J2 law
       * override it with lane-parallel code (source/materials/bulk_law.cc).
       */
      virtual unsigned int
      update_lanes(const LaneInput &in, LaneOutput &out) const;
    };
  } // namespace Materials
} // namespace GrainShear

#endif
