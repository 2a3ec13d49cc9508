#ifndef grainshear_materials_j2_thermoviscoplastic_h
#define grainshear_materials_j2_thermoviscoplastic_h

#include <deal.II/base/config.h>

#include <grainshear/materials/bulk_law.h>
#include <grainshear/materials/hencky_strain.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace GrainShear
{
  namespace Materials
  {
    namespace J2Internal
    {
      /// A B for 2x2 tensors (helpers of J2Thermoviscoplastic only).
      DEAL_II_ALWAYS_INLINE inline Tensor<2, 2>
      multiply_2x2(const Tensor<2, 2> &A, const Tensor<2, 2> &B)
      {
        Tensor<2, 2> C;
        C[0][0] = A[0][0] * B[0][0] + A[0][1] * B[1][0];
        C[0][1] = A[0][0] * B[0][1] + A[0][1] * B[1][1];
        C[1][0] = A[1][0] * B[0][0] + A[1][1] * B[1][0];
        C[1][1] = A[1][0] * B[0][1] + A[1][1] * B[1][1];
        return C;
      }

      /// Inverse of a 2x2 tensor with determinant @p det.
      DEAL_II_ALWAYS_INLINE inline Tensor<2, 2>
      inverse_2x2(const Tensor<2, 2> &A, const double det)
      {
        const double inv = 1. / det;
        Tensor<2, 2> B;
        B[0][0] = inv * A[1][1];
        B[0][1] = -inv * A[0][1];
        B[1][0] = -inv * A[1][0];
        B[1][1] = inv * A[0][0];
        return B;
      }

      /**
       * Below this magnitude expm1_series() and log1p_series() replace the
       * library functions: their truncation errors are then below 1e-17
       * relative (5e-20 and 2e-18), far below the round-off of the sums the
       * results enter.
       */
      constexpr double series_limit = 1. / 128.;

      /// Below this magnitude (2^-20) degree 3 suffices for the same
      /// accuracy (truncation errors 4e-20 and 2e-19); most arguments of an
      /// explicit step are that small.
      constexpr double tiny_limit = 1. / 1048576.;

      /// expm1(z) for |z| ≤ series_limit: Taylor polynomial of degree 7 (in
      /// Estrin's form, whose latency is that of degree 3 by Horner), or 3.
      DEAL_II_ALWAYS_INLINE inline double
      expm1_series(const double z)
      {
        if (std::abs(z) <= tiny_limit)
          return z * (1. + z * (1. / 2. + z * (1. / 6.)));
        const double z2 = z * z;
        const double z4 = z2 * z2;
        return z * ((1. + z * (1. / 2.)) + z2 * (1. / 6. + z * (1. / 24.)) +
                    z4 * ((1. / 120. + z * (1. / 720.)) + z2 * (1. / 5040.)));
      }

      /// log1p(w) for |w| ≤ series_limit: Taylor polynomial of degree 8
      /// (Estrin's form), or 3.
      DEAL_II_ALWAYS_INLINE inline double
      log1p_series(const double w)
      {
        if (std::abs(w) <= tiny_limit)
          return w * (1. - w * (1. / 2. - w * (1. / 3.)));
        const double w2 = w * w;
        const double w4 = w2 * w2;
        return w * ((1. - w * (1. / 2.)) + w2 * (1. / 3. - w * (1. / 4.)) +
                    w4 * ((1. / 5. - w * (1. / 6.)) +
                          w2 * (1. / 7. - w * (1. / 8.))));
      }

      /// log1p(w), by the series where it is exact, else by std::log1p.
      DEAL_II_ALWAYS_INLINE inline double
      log1p_fast(const double w)
      {
        return (std::abs(w) <= series_limit) ? log1p_series(w) : std::log1p(w);
      }

      /// exp(z), by the series where it is exact, else by std::exp.
      DEAL_II_ALWAYS_INLINE inline double
      exp_fast(const double z)
      {
        return (std::abs(z) <= series_limit) ? 1. + expm1_series(z) :
                                               std::exp(z);
      }

      /**
       * The iterates of the local solve of J2Thermoviscoplastic (class
       * documentation) for one point: Δε^p(u) = S (1 − e^(−u)) with
       * S = σ̄_tr/(3μ), and the two logarithms of r(u):
       * L = ln((ρ + Δε^p)/(ρ + Δ_b)) with ρ = ε̇0 Δt, relative to the bracket
       * end Δ_b (so that r needs ln(σ̄_tr/s_n) only where Δ_b = Δ_ri), and
       * L_h = ln(1 + Δε^p/c_h) with c_h = ε0 + ε^p_n.
       */
      struct ReturnMapping
      {
        double strain_scale;        ///< S
        double delta_b;             ///< Δ_b
        double inv_rate_b;          ///< 1/(ρ + Δ_b)
        double inv_hardening_scale; ///< 1/c_h

        /// One iterate and what r(u) and its derivatives need of it.
        struct Iterate
        {
          double u, exp_u, expm1_u, delta, L, L_h;
        };

        /// The iterate at u, with the library functions.
        DEAL_II_ALWAYS_INLINE Iterate
        evaluate(const double u) const
        {
          Iterate x;
          x.u       = u;
          x.expm1_u = std::expm1(-u);
          // 1 + expm1(−u) is good to 2.3e-16 relative while e^(−u) ≥ ½.
          x.exp_u = (x.expm1_u > -0.5) ? 1. + x.expm1_u : std::exp(-u);
          x.delta = -strain_scale * x.expm1_u;
          x.L     = log1p_fast((x.delta - delta_b) * inv_rate_b);
          x.L_h   = log1p_fast(x.delta * inv_hardening_scale);
          return x;
        }

        /**
         * The iterate at @p u_new from the iterate @p x:
         * e^(−u_new) = e^(−u) (1 + expm1(u − u_new)) and
         * ln(c + Δ_new) = ln(c + Δ) + ln(1 + (Δ_new − Δ)/(c + Δ)) with
         * Δ_new − Δ = −S e^(−u) expm1(u − u_new), by the series where their
         * arguments are small enough, else with the library functions.
         * @p inv_rate = 1/(ρ + Δ), @p inv_hardening = 1/(c_h + Δ).
         */
        DEAL_II_ALWAYS_INLINE Iterate
        advance(const Iterate &x,
                const double   u_new,
                const double   inv_rate,
                const double   inv_hardening) const
        {
          const double z = x.u - u_new;
          if (!(std::abs(z) <= series_limit))
            return evaluate(u_new);
          const double e           = expm1_series(z);
          const double d_exp       = x.exp_u * e;
          const double d_delta     = -strain_scale * d_exp;
          const double w_rate      = d_delta * inv_rate;
          const double w_hardening = d_delta * inv_hardening;
          Iterate      y;
          y.u       = u_new;
          y.exp_u   = x.exp_u + d_exp;
          y.expm1_u = x.expm1_u + d_exp;
          y.delta   = -strain_scale * y.expm1_u;
          y.L       = (std::abs(w_rate) <= series_limit) ?
                        x.L + log1p_series(w_rate) :
                        log1p_fast((y.delta - delta_b) * inv_rate_b);
          y.L_h     = (std::abs(w_hardening) <= series_limit) ?
                        x.L_h + log1p_series(w_hardening) :
                        log1p_fast(y.delta * inv_hardening_scale);
          return y;
        }
      };

      /**
       * Hencky strain ½ ln C of a symmetric 2x2 C (in-plane block), the same
       * formula as hencky_strain(): for eigenvalues m ± d, ln C = ½ ln(det C)
       * I + g (C − m I) with g = atanh(x)/d, x = d/m. For x ≤ 1/8 (in-plane
       * principal stretches differing by up to ~13%, far beyond the elastic
       * strains of the steel) g m = atanh(x)/x is its Taylor series
       * Σ x^(2k)/(2k+1) to k = 8 (truncation below 3e-18 relative); beyond,
       * atanh(x) = ½ log1p(2x/(1 − x)). std::atanh alone costs more than
       * the rest of an elastic update.
       */
      DEAL_II_ALWAYS_INLINE inline Tensor<2, 2>
      logarithmic_strain(const Tensor<2, 2> &C)
      {
        const double m     = 0.5 * (C[0][0] + C[1][1]);
        const double h     = 0.5 * (C[0][0] - C[1][1]);
        const double b     = 0.5 * (C[0][1] + C[1][0]);
        const double d     = std::sqrt(h * h + b * b);
        const double det   = C[0][0] * C[1][1] - b * b;
        const double inv_m = 1. / m;
        const double x     = d * inv_m;
        double       g;
        if (x <= 0.125)
          {
            // Σ_(k ≤ 8) y^k/(2k + 1), y = x², in Estrin's form.
            const double y  = x * x;
            const double y2 = y * y;
            const double y4 = y2 * y2;
            g = ((1. + y * (1. / 3.)) + y2 * (1. / 5. + y * (1. / 7.)) +
                 y4 * ((1. / 9. + y * (1. / 11.)) +
                       y2 * (1. / 13. + y * (1. / 15.)) + y4 * (1. / 17.))) *
                inv_m;
          }
        else
          g = 0.5 * std::log1p(2. * x / (1. - x)) / d;
        const double trace_part = 0.25 * std::log(det); // ½ · ½ ln det C
        Tensor<2, 2> H;
        H[0][0] = trace_part + 0.5 * g * h;
        H[1][1] = trace_part - 0.5 * g * h;
        H[0][1] = H[1][0] = 0.5 * g * b;
        return H;
      }

      /**
       * E = exp(M) of the symmetric 2x2 matrix M = m I + [[h, c], [c, −h]]
       * with d = √(h² + c²) given: exp(M) = e^m [cosh d I + (sinh d / d)
       * (M − m I)] (no eigenvectors). For d ≤ 1e-3 the series
       * cosh d = 1 + d²/2 + d⁴/24 and sinh d / d = 1 + d²/6 + d⁴/120 (errors
       * below 1e-21) avoid the 0/0; beyond, both come from one expm1(d).
       * Also returns e^(−m).
       */
      DEAL_II_ALWAYS_INLINE inline Tensor<2, 2>
      exponential_map(const double m,
                      const double h,
                      const double c,
                      const double d,
                      double      &exp_minus_m)
      {
        const double d2 = d * d;
        double       ch, sinhc;
        if (d <= 1e-3)
          {
            ch    = 1. + d2 * (0.5 + d2 * (1. / 24.));
            sinhc = 1. + d2 * (1. / 6. + d2 * (1. / 120.));
          }
        else
          {
            // e^d = 1 + x: cosh d = 1 + x²/(2(1 + x)),
            // sinh d = x (x + 2)/(2(1 + x)), both without cancellation.
            const double x    = std::expm1(d);
            const double half = 0.5 / (1. + x);
            ch                = 1. + x * x * half;
            sinhc             = x * (x + 2.) * half / d;
          }
        const double exp_m = exp_fast(m);
        exp_minus_m        = exp_fast(-m);
        Tensor<2, 2> E;
        E[0][0] = exp_m * (ch + sinhc * h);
        E[1][1] = exp_m * (ch - sinhc * h);
        E[0][1] = E[1][0] = exp_m * sinhc * c;
        return E;
      }
    } // namespace J2Internal



    /**
     * Finite-strain J2 thermo-viscoplasticity of the steel anvils (Sec. 2.2,
     * Eqs. 3-5, Tables 2-3), in plane strain, total Lagrangian.
     *
     * Kinematics: F = F^e F^p with det F^p = 1. In plane strain F^p is block
     * diagonal: an in-plane 2x2 block and an out-of-plane component F^p_zz,
     * which is needed because the deviator, and so the von Mises stress, is
     * the full 3x3 one (σ_zz ≠ 0).
     *
     * Elasticity: isotropic Hencky, W = μ H̄:H̄ + ½ λ (tr H̄)², H̄ = ½ ln C^e,
     * C^e = F^eᵀF^e (the logarithmic elastic strain, 3x3 with H̄_zz =
     * −ln F^p_zz). Its conjugate stress is the Mandel stress M̄ = λ (tr H̄) I +
     * 2μ H̄ (the Kirchhoff stress rotated to the intermediate configuration),
     * S̄ = C^e⁻¹ M̄ and P = F^e S̄ F^p⁻ᵀ. W is per intermediate volume, which is
     * the reference volume because det F^p = 1.
     *
     * Flow (Eqs. 3-4): L̄^p = Ḟ^p F^p⁻¹ = ε̇^p N̄, N̄ = 3 dev M̄ / (2 σ̄), σ̄ =
     * √(3/2 dev M̄ : dev M̄) (the paper's "S̄_dev in the intermediate
     * configuration"; for isotropic elasticity M̄ is that stress), zero plastic
     * spin, and the overstress power law ε̇^p = ε̇0 [(σ̄/s)^α_r − 1] for σ̄ > s,
     * ε̇^p = 0 for σ̄ ≤ s.
     *
     * Flow stress (Eq. 5): s(ε^p, T) = σ0 (1 + ε^p/ε0)^(1/β) θ(T) with the
     * thermal factor θ(T) = 1 − ((T − T0)/(Tm − T0))^γ. Where Eq. 5 is not
     * defined or vanishes GrainShear chooses (not the paper):
     * - T ≤ T0: θ = 1 (no strengthening below the reference temperature; the
     *   power with non-integer γ is undefined there);
     * - T near and beyond Tm: θ = max(1 − ((T − T0)/(Tm − T0))^γ, θ_res),
     *   θ_res = Parameters::melt_residual_fraction (default 0.01): a melted
     *   point is a stiff viscous fluid whose flow stress is 1% of the solid
     *   one, which keeps the return mapping well posed. There is no latent
     *   heat, and the temperature itself is never clamped.
     *
     * Integration over one step (exact for isotropy, Weber-Anand /
     * Eterovic-Bathe / Simo 1992): trial C^e = F^p_n⁻ᵀ C F^p_n⁻¹; the trial
     * logarithmic strain is returned along N̄ (fixed by the trial state) in
     * principal logarithmic strains, H̄ = H̄_tr − Δε^p N̄, σ̄ = σ̄_tr − 3μ Δε^p,
     * and F^p_{n+1} = exp(Δε^p N̄) F^p_n (the exponential map, which keeps
     * det F^p = 1). Δε^p solves the backward Euler form of Eq. 3 at the
     * given temperature T and ε^p_{n+1} = ε^p_n + Δε^p,
     * σ̄_{n+1} = s(ε^p_{n+1}, T) (1 + Δε^p/(ε̇0 Δt))^(1/α_r). It is solved for
     * u = ln(σ̄_tr/σ̄_{n+1}) ∈ [0, ln(σ̄_tr/s_n)], with
     * Δε^p(u) = σ̄_tr (1 − e^(−u))/(3μ) (by expm1, so tiny increments keep
     * their relative accuracy):
     *   r(u) = ln(σ̄_tr/s_n) − u − (1/β) ln(1 + Δε^p(u)/(ε0 + ε^p_n))
     *          − (1/α_r) ln(1 + Δε^p(u)/(ε̇0 Δt)) = 0
     * (ln s(ε^p_n + Δε^p, T) = ln s_n + (1/β) ln(1 + Δε^p/(ε0 + ε^p_n)) by
     * Eq. 5). r is strictly decreasing (r' ≤ −1) and convex (the logarithms
     * are concave and non-decreasing in Δε^p, which is concave in u), r(0) =
     * ln(σ̄_tr/s_n) > 0, and r < 0 at the bracket end b where Δε^p = Δ_b =
     * min(Δ_visc, Δ_ri) with Δ_visc = ε̇0 Δt [(σ̄_tr/s_n)^α_r − 1] (explicit
     * viscous estimate) and Δ_ri = (σ̄_tr − s_n)/(3μ) (rate-independent
     * return without hardening): the root exists, is unique and is
     * bracketed. The iteration starts at b, where r is known in closed form
     * (for Δ_b = Δ_visc the rate term is exactly ln(σ̄_tr/s_n)), and takes
     * Chebyshev steps δu (1 + t), with the Newton correction δu = −r/r' and
     * t = r r''/(2 r'²) (third order; r'' needs no further library call),
     * or Newton steps where |t| > 1/2; steps that would leave the bracket,
     * which every evaluation narrows, are replaced by bisection. This works
     * for the tiny increments of an explicit step (ε̇0 Δt ~ 1e-7) and for
     * single huge increments (hundreds of yield strains, or beyond Tm)
     * alike. Converged means a Newton correction |δu| ≤ tolerance · u (which
     * bounds the relative error of σ̄_{n+1} and of Δε^p), or one for which
     * convexity bounds the error of u + δu below round-off (by ε_mach u, see
     * the comments in solve_plastic_increment()), and the result is then
     * u + δu; or a bracket that has shrunk to round-off, and the result is
     * the evaluated u. A point that reaches Parameters::max_iterations is
     * reported as failed, never hidden.
     *
     * Cost (the point law dominates an explicit run): the corrections after
     * the first evaluation are tiny, so each iterate carries e^(−u),
     * expm1(−u) and the two logarithms of r and updates them from the
     * previous iterate by short Taylor series of expm1 and log1p (used only
     * for arguments below 1/128, where they are exact to below 1e-17
     * relative); larger steps and bisection re-evaluate with the library
     * functions. With α_r = 3 the viscous bound is a polynomial, with
     * γ = 1/2 the thermal factor a square root, the hardening factor of
     * Eq. 5 is a series in ln(1 + ε^p/ε0)/β, and the logarithmic strain
     * uses the series of atanh(x)/x for elastic strains (see
     * J2Internal::logarithmic_strain()). An explicit plastic step of the
     * steel thus calls the library three times (logarithms of det C^e,
     * F^p_zz and 1 + ε^p/ε0) where the plain evaluation called it about
     * thirty times, and needs two or three evaluations of r instead of three
     * or four; the results agree to round-off.
     *
     * Δt = 0 means no time for viscous flow: the update is elastic whatever σ̄
     * (the exact limit of Eq. 3 as Δt → 0).
     *
     * History per point (State, 7 doubles): F^p (in-plane 2x2, row-major),
     * F^p_zz, ε^p, accumulated plastic work W^p.
     */
    class J2Thermoviscoplastic : public BulkLaw
    {
    public:
      /// Material constants, SI units; defaults are Hampden steel, Tables 2-3.
      struct Parameters
      {
        double youngs_modulus           = 214.3e9; ///< E (Pa), Table 2
        double poisson_ratio            = 0.299;   ///< ν, Table 2
        double density                  = 7861.;   ///< ρ (kg/m^3), Table 2
        double yield_stress             = 1e9;     ///< σ0 (Pa), Eq. 5, Table 2
        double reference_plastic_strain = 0.026;   ///< ε0, Eq. 5, Table 2
        double reference_plastic_strain_rate =
          1000.;                                ///< ε̇0 (1/s), Eq. 3, Table 2
        double rate_sensitivity_exponent  = 3.; ///< α_r, Eq. 3, Table 2
        double hardening_exponent         = 1000.; ///< β, Eq. 5, Table 2
        double reference_temperature      = 293.;  ///< T0 (K), Eq. 5, Table 3
        double melting_temperature        = 1700.; ///< Tm (K), Eq. 5, Table 3
        double thermal_softening_exponent = 0.5;   ///< γ, Eq. 5, Table 3
        double taylor_quinney_coefficient = 0.9; ///< δ (Q = δ Ẇ^p), Table 3
        double specific_heat              = 477.; ///< c (J/kg/K), Table 3
        double thermal_conductivity       = 38.;  ///< k (W/m/K), Table 3
        /**
         * θ_res: lower bound of the thermal factor of Eq. 5 near and beyond
         * Tm (a GrainShear choice, not the paper's; see the class
         * documentation).
         */
        double melt_residual_fraction = 0.01;
        /**
         * Relative tolerance on the Newton correction of u = ln(σ̄_tr/σ̄) in
         * the local solve (a numerical accuracy, not a material constant).
         */
        double tolerance = 1e-12;
        /**
         * Iteration limit of the local Newton solve. The increments of
         * tests/j2_local_solve_robustness (explicit to quasi-static steps,
         * up to 700 yield strains at once, beyond Tm) need at most 5;
         * reaching the limit is reported as a failed point.
         */
        unsigned int max_iterations = 100;
        /// Thermal expansion α (1/K) from expansion_reference_temperature
        /// (Physics/Heat/Thermal expansion): the isotropic eigenstrain
        /// θ = α (T − T_θ) shifts the Mandel stress by −3K θ I and leaves
        /// its deviator, hence the flow, unchanged. 0: none.
        double thermal_expansion               = 0.;
        double expansion_reference_temperature = 293.; ///< T_θ (K)
      };

      /**
       * History of one material point; trivially copyable and stored in the
       * solver's flat history as n_state_variables() doubles in this order.
       */
      struct State
      {
        double Fp[2][2];       ///< in-plane block of F^p (row-major)
        double Fp_zz;          ///< out-of-plane component F^p_zz
        double plastic_strain; ///< accumulated plastic strain ε^p
        double plastic_work; ///< accumulated W^p = ∫ σ̄ dε^p (J/m^3, ref.)
      };
      static_assert(std::is_trivially_copyable<State>::value,
                    "State is copied to and from flat double arrays.");
      static_assert(sizeof(State) == 7 * sizeof(double),
                    "State must be exactly 7 packed doubles.");

      /// One point's input to update_point().
      struct PointInput
      {
        Tensor<2, 2> deformation_gradient; ///< F, in-plane block (F_zz = 1)
        double       temperature = 293.;   ///< T (K), held fixed in the step
        double       time_step   = 0.;     ///< Δt (s) from old to new state
      };

      /// One point's output of update_point().
      struct PointOutput
      {
        Tensor<2, 2> first_piola;                ///< P (Pa), in-plane block
        double       sigma_zz              = 0.; ///< Cauchy σ_zz (Pa)
        double       stored_energy_density = 0.; ///< W(H̄) (J/m^3, ref.)
        double       plastic_work_rate     = 0.; ///< σ̄ ε̇^p (W/m^3, ref.)
        double       equivalent_stress     = 0.; ///< σ̄ of M̄ (Pa)
        double       flow_stress           = 0.; ///< s(ε^p_{n+1}, T) (Pa)
        double       plastic_strain_rate   = 0.; ///< ε̇^p = Δε^p/Δt (1/s)
        unsigned int iterations            = 0;  ///< local Newton iterations
        double       temperature_derivative = 0.; ///< ∂W/∂T (J/m^3/K)
      };

      /// θ = α (T − T_θ) at temperature @p T.
      double
      thermal_strain(const double T) const
      {
        return parameters.thermal_expansion == 0. ?
                 0. :
                 parameters.thermal_expansion *
                   (T - parameters.expansion_reference_temperature);
      }

      /// Checks the parameters (AssertThrow) and precomputes λ, μ, 1/α_r and
      /// 1/β.
      explicit J2Thermoviscoplastic(const Parameters &parameters);

      std::string
      description() const override;

      bool
      has_thermal_strain() const override
      {
        return parameters.thermal_expansion != 0.;
      }

      double
      density() const override
      {
        return parameters.density;
      }

      /// Elastic longitudinal wave speed √((λ + 2μ)/ρ) (m/s); plastic flow
      /// only lowers the tangent speeds.
      double
      max_wave_speed() const override;

      unsigned int
      n_state_variables() const override
      {
        return sizeof(State) / sizeof(double);
      }

      /// F^p = I, ε^p = 0, W^p = 0.
      void
      initialize_state(ArrayView<double> state) const override;

      /**
       * Batch update. @p in.temperature may be empty (then T = T0 at every
       * point). Returns the number of points whose local solve failed (or
       * whose input was invalid: det F ≤ 0 or non-finite F, T); at such a
       * point the new state is the old one and the outputs are those of the
       * elastic trial state (NaN where F itself is invalid).
       */
      unsigned int
      update(const BulkInput        &in,
             ArrayView<const double> old_state,
             ArrayView<double>       new_state,
             BulkOutput             &out) const override;

      /**
       * update() on the lanes of a batch: the trial state, the yield check
       * and the elastic response lane-parallel; the points that yield (or
       * whose input is invalid) go through update_point() one by one, so
       * their results are those of update(). Lanes share a batch only with
       * lanes of this same law (the default lane_group()).
       */
      unsigned int
      update_lanes(const LaneInput &in, LaneOutput &out) const override;

      /// Initial state of one point (F^p = I, ε^p = W^p = 0).
      static State
      initial_state();

      /// Copy of the state stored in @p flat (n_state_variables() doubles).
      static State
      unpack(ArrayView<const double> flat);

      /// Store @p state in @p flat (n_state_variables() doubles).
      static void
      pack(const State &state, ArrayView<double> flat);

      /**
       * Thermal factor θ(T) of Eq. 5, with θ = 1 for T ≤ T0 and the lower
       * bound θ_res near and beyond Tm (see the class documentation).
       */
      DEAL_II_ALWAYS_INLINE inline double
      thermal_factor(const double temperature) const
      {
        if (!(temperature > parameters.reference_temperature))
          return 1.;
        const double x =
          (temperature - parameters.reference_temperature) /
          (parameters.melting_temperature - parameters.reference_temperature);
        if (x >= 1.)
          return parameters.melt_residual_fraction;
        // γ = 1/2 (Table 3) is a square root, several times cheaper than
        // the general power.
        const double x_gamma =
          (parameters.thermal_softening_exponent == 0.5) ?
            std::sqrt(x) :
            std::pow(x, parameters.thermal_softening_exponent);
        return std::max(1. - x_gamma, parameters.melt_residual_fraction);
      }

      /**
       * Flow stress s(ε^p, T) of Eq. 5 (Pa), with thermal_factor(). The
       * hardening factor (1 + ε^p/ε0)^(1/β) is evaluated as
       * exp(ln(1 + ε^p/ε0)/β), whose exponent is small for the steel's
       * β = 1000, so that the exponential is a short series (a general
       * std::pow is the costliest call of a plastic update).
       */
      DEAL_II_ALWAYS_INLINE inline double
      flow_stress(const double plastic_strain, const double temperature) const
      {
        const double s0 = parameters.yield_stress * thermal_factor(temperature);
        if (plastic_strain == 0.) // a point that never yielded
          return s0;
        const double x = plastic_strain / parameters.reference_plastic_strain;
        // ln(1 + x) by std::log is as accurate as the power of the rounded
        // 1 + x, and cheaper than std::log1p; the series keeps tiny x.
        const double log_hardening = (x <= J2Internal::series_limit) ?
                                       J2Internal::log1p_series(x) :
                                       std::log(1. + x);
        return s0 * J2Internal::exp_fast(inv_beta * log_hardening);
      }

      /**
       * The point law: from the old state and F, T, Δt, the new state and the
       * outputs. Returns false if the input was invalid or the local solve
       * did not converge; then @p now = @p old and @p out holds the elastic
       * trial response.
       */
      DEAL_II_ALWAYS_INLINE inline bool
      update_point(const PointInput &in,
                   const State      &old,
                   State            &now,
                   PointOutput      &out) const;

      const Parameters parameters;
      const double     lambda; ///< Lamé λ (Pa)
      const double     mu;     ///< shear modulus μ (Pa)

    private:
      const double inv_alpha;    ///< 1/α_r
      const double inv_beta;     ///< 1/β
      const double inv_three_mu; ///< 1/(3μ)

      /**
       * Solve r(u) = 0 (class documentation) given the trial σ̄_tr > s_n and
       * Δt > 0. Returns Δε^p in @p increment, σ̄_{n+1} in @p sigma and
       * s(ε^p_n + Δε^p, T) in @p s_new, and false if max_iterations is
       * reached.
       */
      DEAL_II_ALWAYS_INLINE inline bool
      solve_plastic_increment(const double  sigma_trial,
                              const double  s_old,
                              const double  plastic_strain_old,
                              const double  time_step,
                              double       &increment,
                              double       &sigma,
                              double       &s_new,
                              unsigned int &iterations) const;

      /// Stress and energy from F^e = F F^p⁻¹, F^p⁻¹, C^e, H̄ (in-plane +
      /// zz), J = det F and the thermal strain θ.
      DEAL_II_ALWAYS_INLINE inline void
      stress(const Tensor<2, 2> &Fe,
             const Tensor<2, 2> &Fp_inv,
             const Tensor<2, 2> &Ce,
             const Tensor<2, 2> &H,
             const double        H_zz,
             const double        J,
             const double        theta,
             PointOutput        &out) const;
    };



    inline void
    J2Thermoviscoplastic::stress(const Tensor<2, 2> &Fe,
                                 const Tensor<2, 2> &Fp_inv,
                                 const Tensor<2, 2> &Ce,
                                 const Tensor<2, 2> &H,
                                 const double        H_zz,
                                 const double        J,
                                 const double        theta,
                                 PointOutput        &out) const
    {
      // Mandel stress M̄ = λ (tr H̄) I + 2μ H̄ − 3K θ I (3x3, block
      // diagonal).
      const double trH     = H[0][0] + H[1][1] + H_zz;
      const double three_K = 3. * lambda + 2. * mu;
      const double p       = lambda * trH - three_K * theta;
      const double T00 = p + 2. * mu * H[0][0];
      const double T11 = p + 2. * mu * H[1][1];
      const double T01 = 2. * mu * H[0][1];
      const double Tzz = p + 2. * mu * H_zz;
      // S̄ = C^e⁻¹ M̄ with C^e⁻¹ = adj(C^e)/det C^e (coaxial, so symmetric).
      const double detC = Ce[0][0] * Ce[1][1] - Ce[0][1] * Ce[0][1];
      const double inv  = 1. / detC;
      Tensor<2, 2> S;
      S[0][0] = inv * (Ce[1][1] * T00 - Ce[0][1] * T01);
      S[0][1] = S[1][0] = inv * (Ce[1][1] * T01 - Ce[0][1] * T11);
      S[1][1]           = inv * (-Ce[0][1] * T01 + Ce[0][0] * T11);
      // P = F^e S̄ F^p⁻ᵀ.
      const Tensor<2, 2> FeS = J2Internal::multiply_2x2(Fe, S);
      out.first_piola[0][0] =
        FeS[0][0] * Fp_inv[0][0] + FeS[0][1] * Fp_inv[0][1];
      out.first_piola[0][1] =
        FeS[0][0] * Fp_inv[1][0] + FeS[0][1] * Fp_inv[1][1];
      out.first_piola[1][0] =
        FeS[1][0] * Fp_inv[0][0] + FeS[1][1] * Fp_inv[0][1];
      out.first_piola[1][1] =
        FeS[1][0] * Fp_inv[1][0] + FeS[1][1] * Fp_inv[1][1];
      // Cauchy σ_zz = τ_zz / J; τ_zz = M̄_zz because F^e_zz only stretches.
      out.sigma_zz              = Tzz / J;
      out.stored_energy_density = mu * (H[0][0] * H[0][0] + H[1][1] * H[1][1] +
                                        2. * H[0][1] * H[0][1] + H_zz * H_zz) +
                                  0.5 * lambda * trH * trH -
                                  three_K * theta * (trH - 1.5 * theta);
      out.temperature_derivative =
        -three_K * parameters.thermal_expansion * (trH - 3. * theta);
    }



    inline bool
    J2Thermoviscoplastic::solve_plastic_increment(
      const double  sigma_trial,
      const double  s_old,
      const double  plastic_strain_old,
      const double  time_step,
      double       &increment,
      double       &sigma,
      double       &s_new,
      unsigned int &iterations) const
    {
      const double alpha = parameters.rate_sensitivity_exponent;
      const double rate_scale =
        parameters.reference_plastic_strain_rate * time_step; // ε̇0 Δt
      const double hardening_scale =
        parameters.reference_plastic_strain + plastic_strain_old; // ε0 + ε^p_n
      const double inv_s_old       = 1. / s_old;
      const double inv_sigma_trial = 1. / sigma_trial;
      const double strain_scale = sigma_trial * inv_three_mu; // Δε^p at σ̄ = 0

      // The bracket [a, b] with r(a) > 0 > r(b): a = 0 (Δε^p = 0) and b where
      // Δε^p = Δ_b = min(Δ_ri, Δ_visc). The residual is written
      // r(u) = r_b − u − L_h/β − L/α_r with L relative to Δ_b
      // (J2Internal::ReturnMapping), so that r_b = ln(σ̄_tr/s_n) −
      // ln(1 + Δ_b/ρ)/α_r is 0 for Δ_b = Δ_visc, where
      // ln(1 + Δ_visc/ρ) = α_r ln(σ̄_tr/s_n): no logarithm of the
      // overstress is needed then, and r has no cancelling O(1) terms.
      const double overstress =
        (sigma_trial - s_old) * inv_s_old; // σ̄_tr/s_n − 1
      const double delta_ri = (sigma_trial - s_old) * inv_three_mu;
      // (σ̄_tr/s_n)^α_r − 1, a polynomial for α_r = 3.
      const double power_minus_one =
        (alpha == 3.) ? overstress * (3. + overstress * (3. + overstress)) :
                        std::expm1(alpha * J2Internal::log1p_fast(overstress));
      const double                    delta_visc = rate_scale * power_minus_one;
      const bool                      viscous    = delta_visc < delta_ri;
      const double                    delta_b = viscous ? delta_visc : delta_ri;
      const J2Internal::ReturnMapping map{strain_scale,
                                          delta_b,
                                          1. / (rate_scale + delta_b),
                                          1. / hardening_scale};
      using Iterate = J2Internal::ReturnMapping::Iterate;

      // The iterate at b in closed form, e^(−u) = 1 − Δ_b/S.
      Iterate x;
      x.delta   = delta_b;
      x.expm1_u = -delta_b * (3. * mu) * inv_sigma_trial;
      x.L       = 0.;
      x.L_h     = J2Internal::log1p_fast(delta_b * map.inv_hardening_scale);
      double r_b;
      if (viscous)
        {
          r_b     = 0.;
          x.u     = -J2Internal::log1p_fast(x.expm1_u);
          x.exp_u = (x.expm1_u > -0.5) ? 1. + x.expm1_u : std::exp(-x.u);
        }
      else
        {
          // u_b = ln(σ̄_tr/s_n), e^(−u_b) = s_n/σ̄_tr.
          x.u     = J2Internal::log1p_fast(overstress);
          x.exp_u = s_old * inv_sigma_trial;
          r_b     = x.u - inv_alpha * std::log1p(delta_ri / rate_scale);
        }
      double a       = 0.;
      double b       = x.u;
      double slope_b = 0.; // −r'(b) once b has been evaluated

      for (iterations = 1; iterations <= parameters.max_iterations;
           ++iterations)
        {
          // r(u), −r'(u) = 1 + A/α_r + B/β and r''(u) = (A + A²)/α_r +
          // (B + B²)/β with A = S e^(−u)/(ρ + Δ), B = S e^(−u)/(c_h + Δ)
          // (class documentation); the Newton correction δu = −r/r' with a
          // single division on the critical path.
          const double g_rate      = rate_scale + x.delta;
          const double g_hardening = hardening_scale + x.delta;
          const double slope_scale = strain_scale * x.exp_u; // dΔ/du
          const double product     = g_rate * g_hardening;
          const double numerator =
            product +
            slope_scale * (inv_alpha * g_hardening + inv_beta * g_rate);
          const double r = r_b - x.u - inv_beta * x.L_h - inv_alpha * x.L;
          const double inv_slope     = product / numerator; // −1/r'
          const double du            = r * inv_slope;
          const double inv_product   = 1. / product;
          const double inv_rate      = g_hardening * inv_product;
          const double inv_hardening = g_rate * inv_product;
          const double A             = slope_scale * inv_rate;
          const double B             = slope_scale * inv_hardening;
          const double slope = 1. + inv_alpha * A + inv_beta * B; // −r'
          const double curvature =
            inv_alpha * (A + A * A) + inv_beta * (B + B * B); // r''
          if (r > 0.)
            a = x.u;
          else
            {
              b       = x.u;
              slope_b = slope;
            }
          // Converged: the correction is below the tolerance, or the error
          // of u + δu is below round-off. By convexity that error is at most
          // r''(u) δu²/(2 |r'(b)|) on the side r > 0 (r'' decreases, and
          // |r'| ≥ |r'(b)| up to the root), and on the side r < 0 at most
          // r''(u + δu) δu²/(2 |r'(u)|) ≤ 1.04 r''(u) δu²/(2 |r'(u)|) for
          // |δu| max(1, A, B) ≤ 1/128 (then A and B grow by at most 1.6% from
          // u to u + δu); here b = u and |r'(b)| = |r'(u)|.
          const bool round_off =
            std::abs(du) * std::max(std::max(A, B), 1.) <=
              J2Internal::series_limit &&
            curvature * du * du <=
              std::numeric_limits<double>::epsilon() * slope_b * x.u;
          if (std::abs(du) <= parameters.tolerance * x.u || r == 0. ||
              round_off)
            {
              const double  u_new = std::min(std::max(x.u + du, a), b);
              const Iterate y = map.advance(x, u_new, inv_rate, inv_hardening);
              increment       = y.delta;
              sigma           = sigma_trial * y.exp_u;
              s_new           = s_old * J2Internal::exp_fast(inv_beta * y.L_h);
              return true;
            }
          if (b - a <= 4. * std::numeric_limits<double>::epsilon() * b)
            {
              // The bracket is down to round-off: keep the evaluated point.
              increment = x.delta;
              sigma     = sigma_trial * x.exp_u;
              s_new     = s_old * J2Internal::exp_fast(inv_beta * x.L_h);
              return true;
            }
          // Chebyshev's cubic correction δu (1 + t), t = r r''/(2 r'²), while
          // it is moderate; else Newton's step; bisection for a step that
          // would leave the bracket.
          const double t = 0.5 * du * curvature * inv_slope;
          const double u_step =
            x.u + ((std::abs(t) <= 0.5) ? du * (1. + t) : du);
          const double u_newton = x.u + du;
          x                     = (u_step > a && u_step < b) ?
                                    map.advance(x, u_step, inv_rate, inv_hardening) :
                                  (u_newton > a && u_newton < b) ?
                                    map.advance(x, u_newton, inv_rate, inv_hardening) :
                                    map.evaluate(0.5 * (a + b));
        }
      increment = x.delta;
      sigma     = sigma_trial * x.exp_u;
      s_new     = s_old * J2Internal::exp_fast(inv_beta * x.L_h);
      return false;
    }



    inline bool
    J2Thermoviscoplastic::update_point(const PointInput &in,
                                       const State      &old,
                                       State            &now,
                                       PointOutput      &out) const
    {
      const Tensor<2, 2> &F = in.deformation_gradient;
      const double        T = in.temperature;
      const double        J = F[0][0] * F[1][1] - F[0][1] * F[1][0];

      // The flow stress first: it only needs the history, so its power
      // overlaps with the trial state below.
      const double s_old = flow_stress(old.plastic_strain, T);

      Tensor<2, 2> Fp;
      Fp[0][0]            = old.Fp[0][0];
      Fp[0][1]            = old.Fp[0][1];
      Fp[1][0]            = old.Fp[1][0];
      Fp[1][1]            = old.Fp[1][1];
      const double det_Fp = Fp[0][0] * Fp[1][1] - Fp[0][1] * Fp[1][0];
      Tensor<2, 2> Fp_inv = J2Internal::inverse_2x2(Fp, det_Fp);

      // Trial state: F^e = F F^p_n⁻¹, C^e, H̄ = ½ ln C^e (H̄_zz = −ln F^p_zz,
      // exactly 0 at a point that never yielded).
      Tensor<2, 2> Fe   = J2Internal::multiply_2x2(F, Fp_inv);
      Tensor<2, 2> Ce   = right_cauchy_green(Fe);
      Tensor<2, 2> H    = J2Internal::logarithmic_strain(Ce);
      double       H_zz = (old.Fp_zz == 1.) ? 0. : -std::log(old.Fp_zz);

      const double tr3 = (H[0][0] + H[1][1] + H_zz) * (1. / 3.);
      const double d00 = H[0][0] - tr3;
      const double d11 = H[1][1] - tr3;
      const double dzz = H_zz - tr3;
      const double d01 = H[0][1];
      const double dev_norm =
        std::sqrt(d00 * d00 + d11 * d11 + dzz * dzz + 2. * d01 * d01);
      // σ̄ = √(3/2) |dev M̄| = √(3/2) 2μ |dev H̄|.
      const double sigma_trial = std::sqrt(6.) * mu * dev_norm;

      now                     = old;
      out.plastic_work_rate   = 0.;
      out.plastic_strain_rate = 0.;
      out.iterations          = 0;
      out.equivalent_stress   = sigma_trial;
      out.flow_stress         = s_old;

      // On an invalid input or a failed local solve the outputs are those of
      // the elastic trial state and the history is unchanged.
      bool ok = (J > 0.) && std::isfinite(sigma_trial) && std::isfinite(T) &&
                std::isfinite(s_old);
      if (ok && sigma_trial > s_old && in.time_step > 0.)
        {
          // The in-plane part of dev H̄_tr as m I + [[h, c], [c, −h]], for the
          // exponential map below (computed here, in the shadow of the
          // local solve).
          const double n_scale = std::sqrt(1.5) / dev_norm;
          const double n_m     = 0.5 * (d00 + d11);
          const double n_h     = 0.5 * (d00 - d11);
          const double n_d     = std::sqrt(n_h * n_h + d01 * d01);

          double       delta      = 0.;
          double       sigma      = 0.;
          double       s_new      = 0.;
          unsigned int iterations = 0;
          ok                      = solve_plastic_increment(sigma_trial,
                                       s_old,
                                       old.plastic_strain,
                                       in.time_step,
                                       delta,
                                       sigma,
                                       s_new,
                                       iterations);
          out.iterations          = iterations;
          if (ok)
            {
              // Return along N̄ = √(3/2) dev H̄_tr / |dev H̄_tr| in
              // logarithmic strain, and F^p_{n+1} = exp(Δε^p N̄) F^p_n. N̄ is
              // traceless, so its out-of-plane factor is
              // exp(Δε^p N̄_zz) = e^(−2m) with m from the in-plane block.
              const double k = delta * n_scale;
              H[0][0] -= k * d00;
              H[1][1] -= k * d11;
              H[0][1] -= k * d01;
              H[1][0] = H[0][1];
              H_zz -= k * dzz;
              double             exp_minus_m;
              const Tensor<2, 2> E = J2Internal::exponential_map(
                k * n_m, k * n_h, k * d01, k * n_d, exp_minus_m);
              const Tensor<2, 2> Fp_new = J2Internal::multiply_2x2(E, Fp);
              now.Fp[0][0]              = Fp_new[0][0];
              now.Fp[0][1]              = Fp_new[0][1];
              now.Fp[1][0]              = Fp_new[1][0];
              now.Fp[1][1]              = Fp_new[1][1];
              now.Fp_zz                 = old.Fp_zz * exp_minus_m * exp_minus_m;
              Fp_inv                    = J2Internal::inverse_2x2(Fp_new,
                                               Fp_new[0][0] * Fp_new[1][1] -
                                                 Fp_new[0][1] * Fp_new[1][0]);
              Fe                        = J2Internal::multiply_2x2(F, Fp_inv);
              Ce                        = right_cauchy_green(Fe);

              now.plastic_strain      = old.plastic_strain + delta;
              now.plastic_work        = old.plastic_work + sigma * delta;
              out.equivalent_stress   = sigma;
              out.flow_stress         = s_new;
              out.plastic_strain_rate = delta / in.time_step;
              out.plastic_work_rate   = sigma * out.plastic_strain_rate;
            }
        }

      stress(Fe, Fp_inv, Ce, H, H_zz, J, thermal_strain(T), out);
      return ok;
    }
  } // namespace Materials
} // namespace GrainShear

#endif
