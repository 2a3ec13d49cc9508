#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <grainshear/materials/facet_strength.h>

#include <cmath>
#include <random>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
    void
    FacetStrengthSampler::Parameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Strength distribution",
                        "Weibull",
                        dealii::Patterns::Selection("fixed|Weibull"),
                        "Per-facet T_max and K_IC: the same on every facet "
                        "(fixed) or Weibull distributed (Sec. 4).");
      prm.declare_entry(
        "Strength field",
        "facet",
        dealii::Patterns::Selection("facet|grain boundary"),
        "What one Weibull draw of T_max and K_IC belongs to. facet: each "
        "facet of the mesh (segments of about the polycrystal element size), "
        "so that a finer mesh has more, independent draws along a boundary: "
        "the weakest-link field, and the crack statistics, change with the "
        "element size. grain boundary: every facet between the same two "
        "grains shares one draw (a boundary is one physical interface), so "
        "refining the mesh or changing its element size leaves the strength "
        "field unchanged; the Weibull modulus is then the scatter between "
        "boundaries (about three per grain), and two grains that meet along "
        "two separate pieces (across the periodic sides) share a strength.");
      prm.declare_entry("Maximum traction",
                        "5",
                        dealii::Patterns::Double(0., 1.e3),
                        "T_max (fixed) or its Weibull scale T0 (GPa), "
                        "Eqs. 1-2; Sec. 4: 5 GPa.");
      prm.declare_entry("Maximum traction Weibull modulus",
                        "3",
                        dealii::Patterns::Double(0.1, 100.),
                        "Weibull modulus m of T_max; Sec. 4: 3.");
      prm.declare_entry("Fracture toughness",
                        "1.7",
                        dealii::Patterns::Double(0., 1.e3),
                        "K_IC (fixed) or its Weibull scale K0 (MPa m^1/2); "
                        "Sec. 4: 1.7 MPa m^1/2.");
      prm.declare_entry("Fracture toughness Weibull modulus",
                        "3",
                        dealii::Patterns::Double(0.1, 100.),
                        "Weibull modulus m of K_IC; Sec. 4: 3.");
      prm.declare_entry("Seed",
                        "1",
                        dealii::Patterns::Integer(0),
                        "Seed of the per-facet random streams; the sample of "
                        "a facet depends only on the seed and its global id.");
    }

    void
    FacetStrengthSampler::Parameters::parse_parameters(
      dealii::ParameterHandler &prm)
    {
      distribution         = prm.get("Strength distribution") == "fixed" ?
                               Distribution::fixed :
                               Distribution::weibull;
      max_traction         = prm.get_double("Maximum traction") * 1.e9;
      max_traction_modulus = prm.get_double("Maximum traction Weibull modulus");
      fracture_toughness   = prm.get_double("Fracture toughness") * 1.e6;
      fracture_toughness_modulus =
        prm.get_double("Fracture toughness Weibull modulus");
      seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
      field = prm.get("Strength field") == "grain boundary" ?
                Field::grain_boundary :
                Field::facet;
      AssertThrow(max_traction > 0. && fracture_toughness > 0.,
                  dealii::ExcMessage(
                    "Maximum traction and Fracture toughness must be > 0."));
    }

    FacetStrengthSampler::FacetStrengthSampler(const Parameters &parameters)
      : parameters(parameters)
    {
      AssertThrow(parameters.max_traction > 0. &&
                    parameters.fracture_toughness > 0.,
                  dealii::ExcMessage("FacetStrengthSampler: T_max and K_IC "
                                     "(or their Weibull scales) must be > 0."));
      AssertThrow(parameters.distribution == Distribution::fixed ||
                    (parameters.max_traction_modulus > 0. &&
                     parameters.fracture_toughness_modulus > 0.),
                  dealii::ExcMessage(
                    "FacetStrengthSampler: Weibull moduli must be > 0."));
    }

    std::uint64_t
    FacetStrengthSampler::splitmix64(std::uint64_t x)
    {
      // The constants are those of splitmix64, not tunable.
      x += 0x9E3779B97F4A7C15ull;
      x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
      x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
      return x ^ (x >> 31);
    }

    std::uint64_t
    FacetStrengthSampler::facet_seed(const std::uint64_t seed,
                                     const std::uint64_t facet_id)
    {
      return splitmix64(splitmix64(seed) ^ facet_id);
    }

    double
    FacetStrengthSampler::uniform_open(const std::uint64_t bits)
    {
      // The top 52 bits, centred in their cell: (k + 1/2) 2^-52, k < 2^52,
      // so u lies in [2^-53, 1 - 2^-53], both exactly representable. (With
      // 53 bits the largest value, 1 - 2^-54, would round to 1.)
      return (static_cast<double>(bits >> 12) + 0.5) * 0x1.0p-52;
    }

    double
    FacetStrengthSampler::weibull_inverse(const double u,
                                          const double scale,
                                          const double modulus)
    {
      return scale * std::pow(-std::log(u), 1. / modulus);
    }

    FacetStrength
    FacetStrengthSampler::sample(const std::uint64_t                  facet_id,
                                 const std::array<std::uint64_t, 2> &grains) const
    {
      if (parameters.field == Parameters::Field::facet)
        return sample(facet_id);
      // The unordered pair, mixed into one id (facet_seed() mixes again).
      const std::uint64_t a = std::min(grains[0], grains[1]);
      const std::uint64_t b = std::max(grains[0], grains[1]);
      return sample(facet_seed(a, b));
    }

    FacetStrength
    FacetStrengthSampler::sample(const std::uint64_t facet_id) const
    {
      if (parameters.distribution == Distribution::fixed)
        return {parameters.max_traction, parameters.fracture_toughness};

      // The output sequence of std::mt19937_64 for a given seed is fixed by
      // the C++ standard; only the raw draws are used.
      std::mt19937_64     generator(facet_seed(parameters.seed, facet_id));
      const std::uint64_t b_traction  = generator();
      const std::uint64_t b_toughness = generator();
      return {weibull_inverse(uniform_open(b_traction),
                              parameters.max_traction,
                              parameters.max_traction_modulus),
              weibull_inverse(uniform_open(b_toughness),
                              parameters.fracture_toughness,
                              parameters.fracture_toughness_modulus)};
    }

    double
    FacetStrengthSampler::weibull_mean(const double scale, const double modulus)
    {
      return scale * std::tgamma(1. + 1. / modulus);
    }

    double
    FacetStrengthSampler::weibull_variance(const double scale,
                                           const double modulus)
    {
      const double g1 = std::tgamma(1. + 1. / modulus);
      const double g2 = std::tgamma(1. + 2. / modulus);
      return scale * scale * (g2 - g1 * g1);
    }

    std::string
    FacetStrengthSampler::description() const
    {
      std::ostringstream s;
      if (parameters.distribution == Distribution::fixed)
        s << "facet strength: fixed, T_max = " << parameters.max_traction / 1e9
          << " GPa, K_IC = " << parameters.fracture_toughness / 1e6
          << " MPa m^1/2";
      else
        s << "facet strength: Weibull, T0 = " << parameters.max_traction / 1e9
          << " GPa (m = " << parameters.max_traction_modulus << ", mean = "
          << weibull_mean(parameters.max_traction,
                          parameters.max_traction_modulus) /
               1e9
          << " GPa), K0 = " << parameters.fracture_toughness / 1e6
          << " MPa m^1/2 (m = " << parameters.fracture_toughness_modulus
          << ", mean = "
          << weibull_mean(parameters.fracture_toughness,
                          parameters.fracture_toughness_modulus) /
               1e6
          << " MPa m^1/2), seed = " << parameters.seed
          << (parameters.field == Parameters::Field::grain_boundary ?
                ", one draw per grain boundary" :
                "");
      return s.str();
    }
  } // namespace Materials
} // namespace GrainShear
