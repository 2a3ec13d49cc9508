#ifndef grainshear_materials_cohesive_triangular_h
#define grainshear_materials_cohesive_triangular_h

#include <grainshear/materials/cohesive_law.h>

#include <string>
#include <type_traits>

namespace dealii
{
  class ParameterHandler;
}

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Irreversible triangular cohesive law of the grain boundaries (Sec. 2.1,
     * Eqs. 1-2, Fig. 2): a point law of one zero-thickness interface point,
     * taking the opening u_n and slip u_t (m) and returning the tractions
     * (Pa). No mesh, no MPI, no clock.
     *
     * <h3>Equations as implemented</h3>
     * Effective opening, with only the opening part of u_n:
     *   λ = √((⟨u_n⟩/δ_n)² + ξ²(u_t/δ_t)²),  ⟨x⟩ = max(x, 0),
     * and its history maximum λ_d = max over the past of λ (the paper calls
     * both λ_d). The envelope of Fig. 2:
     *   T(λ) = T_max λ/λ_cr                  for λ ≤ λ_cr,
     *   T(λ) = T_max (1 − λ)/(1 − λ_cr)       for λ_cr < λ ≤ 1,  0 beyond.
     * With the secant S = T(λ̂)/λ̂, λ̂ = max(λ_d, λ_cr), the tractions are
     *   T_n = S u_n/δ_n        (u_n ≥ 0),    T_t = α S u_t/δ_t,
     *   T_n = k_n u_n          (u_n < 0),    k_n = T_max/(λ_cr δ_n),
     * with α = ξ² δ_n/δ_t. On loading (λ = λ_d) these are Eq. 1 for
     * λ ≤ λ_cr and Eq. 2 for λ_cr < λ ≤ 1, as printed; on unloading and
     * reloading below λ_d the traction follows the line to the origin with
     * the reduced stiffness S (Fig. 2).
     *
     * Eqs. 1-2 are the gradient of the potential Φ(u) = δ_n ∫₀^λ T(l) dl:
     * T_n = ∂Φ/∂u_n = (u_n/δ_n) T/λ and T_t = ∂Φ/∂u_t = α (u_t/δ_t) T/λ.
     * Hence (doc/model.md) the work of separation is Φ(1) =
     * ½ T_max δ_n = G_IC on every monotonic path, mode I, mode II or mixed,
     * whatever ξ, δ_t and λ_cr are, given δ_n = 2 G_IC/T_max and
     * G_IC = K_IC²(1 − ν²)/E (plane strain). ξ and δ_t only set the peak shear
     * traction ξ (δ_n/δ_t) T_max and the critical slip δ_t/ξ (pure mode II).
     * The paper's "ξ² = G_IIC/G_IC" does not follow from its equations; this
     * law implements the equations.
     *
     * Energy, per unit reference area: the recoverable part is
     * ψ = ½ S δ_n λ² + ½ k_n ⟨−u_n⟩², the dissipated part is the area between
     * the loading curve and the unloading line at λ_d,
     * D = Φ(λ_d) − ½ δ_n T(λ_d) λ_d = G_IC (λ_d − λ_cr)/(1 − λ_cr) for
     * λ_cr ≤ λ_d ≤ 1 (0 below, G_IC beyond): closed form, no integration
     * error. The reported damage is D/G_IC ∈ [0, 1].
     *
     * Compression (u_n < 0): the normal traction keeps the initial stiffness
     * and never damages (λ ignores u_n < 0), on intact, softening and failed
     * facets alike; the slip still damages through ξ u_t/δ_t. Large
     * interpenetration after large sliding is the contact algorithm's job
     * (Sec. 2.1 last paragraphs), not this law's.
     *
     * Failed facets (λ_d ≥ 1): no tension (T_n = 0 for u_n ≥ 0), the
     * compressive penalty k_n u_n stays, and optional Coulomb friction with
     * coefficient μ acts on the slip. Choice made here: return mapping, not
     * regularization. The faces stick through an elastic tangential spring of
     * the initial tangential stiffness k_t about a friction slip s (history),
     * set equal to u_t at failure (so friction starts from zero traction,
     * where the cohesive shear traction ended):
     *   trial τ* = k_t (u_t − s_old);  if |τ*| ≤ μ ⟨−T_n⟩: T_t = τ*, s = s_old;
     *   else T_t = μ ⟨−T_n⟩ sign τ*, s = u_t − T_t/k_t.
     * Closed form, no iteration. The friction work increment is
     * |T_t| |s − s_old| (backward Euler: first order in the step, never
     * negative; exact while the pressure is constant). With μ = 0 the failed
     * faces carry no shear. Before failure there is no friction.
     *
     * Nothing here iterates, so there is no convergence to fail; update()
     * cannot fail for finite input.
     *
     * <h3>Stiffness and the stable time step</h3>
     * The largest tangent stiffnesses a facet ever shows are the initial ones,
     * k_n = T_max/(λ_cr δ_n) = T_max²/(2 λ_cr G_IC) and
     * k_t = α T_max/(λ_cr δ_t) = (ξ²/r²) k_n with r = δ_t/δ_n (the softening
     * slope T_max/((1 − λ_cr) δ_n) is smaller as long as λ_cr ≤ ½, and
     * negative), so initial_stiffness() bounds the cohesive contribution to
     * the explicit time-step limit. In a 1-D chain of elements of size h and
     * modulus E, the interface spring compares with the bulk as k_n h/E:
     * the local mode of the two half-masses (lumped mass) lowers the stable
     * Δt by the factor √(½ + k_n h/E) when that exceeds 1; a grain
     * of size d loses a fraction E/(k_n d) of its stiffness (wave speeds drop
     * by about half of that). Defaults (T_max = 5 GPa, K_IC = 1.7 MPa·√m,
     * E, ν below): G_IC = 5.92 J/m², δ_n = 2.37 nm, k_n = 2.1e20 Pa/m at
     * λ_cr = 0.01, i.e. E/(k_n d) = 1.1e-3 for d = 2 µm and k_n h/E ≈ 112
     * (Δt / 10.6) for h = 0.25 µm. λ_cr trades the one against the other
     * (Sec. 2.1 last paragraph asks that wave speeds stay unchanged; the
     * paper prints no value).
     *
     * Instead of a fixed λ_cr, the initial slope can be fixed
     * (Parameters::initial_stiffness = k0 > 0): each facet then gets
     * λ_cr = T_max/(k0 δ_n), so every facet has the same k_n and the Weibull
     * tails do not set the time step. A facet for which that λ_cr would
     * exceed Parameters::max_lambda_cr gets λ_cr = max_lambda_cr and a stiffer
     * slope, and says so (Facet::stiffness_limited): T_max and G_IC are kept.
     */
    class CohesiveTriangular : public CohesiveLaw
    {
    public:
      /// Facet-independent constants; per-facet T_max, K_IC come separately.
      struct Parameters
      {
        /// Intrinsic (default, the paper's law) or extrinsic activation.
        Activation activation = Activation::intrinsic;
        /**
         * Young's modulus E (Pa) in G_IC = K_IC²(1 − ν²)/E. Default: the
         * Voigt-Reuss-Hill average of the alumina crystal of Table 1
         * (473.1 GPa); the paper gives no isotropic value.
         */
        double youngs_modulus = 473.1e9;
        /// Poisson ratio ν in G_IC (Hill average of Table 1: 0.178).
        double poisson_ratio = 0.178;
        /// ξ in λ (Eqs. 1-2); > 0; the paper gives no value: 1.
        double xi = 1.;
        /// r = δ_t/δ_n (> 0); the paper gives no value: 1.
        double critical_slip_ratio = 1.;
        /// λ_cr, the λ of peak traction, in (0, 1), unless k0 > 0 (below).
        double lambda_cr = 0.01;
        /// k0 (Pa/m): if > 0, fix the initial normal slope instead of λ_cr.
        double initial_stiffness = 0.;
        /// Upper bound of the per-facet λ_cr when initial_stiffness > 0.
        double max_lambda_cr = 0.5;
        /// Coulomb coefficient μ ≥ 0 on failed facets (0: frictionless).
        double friction_coefficient = 0.;
        /// Solver option, not used by the law: failed facets' faces join
        /// the crack-face contact (Physics::CrackFaceContact) and their
        /// points carry no force.
        bool crack_face_contact = true;
        /// Floor δ_min (m) on δ_n = 2 G_IC/T_max: a facet below it gets
        /// δ_n = δ_min (G_IC raised to ½ T_max δ_min, T_max kept). 0: the
        /// draws as they come (the paper's independent Weibull T_max, K_IC).
        double minimum_critical_opening = 0.;

        /**
         * Declare the entries in the current subsection of @p prm (paper
         * units: GPa, GPa/µm).
         */
        static void
        declare_parameters(dealii::ParameterHandler &prm);

        /// Read the entries declared above, converting to SI.
        void
        parse_parameters(dealii::ParameterHandler &prm);
      };

      /**
       * History of one interface point, held by the caller as an old/new
       * pair in flat arrays. Default-constructed = virgin facet.
       */
      struct State
      {
        /// λ_d: maximum of λ over the history (dimensionless, ≥ 0).
        double lambda_max = 0.;
        /// Cohesive energy dissipated so far, D (J/m²), ≤ G_IC.
        double dissipated_energy = 0.;
        /// Friction slip s (m): equals u_t until failure, then the slip at
        /// which the sticking faces carry no shear.
        double friction_slip = 0.;
        /// Energy dissipated by friction on the failed faces (J/m²).
        double friction_work = 0.;
      };

      /// Checks the parameters by AssertThrow.
      explicit CohesiveTriangular(const Parameters &parameters);

      /// G_IC = K_IC²(1 − ν²)/E (J/m²), plane strain.
      double
      fracture_energy(const double fracture_toughness) const override;

      /// Per-facet constants: δ_n = 2 G_IC/T_max, λ_cr (fixed or from k0).
      Facet
      facet(const FacetStrength &strength) const override;

      /// Activation::intrinsic.
      Activation
      activation() const override
      {
        return Activation::intrinsic;
      }

      /**
       * Initial (and largest) tangent stiffnesses of @p facet:
       * k_n = T_max/(λ_cr δ_n), k_t = α T_max/(λ_cr δ_t). For the solver's
       * stiffness ratio k h/E and its time-step limit.
       */
      Stiffness
      initial_stiffness(const Facet &facet) const override;

      /// Peak shear traction in pure mode II, ξ (δ_n/δ_t) T_max (Pa).
      double
      peak_shear_traction(const Facet &facet) const;

      /// Slip at failure in pure mode II, δ_t/ξ (m).
      double
      critical_slip(const Facet &facet) const;

      /// λ for the jump @p in (only the opening part of u_n counts).
      double
      effective_opening(const Facet &facet, const Input &in) const;

      /// The envelope T(λ)/T_max of Fig. 2.
      static double
      envelope(const double lambda, const double lambda_cr);

      /**
       * The point law: from the jump @p in and the history @p old of the
       * facet point, the new history @p now and the tractions and energies
       * @p out. @p old and @p now must not alias. Closed form: cannot fail to
       * converge.
       */
      void
      update(const Facet &facet,
             const Input &in,
             const State &old,
             State       &now,
             Output      &out) const;

      /// @name The CohesiveLaw interface, on the State as flat doubles
      /// @{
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
      /// update() above; @p penalty_stiffness is not used.
      void
      update(const Facet  &facet,
             const Input  &in,
             const double *old,
             double       *now,
             Output       &out,
             const double  penalty_stiffness) const override;
      /// λ_d ≥ 1.
      bool
      failed(const double *state) const override;
      /// D/G_IC, λ_d; softening once λ_d > λ_cr.
      PointSummary
      summary(const Facet &facet, const double *state) const override;
      /// λ_d = 1, the friction slip at the current slip.
      void
      mark_failed(const Input &jump, double *state) const override;
      /// @}

      /// Traction and friction slip after friction_return().
      struct Friction
      {
        double traction; ///< T_t (Pa)
        double slip;     ///< new friction slip s (m)
      };

      /**
       * Coulomb friction on failed faces by return mapping (class
       * documentation): the sticking spring @p sticking_stiffness k_t about
       * the friction slip @p friction_slip s_old gives the trial
       * k_t (@p slip − s_old); beyond μ ⟨−@p normal_traction⟩ it returns to
       * the cone. Closed form.
       */
      Friction
      friction_return(const double sticking_stiffness,
                      const double slip,
                      const double friction_slip,
                      const double normal_traction) const;

      /// One line for the log: ξ, δ_t/δ_n, λ_cr or k0, μ, E, ν.
      std::string
      description() const override;

      const Parameters parameters;
      /// α = ξ² δ_n/δ_t = ξ²/r (facet independent).
      const double alpha;
    };

    static_assert(std::is_trivially_copyable<CohesiveTriangular::State>::value,
                  "the cohesive history lives in flat arrays");
  } // namespace Materials
} // namespace GrainShear

#endif
