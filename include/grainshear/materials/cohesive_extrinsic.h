#ifndef grainshear_materials_cohesive_extrinsic_h
#define grainshear_materials_cohesive_extrinsic_h

#include <grainshear/materials/cohesive_triangular.h>

#include <memory>
#include <type_traits>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * The extrinsic limit λ_cr → 0 of the triangular law of Sec. 2.1
     * (Eqs. 1-2, Fig. 2): a point of a grain boundary is rigid (tied) until
     * its traction reaches T_max, then softens linearly from T_max to zero
     * over the critical opening δ_n = 2 G_IC/T_max, so with the same area
     * G_IC (the paper's "the interface between bodies is intact until the
     * interface traction reaches the maximum value T_max"). A point law: no
     * mesh, no MPI. The tie itself (who is held to whom, the traction it
     * carries) is Physics::GrainBoundaryTies'.
     *
     * <h3>Release (derived from Eqs. 1-2)</h3>
     * With a = ⟨u_n⟩/δ_n, b = ξ u_t/δ_t, λ = √(a² + b²) and T(λ) the
     * envelope, Eqs. 1-2 read T_n = T a/λ, T_t = α (u_t/δ_t) T/λ =
     * (ξ/r) T b/λ (α = ξ²/r, r = δ_t/δ_n), so on every loading path
     *   T_eff = √(⟨T_n⟩² + (r T_t/ξ)²) = T(λ):
     * T_eff is the traction the envelope bounds. A tied point is released when
     * the effective value of its tie traction reaches the current strength
     * T_max (1 − λ_d) (T_max for a virgin point): at T_n = T_max in mode I,
     * at |T_t| = (ξ/r) T_max in mode II (= ξ T_max for δ_t = δ_n, the
     * intrinsic law's peak_shear_traction()), on the ellipse between them in
     * mixed mode. Compression does not count (⟨T_n⟩, like λ ignores u_n < 0):
     * a compressed point is released by shear only.
     *
     * <h3>Softening (no traction jump)</h3>
     * At release the point stores its jump s (the reference of the episode)
     * and the direction of its tie traction in the scaled plane,
     * d = (⟨T_n⟩, r T_t/ξ)/T_eff, and is placed where the intrinsic law
     * would be at its peak along d: the scaled vector
     *   z = (⟨u_n − s_n⟩/δ_n, ξ (u_t − s_t)/δ_t) + λ_r d
     * starts at |z| = λ_r, λ_r = min(λ_cr of the facet, Critical lambda)
     * (regularization(); 0.01 by default, at most the intrinsic peak), and
     * λ_d = λ_0 + |z|_max − λ_r (λ_0 the λ_d at release). On the envelope
     * the tractions are Eqs. 1-2 with their rising branch replaced by the
     * tie and the same G_IC: along z, of effective value T_max (1 − λ_d),
     *   T_n = T_max (1 − λ_d) z_a/|z|,   T_t = (ξ/r) T_max (1 − λ_d) z_b/|z|,
     * zero when the opening since release reaches δ_n (δ_t/ξ in mode II). So
     * the first traction after release is the tie traction's direction at
     * magnitude T_max: continuous in magnitude and direction, as Papoulia et
     * al. (2003) require (without the offset the direction would jump to
     * that of the first, arbitrary, opening increment). The work done is
     * δ_n ∫ T d|z|: a monotonic path absorbs Φ(λ_d) = G_IC (2 λ_d − λ_d²),
     * G_IC at failure, in mode I, II or mixed, whatever λ_r is.
     *
     * <h3>Unloading (choice made here)</h3>
     * Fig. 2 unloads towards the origin with the secant S = T(λ_d)/|z|_max,
     * a spring of slope S/δ_n (times ξ²/r² in shear) that grows without bound
     * as the opening since release goes to 0. Where that slope is below the
     * penalty stiffness k_p, which the caller chooses as the stiffest spring
     * the time step takes (Physics::GrainBoundaryTies), the point unloads and
     * reloads along the secant towards the origin of z, as in Fig. 2, with
     * the recoverable energy ½ S δ_n (|z|² − λ_r²) (never more than the work
     * done since release, so no energy is created). Where it is stiffer
     * (barely opened points; at the bulk step with the defaults, those below
     * λ_d ≈ 0.7 at h = 0.5 µm), an explicit spring would be unstable and any
     * softer one would have to be preloaded at release, creating energy: the
     * point is tied again instead, rigid at its current jump (a residual
     * opening below λ_d δ_n), and released again when its tie traction
     * reaches T_max (1 − λ_d), in any direction, starting a new episode from
     * there (λ_0 = λ_d, s the current jump, d the new tie traction's
     * direction). Such a point, unlike Fig. 2, accumulates damage along a
     * reversed path (a full reversal costs what the same opening forward
     * would).
     *
     * It is tied again only once |z| has fallen back by more than a band of
     * λ_r below its maximum; inside the band the traction keeps its value
     * T_max (1 − λ_d) along z (a plateau: back and forth inside it is
     * conservative, the potential T_max (1 − λ_d) δ_n (|z| − |z|_max) ≤ 0 is
     * stored energy), so the high-frequency jitter of the nodes does not tie
     * and release a point every step (without the band the mode-I bar of
     * the tests lost 5 % of G_IC to that). What the plateau gave back before
     * a point is tied again is subtracted from its dissipation
     * (State::returned_energy), so that dissipated plus stored energy is the
     * work done on the point.
     *
     * <h3>Compression and failed points</h3>
     * A tied point is rigid in compression too. A released point (opening or
     * failed) resists interpenetration u_n < 0 with a penalty
     * T_n = k_p u_n, and a failed one (λ_d ≥ 1) carries Coulomb friction
     * (coefficient μ) by the same return mapping as the intrinsic law, with
     * the sticking stiffness k_p.
     */
    class CohesiveExtrinsic : public CohesiveLaw
    {
    public:
      /// Where a point is.
      enum class Mode : unsigned char
      {
        tied,    ///< rigid: the tie holds it (virgin, or unloaded)
        opening, ///< released, on the envelope T_max (1 − λ_d)
        failed   ///< λ_d ≥ 1: penalty contact and friction only
      };

      /// History of one point (trivially copyable, old/new pairs).
      struct State
      {
        /// λ_d, the damage variable (≥ 0; failed at 1).
        double lambda_max = 0.;
        /// λ_d when the current episode began (λ_0).
        double episode_start = 0.;
        /// The jump s at the start of the episode (m): opening, slip.
        double reference_opening = 0.;
        double reference_slip    = 0.;
        /// Scaled direction of the traction at release, (d_a, d_b).
        double direction_a = 1.;
        double direction_b = 0.;
        /// Work given back by the plateau before the point was tied again
        /// (J/m², see the unloading band).
        double returned_energy = 0.;
        /// Friction slip (m) and work (J/m²) on the failed faces.
        double friction_slip = 0.;
        double friction_work = 0.;
        Mode   mode          = Mode::tied;
      };

      /// @p law supplies the per-facet constants and ξ, r, μ (copied).
      explicit CohesiveExtrinsic(const CohesiveTriangular &law);

      /// @name The CohesiveLaw interface (the State as flat doubles)
      /// @{
      std::string
      description() const override;
      Activation
      activation() const override
      {
        return Activation::extrinsic;
      }
      /// The intrinsic law's per-facet constants.
      Facet
      facet(const FacetStrength &strength) const override
      {
        return law.facet(strength);
      }
      double
      fracture_energy(const double fracture_toughness) const override
      {
        return law.fracture_energy(fracture_toughness);
      }
      /// The intrinsic law's (the released points use the caller's k_p).
      Stiffness
      initial_stiffness(const Facet &facet) const override
      {
        return law.initial_stiffness(facet);
      }
      unsigned int
      n_state_variables() const override
      {
        return n_doubles<State>();
      }
      void
      initialize_state(double *state) const override
      {
        store(State(), state);
      }
      void
      update(const Facet  &facet,
             const Input  &in,
             const double *old,
             double       *now,
             Output       &out,
             const double  penalty_stiffness) const override;
      /// Mode::failed.
      bool
      failed(const double *state) const override;
      /// Φ(λ_d) less what the plateau gave back, over G_IC; softening once
      /// released.
      PointSummary
      summary(const Facet &facet, const double *state) const override;
      /// λ_d = 1, Mode::failed.
      void
      mark_failed(const Input &jump, double *state) const override;
      bool
      tied(const double *state) const override;
      bool
      holds(const Facet  &facet,
            const double *state,
            const double  traction) const override
      {
        return holds(facet, load<State>(state), traction);
      }
      bool
      release(const Facet  &facet,
              const Input  &jump,
              const double  normal_traction,
              const double  tangential_traction,
              double       *state) const override;
      /// @}

      /// T_eff = √(⟨T_n⟩² + (r T_t/ξ)²) (Pa): what the envelope bounds.
      double
      effective_traction(const double normal_traction,
                         const double tangential_traction) const;

      /// λ_r = min(λ_cr of @p facet, Parameters::lambda_cr): the offset of
      /// the release point and the width of the unloading band (in λ).
      double
      regularization(const CohesiveTriangular::Facet &facet) const;

      /// T_max (1 − λ_d)⁺: the effective traction that releases @p s.
      double
      strength(const CohesiveTriangular::Facet &facet, const State &s) const;

      /**
       * Whether a tied point @p s holds for any tie traction of magnitude
       * @p traction (Pa), whatever its direction: the effective traction
       * is at most |T| max(1, δ_t/δ_n / ξ), here below strength(). A cheap
       * test that spares the kinematics of most tied points.
       */
      bool
      holds(const CohesiveTriangular::Facet &facet,
            const State                     &s,
            const double                     traction) const
      {
        return traction *
                 std::max(1., law.parameters.critical_slip_ratio /
                                law.parameters.xi) <
               strength(facet, s);
      }

      /**
       * Release the tied point @p s if the tie traction (@p normal_traction,
       * @p tangential_traction, Pa) reaches strength(); @p jump is its
       * current jump (the reference of the new episode). Returns whether it
       * was released. Failed or already released points are left alone.
       */
      bool
      release(const CohesiveTriangular::Facet &facet,
              const CohesiveTriangular::Input &jump,
              const double                     normal_traction,
              const double                     tangential_traction,
              State                           &s) const;

      /**
       * The point law of a point, for jump @p in: from @p old the new history
       * @p now and the tractions and energies @p out (tied points: zero
       * traction, the tie carries it). An opening point that unloads past
       * the band with a secant stiffer than @p penalty_stiffness comes back
       * tied (now.mode == Mode::tied) with zero traction. k_p (Pa/m, > 0):
       * the stiffest explicit spring the caller's step takes, for the secant
       * test, compression and friction. @p old and @p now must not alias.
       */
      void
      update(const CohesiveTriangular::Facet  &facet,
             const CohesiveTriangular::Input  &in,
             const State                      &old,
             State                            &now,
             CohesiveTriangular::Output       &out,
             const double                      penalty_stiffness) const;

      /// Φ(λ_d) = G_IC (2 λ_d − λ_d²) for λ_d < 1, G_IC beyond (J/m²): the
      /// dissipation of a monotonic path.
      static double
      dissipated_energy(const double fracture_energy, const double lambda_max);

      /// The intrinsic law of which this is the limit λ_cr → 0.
      const CohesiveTriangular law;
    };

    /**
     * The grain-boundary law of @p parameters: CohesiveTriangular for
     * Activation::intrinsic, CohesiveExtrinsic of it for extrinsic.
     */
    std::unique_ptr<const CohesiveLaw>
    make_cohesive_law(const CohesiveTriangular::Parameters &parameters);

    static_assert(std::is_trivially_copyable<CohesiveExtrinsic::State>::value,
                  "the extrinsic history lives in flat arrays");
  } // namespace Materials
} // namespace GrainShear

#endif
