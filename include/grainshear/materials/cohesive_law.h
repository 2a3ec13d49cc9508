#ifndef grainshear_materials_cohesive_law_h
#define grainshear_materials_cohesive_law_h

#include <grainshear/materials/facet_strength.h>

#include <cstring>
#include <string>
#include <type_traits>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * The small interface through which the solver sees the law of a
     * grain-boundary point (Sec. 2.1), as it sees a bulk law through
     * BulkLaw: per-facet constants from the facet's strength draw, a point
     * update from the displacement jump, the largest spring stiffness (for
     * the stable Δt) and a few questions about a point's history. The
     * history is a flat array of n_state_variables() doubles per point, owned
     * by the solver as an old/new pair. No mesh, no MPI, no clock.
     *
     * How a law acts decides which physics carries it:
     *  - Activation::intrinsic: a spring from t = 0 (Physics::CohesiveForce);
     *  - Activation::extrinsic: rigid until released, the rigidity held by
     *    Physics::GrainBoundaryTies, which asks the law when a tied point
     *    lets go (holds(), release()) and then applies its update().
     * The laws: CohesiveTriangular (intrinsic, Eqs. 1-2 as printed) and
     * CohesiveExtrinsic (its limit λ_cr → 0); make_cohesive_law() picks one.
     */
    class CohesiveLaw
    {
    public:
      /// How a grain boundary starts to act.
      enum class Activation : unsigned char
      {
        /// Elastic springs of initial slope T_max/(λ_cr δ_n) from t = 0
        /// (Eqs. 1-2 as printed; their stiffness enters the time step).
        intrinsic,
        /// Tied (rigid) until the traction reaches T_max, then Eqs. 1-2 with
        /// λ_cr → 0 (CohesiveExtrinsic): the bulk time step.
        extrinsic
      };

      /**
       * Per-facet constants, computed once from a FacetStrength by facet()
       * and stored by the caller next to the points' histories.
       */
      struct Facet
      {
        /// T_max (Pa).
        double max_traction;
        /// δ_n = 2 G_IC/T_max (m); δ_t = r δ_n.
        double critical_opening;
        /// λ_cr of this facet.
        double lambda_cr;
        /// True if λ_cr was capped at its bound (fixed-k0 mode only).
        bool stiffness_limited;
      };

      /// Tangent stiffnesses per unit area (Pa/m).
      struct Stiffness
      {
        double normal;     ///< k_n = ∂T_n/∂u_n
        double tangential; ///< k_t = ∂T_t/∂u_t
      };

      /// Where a point is on the law (Fig. 2).
      enum class Status : unsigned char
      {
        intact,    ///< reversible (or tied), no damage
        softening, ///< damaging
        failed     ///< no tension, contact (and friction) only
      };

      /// The displacement jump [[u]] = u⁺ − u⁻ in the facet frame (n, t).
      struct Input
      {
        /// u_n = [[u]]·n (m), > 0 opening, < 0 interpenetration.
        double opening = 0.;
        /// u_t = [[u]]·t (m).
        double slip = 0.;
      };

      /**
       * Result of one update. The traction (T_n, T_t) is work conjugate to
       * (u_n, u_t): the force per unit area on the + face is
       * −(T_n n + T_t t), on the − face +(T_n n + T_t t).
       */
      struct Output
      {
        double normal_traction     = 0.; ///< T_n (Pa), > 0 in tension
        double tangential_traction = 0.; ///< T_t (Pa)
        double damage              = 0.; ///< D/G_IC ∈ [0, 1]
        Status status              = Status::intact;
        double dissipated_energy   = 0.; ///< D (J/m²), = new history's
        double friction_work       = 0.; ///< (J/m²), = new history's
        double stored_energy       = 0.; ///< recoverable ψ (J/m²)
      };

      /// What the output of the crack pattern shows of a point.
      struct PointSummary
      {
        double damage;     ///< dissipated energy over G_IC
        double lambda_max; ///< λ_d
        Status status;
      };

      /// Upper bound of n_state_variables() (the callers' scratch size).
      static constexpr unsigned int max_state_variables = 16;

      virtual ~CohesiveLaw() = default;

      /// One line for the log: the law and its constants.
      virtual std::string
      description() const = 0;

      /// Which physics carries the law (class documentation).
      virtual Activation
      activation() const = 0;

      /// Per-facet constants from the facet's strength draw.
      virtual Facet
      facet(const FacetStrength &strength) const = 0;

      /// G_IC (J/m²) of the fracture toughness @p fracture_toughness.
      virtual double
      fracture_energy(const double fracture_toughness) const = 0;

      /**
       * The stiffest spring the law puts between the faces of @p facet
       * (Pa/m), which bounds the stable Δt of an intrinsic law. An
       * extrinsic law answers its intrinsic parent's (the caller's penalty,
       * not this, bounds what its released points stiffen to).
       */
      virtual Stiffness
      initial_stiffness(const Facet &facet) const = 0;

      /// Number of doubles of one point's history.
      virtual unsigned int
      n_state_variables() const = 0;

      /// Write a virgin point's history into @p state.
      virtual void
      initialize_state(double *state) const = 0;

      /**
       * The point law: from the jump @p in and the history @p old, the new
       * history @p now and the tractions and energies @p out. @p old and
       * @p now must not alias. @p penalty_stiffness k_p (Pa/m): the
       * stiffest explicit spring of the caller's step, which an extrinsic
       * law's released points use in compression and friction (an intrinsic
       * law ignores it).
       */
      virtual void
      update(const Facet  &facet,
             const Input  &in,
             const double *old,
             double       *now,
             Output       &out,
             const double  penalty_stiffness) const = 0;

      /// Whether the point with history @p state has failed.
      virtual bool
      failed(const double *state) const = 0;

      /// Damage, λ_d and status of the point with history @p state.
      virtual PointSummary
      summary(const Facet &facet, const double *state) const = 0;

      /**
       * Make the point fail now (a crack opened by another stage, the
       * cooling pre-step), its faces carrying no friction at the current
       * jump @p jump.
       */
      virtual void
      mark_failed(const Input &jump, double *state) const = 0;

      /// @name Extrinsic laws only (the intrinsic ones are never tied)
      /// @{

      /// Whether the point with history @p state is tied.
      virtual bool
      tied(const double *state) const
      {
        (void)state;
        return false;
      }

      /**
       * Whether a tied point holds for any tie traction of magnitude
       * @p traction (Pa) whatever its direction: a cheap test that spares
       * the kinematics of most tied points.
       */
      virtual bool
      holds(const Facet &facet, const double *state, const double traction) const
      {
        (void)facet;
        (void)state;
        (void)traction;
        return false;
      }

      /**
       * Release the tied point @p state if its tie traction
       * (@p normal_traction, @p tangential_traction, Pa) reaches its
       * strength; @p jump is its current jump. Returns whether it was
       * released.
       */
      virtual bool
      release(const Facet  &facet,
              const Input  &jump,
              const double  normal_traction,
              const double  tangential_traction,
              double       *state) const
      {
        (void)facet;
        (void)jump;
        (void)normal_traction;
        (void)tangential_traction;
        (void)state;
        return false;
      }
      /// @}

    protected:
      /// The typed history @p T of a law from its flat doubles, and back.
      template <typename T>
      static constexpr unsigned int
      n_doubles()
      {
        static_assert(std::is_trivially_copyable<T>::value,
                      "a point history is plain data");
        static_assert((sizeof(T) + sizeof(double) - 1) / sizeof(double) <=
                        max_state_variables,
                      "a point history fits max_state_variables");
        return (sizeof(T) + sizeof(double) - 1) / sizeof(double);
      }
      template <typename T>
      static T
      load(const double *state)
      {
        T object;
        std::memcpy(static_cast<void *>(&object), state, sizeof(T));
        return object;
      }
      template <typename T>
      static void
      store(const T &object, double *state)
      {
        std::memcpy(state, static_cast<const void *>(&object), sizeof(T));
      }
    };

    static_assert(std::is_trivially_copyable<CohesiveLaw::Facet>::value,
                  "the per-facet constants live in flat arrays");
  } // namespace Materials
} // namespace GrainShear

#endif
