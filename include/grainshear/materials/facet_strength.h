#ifndef grainshear_materials_facet_strength_h
#define grainshear_materials_facet_strength_h

#include <array>
#include <cstdint>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Strength of one grain-boundary facet: the two numbers of the cohesive
     * law that the paper lets vary from facet to facet (Sec. 4).
     */
    struct FacetStrength
    {
      /// Maximum normal traction T_max (Pa), the peak of the law of Fig. 2.
      double max_traction;
      /// Fracture toughness K_IC (Pa·√m); G_IC = K_IC²(1 − ν²)/E follows.
      double fracture_toughness;
    };

    /**
     * Per-facet T_max and K_IC, either fixed or Weibull distributed (Sec. 4):
     * f(x) = (m/x0) (x/x0)^(m−1) exp[−(x/x0)^m], x > 0, with scale x0 = T0 or
     * K0 and modulus m (paper: T0 = 5 GPa, K0 = 1.7 MPa·√m, m = 3). The paper
     * prints the density with T_max^m where the scale T0 is meant; it says
     * nothing on a correlation between T_max and K_IC, so the two are drawn
     * independently.
     *
     * Reproducibility, independent of the partition and of the order of the
     * calls: the sampler has no mutable state. sample(id) seeds its own
     * std::mt19937_64 with splitmix64(splitmix64(seed) XOR id), a bijection of
     * the facet id for a given seed, so distinct facets get distinct streams,
     * and facet i gets the same numbers whichever rank asks, however many
     * facets were sampled before. The id must itself be partition-independent
     * (a global facet number from the geometry, not a rank-local index).
     * The two raw 64-bit draws become uniform doubles in (0, 1) by
     * u = (⌊b / 2^12⌋ + ½) 2^−52 ∈ [2^−53, 1 − 2^−53] and then
     * x = x0 (−ln u)^(1/m) (inverse CDF),
     * so the samples depend neither on the standard library's distribution
     * classes nor on the platform beyond the last bit of std::log and
     * std::pow. u never reaches 0 or 1, so every sample is finite and > 0
     * (at most x0 (ln 2^53)^(1/m) = 3.3 x0 for m = 3).
     *
     * The Weibull tails matter to the solver: a facet with a small K_IC has a
     * small G_IC, a small δ_n and, at fixed λ_cr, a large initial stiffness
     * T_max²/(2 λ_cr G_IC) (see CohesiveTriangular::initial_stiffness()).
     */
    class FacetStrengthSampler
    {
    public:
      /// Fixed values, or Weibull with the given scales and moduli.
      enum class Distribution
      {
        fixed,
        weibull
      };

      struct Parameters
      {
        /// Fixed values or Weibull (Sec. 4 uses Weibull).
        Distribution distribution = Distribution::weibull;
        /// T_max (fixed) or its Weibull scale T0 (Pa); Sec. 4: 5 GPa.
        double max_traction = 5.e9;
        /// Weibull modulus m of T_max; Sec. 4: 3.
        double max_traction_modulus = 3.;
        /// K_IC (fixed) or its Weibull scale K0 (Pa·√m); Sec. 4: 1.7 MPa·√m.
        double fracture_toughness = 1.7e6;
        /// Weibull modulus m of K_IC; Sec. 4: 3.
        double fracture_toughness_modulus = 3.;
        /// Seed of the per-facet streams.
        std::uint64_t seed = 1;
        /// What one draw belongs to: each facet (the mesh's own segments of
        /// grain boundary, so the field changes with the element size), or
        /// each grain boundary (all facets between two grains share one draw,
        /// whatever the mesh).
        enum class Field
        {
          facet,
          grain_boundary
        };
        Field field = Field::facet;

        /**
         * Declare the entries in the current subsection of @p prm, in the
         * paper's units (GPa, MPa·√m).
         */
        static void
        declare_parameters(dealii::ParameterHandler &prm);

        /// Read the entries declared above, converting to SI; checks ranges.
        void
        parse_parameters(dealii::ParameterHandler &prm);
      };

      /// Checks the parameters (positive scales and moduli) by AssertThrow.
      explicit FacetStrengthSampler(const Parameters &parameters);

      /// T_max and K_IC of the facet with global id @p facet_id.
      FacetStrength
      sample(const std::uint64_t facet_id) const;

      /// T_max and K_IC of the facet with global id @p facet_id between the
      /// grains labelled @p grains (labels that do not depend on the mesh),
      /// by Parameters::field: the facet's own draw, or that of its grain
      /// boundary (the unordered pair of labels).
      FacetStrength
      sample(const std::uint64_t                  facet_id,
             const std::array<std::uint64_t, 2> &grains) const;

      /// One line for the log: distribution, scales, moduli, seed.
      std::string
      description() const;

      /// Mean of a Weibull variable: x0 Γ(1 + 1/m).
      static double
      weibull_mean(const double scale, const double modulus);

      /// Variance of a Weibull variable: x0² [Γ(1 + 2/m) − Γ²(1 + 1/m)].
      static double
      weibull_variance(const double scale, const double modulus);

      /// The splitmix64 finalizer (Steele, Lea & Flood 2014), a bijection.
      static std::uint64_t
      splitmix64(std::uint64_t x);

      /// Seed of the facet's own std::mt19937_64 stream.
      static std::uint64_t
      facet_seed(const std::uint64_t seed, const std::uint64_t facet_id);

      /// Uniform double in the open interval (0, 1) from 64 raw bits.
      static double
      uniform_open(const std::uint64_t bits);

      /// Inverse Weibull CDF at the uniform @p u in (0, 1): x0 (−ln u)^(1/m).
      static double
      weibull_inverse(const double u, const double scale, const double modulus);

      const Parameters parameters;
    };
  } // namespace Materials
} // namespace GrainShear

#endif
