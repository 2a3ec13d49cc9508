#include <deal.II/base/symmetric_tensor.h>

#include <grainshear/materials/anisotropic_hencky.h>
#include <grainshear/materials/isotropic_hencky.h>
#include <grainshear/materials/j2_thermoviscoplastic.h>
#include <grainshear/materials/law_table.h>

#include <fstream>

#include <cmath>
#include <cstdint>
#include <sstream>

namespace GrainShear
{
  namespace Materials
  {
    using namespace dealii;

    void
    SteelParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Materials");
      prm.enter_subsection("Steel");
      prm.add_parameter("Model",
                        model,
                        "thermo-viscoplastic: finite-strain J2 with the "
                        "overstress power law of Eq. (3) and the flow stress "
                        "of Eq. (5) (Sec. 2.2); elastic: isotropic Hencky with "
                        "the same E and ν.",
                        Patterns::Selection("thermo-viscoplastic|elastic"));
      prm.add_parameter(
        "Kinematics",
        kinematics,
        "Deformation gradient the steel's law sees at the 2x2 Gauss points "
        "of a cell. F-bar: F̄ = (J0/J)^(1/2) F, the isochoric part of F with "
        "the volume change J0 of the cell centre, and the nodal force the "
        "exact derivative of the stored energy of F̄ (de Souza Neto et al. "
        "1996); it does not lock in the isochoric J2 plastic flow of Sec. 2.2 "
        "and equals full wherever F is uniform in a cell. full: F itself, "
        "which locks in non-uniform plastic flow (flat punch, a/h = 8: "
        "pressure 18 % above Prandtl's limit and still rising, F-bar 4.7 %; "
        "doc/fbar.md). The ceramic is always full.",
        Patterns::Selection("F-bar|full"));
      prm.add_parameter("Young's modulus",
                        youngs_modulus_GPa,
                        "E of the flyer and target steel (GPa), Table 2.",
                        Patterns::Double(1e-3));
      prm.add_parameter("Poisson's ratio",
                        poisson_ratio,
                        "ν of the steel, Table 2.",
                        Patterns::Double(0., 0.4999));
      prm.add_parameter("Density",
                        density,
                        "ρ of the steel (kg/m^3), Table 2.",
                        Patterns::Double(1.));
      prm.add_parameter("Yield stress",
                        yield_stress_GPa,
                        "σ0: initial flow stress of Eq. (5) (GPa), Table 2. "
                        "Sec. 3.2.1 compares 1 and 0.4.",
                        Patterns::Double(1e-6));
      prm.add_parameter("Reference plastic strain",
                        reference_plastic_strain,
                        "ε0 of the hardening law, Eq. (5), Table 2.",
                        Patterns::Double(1e-9));
      prm.add_parameter("Reference plastic strain rate",
                        reference_plastic_strain_rate,
                        "ε̇0 of the overstress power law, Eq. (3) (1/s), Table 2.",
                        Patterns::Double(1e-12));
      prm.add_parameter("Rate sensitivity exponent",
                        rate_sensitivity_exponent,
                        "α_r of Eq. (3), Table 2.",
                        Patterns::Double(1e-3));
      prm.add_parameter("Hardening exponent",
                        hardening_exponent,
                        "β of Eq. (5), Table 2 (1000: almost no hardening); "
                        "Sec. 3.2.2 compares 1000, 50, 10 and 5.",
                        Patterns::Double(1e-3));
      prm.add_parameter("Reference temperature",
                        reference_temperature,
                        "T0 of Eq. (5) (K), Table 3.",
                        Patterns::Double(0.));
      prm.add_parameter("Melting temperature",
                        melting_temperature,
                        "Tm of Eq. (5) (K), Table 3.",
                        Patterns::Double(0.));
      prm.add_parameter("Thermal softening exponent",
                        thermal_softening_exponent,
                        "γ of Eq. (5), Table 3.",
                        Patterns::Double(1e-6));
      prm.add_parameter("Melt residual fraction",
                        melt_residual_fraction,
                        "Fraction of the flow stress kept at and beyond Tm "
                        "(a GrainShear choice: Eq. (5) alone gives zero); the "
                        "melt then flows as a viscous fluid.",
                        Patterns::Double(1e-6, 1.));
      prm.add_parameter("Taylor-Quinney coefficient",
                        taylor_quinney_coefficient,
                        "δ: fraction of the plastic work turned into heat, "
                        "Q = δ Ẇ^p, Table 3.",
                        Patterns::Double(0., 1.));
      prm.add_parameter("Specific heat",
                        specific_heat,
                        "c of the steel (J/kg/K), Table 3.",
                        Patterns::Double(1e-6));
      prm.add_parameter("Thermal conductivity",
                        thermal_conductivity,
                        "k of the steel (W/m/K), Table 3.",
                        Patterns::Double(0.));
      prm.add_parameter(
        "Thermal expansion",
        thermal_expansion,
        "Linear thermal expansion of the steel (1e-6/K), used with "
        "Physics/Heat/Thermal expansion = true; the default is that of "
        "AISI 4340 near room temperature (ASM Handbook, vol. 1).",
        Patterns::Double(-100., 100.));
      prm.leave_subsection();
      prm.leave_subsection();
    }

    void
    CeramicParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Materials");
      prm.enter_subsection("Ceramic");
      prm.add_parameter("Model",
                        model,
                        "anisotropic: transversely isotropic grains of Table 1 "
                        "(Hencky strain, S = C:H); isotropic: isotropic Hencky "
                        "with the Young's modulus and Poisson's ratio below.",
                        Patterns::Selection("anisotropic|isotropic"));
      prm.add_parameter("C11",
                        C11_GPa,
                        "C11 = C22 of the crystal (GPa), Table 1.",
                        Patterns::Double(0.));
      prm.add_parameter("C12",
                        C12_GPa,
                        "C12 of the crystal (GPa), Table 1.",
                        Patterns::Double());
      prm.add_parameter("C13",
                        C13_GPa,
                        "C13 = C23 of the crystal (GPa), Table 1.",
                        Patterns::Double());
      prm.add_parameter(
        "C33",
        C33_GPa,
        "C33 of the crystal (GPa), axis 3 = symmetry axis, Table 1.",
        Patterns::Double(0.));
      prm.add_parameter("C44",
                        C44_GPa,
                        "C44 = C55 (23 and 13 shears, standard Voigt order) of "
                        "the crystal (GPa); Table 1 calls it C55 = C66. "
                        "C66 = (C11 - C12)/2 follows.",
                        Patterns::Double(0.));
      prm.add_parameter("Density",
                        density,
                        "ρ of the ceramic (kg/m^3); the paper gives none, "
                        "3980 is alumina's.",
                        Patterns::Double(1.));
      prm.add_parameter("Young's modulus",
                        youngs_modulus_GPa,
                        "E of the isotropic ceramic option (GPa).",
                        Patterns::Double(1e-3));
      prm.add_parameter("Poisson's ratio",
                        poisson_ratio,
                        "ν of the isotropic ceramic option.",
                        Patterns::Double(0., 0.4999));
      prm.add_parameter(
        "Orientation",
        orientation,
        "random: each grain draws its orientation from the seed; "
        "fixed: every grain uses Axis along z and Angle; file: each grain "
        "takes its orientation from Orientation file, by the label the "
        "Geometry/Polycrystal/Microstructure file gives it.",
        Patterns::Selection("random|fixed|file"));
      prm.add_parameter(
        "Orientation file",
        orientation_file,
        "For Orientation = file: one grain per line, 'label phi1 Phi phi2', "
        "the grain's label in the microstructure file (physical tag or pixel "
        "label) and its Bunge Euler angles (ZXZ, degrees, crystal axes "
        "relative to the specimen frame with x, y in the plane and z out of "
        "it, as EBSD and Neper write them); '#' starts a comment. Every grain "
        "of the microstructure needs a line.",
        Patterns::Anything());
      prm.add_parameter("Axis along z",
                        axis_along_z,
                        "Crystal axis lying along z (out of plane): 1, 2, 3 or "
                        "random (drawn per grain).",
                        Patterns::Selection("1|2|3|random"));
      prm.add_parameter("Angle",
                        angle_degrees,
                        "In-plane angle of the other two crystal axes for "
                        "Orientation = fixed (degrees).",
                        Patterns::Double(-360., 360.));
      prm.add_parameter("Seed",
                        seed,
                        "Seed of the random grain orientations.",
                        Patterns::Integer(0));
      prm.add_parameter("Specific heat",
                        specific_heat,
                        "c of the ceramic (J/kg/K), Table 3.",
                        Patterns::Double(1e-6));
      prm.add_parameter("Thermal conductivity",
                        thermal_conductivity,
                        "k of the ceramic (W/m/K), Table 3.",
                        Patterns::Double(0.));
      prm.add_parameter(
        "Thermal expansion a",
        thermal_expansion_a,
        "Linear thermal expansion perpendicular to the crystal axis 3 (the c "
        "axis of alumina), 1e-6/K; used by Solver/Residual stress. The "
        "default is a secant value of sapphire between room temperature and "
        "about 1500 K (doc/residual_stress.md).",
        Patterns::Double(-100., 100.));
      prm.add_parameter(
        "Thermal expansion c",
        thermal_expansion_c,
        "Linear thermal expansion along the crystal axis 3 (1e-6/K); see "
        "Thermal expansion a.",
        Patterns::Double(-100., 100.));
      prm.leave_subsection();
      prm.leave_subsection();
    }

    namespace
    {
      // splitmix64: a well-mixed 64-bit hash, portable across platforms.
      std::uint64_t
      splitmix64(std::uint64_t x)
      {
        x += 0x9e3779b97f4a7c15ULL;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        return x ^ (x >> 31);
      }

      // Uniform double in [0, 1) from the top 53 bits.
      double
      unit_uniform(const std::uint64_t x)
      {
        return (x >> 11) * (1.0 / 9007199254740992.0);
      }
    } // namespace

    GrainOrientation
    grain_orientation(const CeramicParameters &ceramic,
                      const unsigned int       grain_id)
    {
      GrainOrientation    o;
      const std::uint64_t h1 =
        splitmix64((std::uint64_t(ceramic.seed) << 32) ^ grain_id);
      const std::uint64_t h2 = splitmix64(h1);
      if (ceramic.axis_along_z == "random")
        o.axis_along_z = std::min<unsigned int>(2, 3. * unit_uniform(h1));
      else
        o.axis_along_z = std::stoi(ceramic.axis_along_z) - 1;
      o.angle = (ceramic.orientation == "random") ?
                  2. * M_PI * unit_uniform(h2) :
                  ceramic.angle_degrees * M_PI / 180.;
      o.rotation = grain_rotation(o.axis_along_z, o.angle);
      return o;
    }

    Tensor<2, 3>
    bunge_rotation(const double phi1, const double Phi, const double phi2)
    {
      const double c1 = std::cos(phi1), s1 = std::sin(phi1), c = std::cos(Phi),
                   s = std::sin(Phi), c2 = std::cos(phi2), s2 = std::sin(phi2);
      // g (specimen to crystal), rows = crystal axes in specimen coordinates.
      const double g[3][3] = {{c1 * c2 - s1 * s2 * c, s1 * c2 + c1 * s2 * c, s2 * s},
                              {-c1 * s2 - s1 * c2 * c, -s1 * s2 + c1 * c2 * c, c2 * s},
                              {s1 * s, -c1 * s, c}};
      Tensor<2, 3> R;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          R[i][j] = g[j][i];
      return R;
    }

    std::map<std::uint64_t, GrainOrientation>
    read_orientation_file(const std::string &file_name)
    {
      std::ifstream in(file_name);
      AssertThrow(in,
                  ExcMessage("Materials/Ceramic/Orientation file: cannot open '" +
                             file_name + "'."));
      std::map<std::uint64_t, GrainOrientation> result;
      std::string                               line;
      for (unsigned int number = 1; std::getline(in, line); ++number)
        {
          line = line.substr(0, line.find('#'));
          if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
          std::istringstream s(line);
          std::uint64_t      label;
          double             e[3];
          std::string        rest;
          AssertThrow((s >> label >> e[0] >> e[1] >> e[2]) && !(s >> rest),
                      ExcMessage("Orientation file '" + file_name + "', line " +
                                 std::to_string(number) +
                                 ": expected 'label phi1 Phi phi2' (degrees), "
                                 "got '" + line + "'."));
          GrainOrientation o;
          o.rotation = bunge_rotation(e[0] * M_PI / 180.,
                                      e[1] * M_PI / 180.,
                                      e[2] * M_PI / 180.);
          // For the fields: the crystal axis nearest z, the angle of the next.
          for (unsigned int k = 0; k < 3; ++k)
            if (std::abs(o.rotation[2][k]) > std::abs(o.rotation[2][o.axis_along_z]))
              o.axis_along_z = k;
          const unsigned int next = (o.axis_along_z + 1) % 3;
          o.angle = std::atan2(o.rotation[1][next], o.rotation[0][next]);
          AssertThrow(result.emplace(label, o).second,
                      ExcMessage("Orientation file '" + file_name + "', line " +
                                 std::to_string(number) + ": grain " +
                                 std::to_string(label) + " appears twice."));
        }
      return result;
    }

    namespace
    {
      /// Constants a ceramic cannot have: the message names the parameter.
      /// Bounds are ten times the largest of real solids (diamond: C11 =
      /// 1080 GPa, 2200 W/(m K); osmium: 22600 kg/m^3), so that a typo in
      /// the exponent is refused here, not found as an instability later.
      void
      check_ceramic(const CeramicParameters &c)
      {
        const auto within = [](const double x, const double high) {
          return x > 0. && x <= high;
        };
        const auto text = [](const double x) {
          std::ostringstream s;
          s << x;
          return s.str();
        };
        const std::string where = "Materials/Ceramic/";
        AssertThrow(within(c.density, 2.3e5),
                    ExcMessage(where + "Density = " + text(c.density) +
                               " kg/m^3: must be in (0, 2.3e5]."));
        AssertThrow(within(c.thermal_conductivity, 2.2e4),
                    ExcMessage(where + "Thermal conductivity: must be in (0, "
                                       "2.2e4] W/(m K)."));
        AssertThrow(within(c.specific_heat, 1e5),
                    ExcMessage(where + "Specific heat: must be in (0, 1e5] "
                                       "J/(kg K)."));
        if (c.model == "isotropic")
          {
            AssertThrow(within(c.youngs_modulus_GPa, 1.1e4),
                        ExcMessage(where + "Young's modulus: must be in (0, "
                                           "1.1e4] GPa."));
            return;
          }
        for (const auto &[name, value] :
             {std::make_pair("C11", c.C11_GPa),
              std::make_pair("C33", c.C33_GPa),
              std::make_pair("C44", c.C44_GPa)})
          AssertThrow(within(value, 1.1e4),
                      ExcMessage(where + name + " = " + text(value) +
                                 " GPa: must be in (0, 1.1e4] GPa."));
        for (const auto &[name, value] : {std::make_pair("C12", c.C12_GPa),
                                          std::make_pair("C13", c.C13_GPa)})
          AssertThrow(std::abs(value) <= 1.1e4,
                      ExcMessage(where + name + ": must be within 1.1e4 GPa."));
        // Transversely isotropic stiffness, positive definite (strain
        // energy > 0 for every strain): C11 > |C12|, C44 > 0 and
        // (C11 + C12) C33 > 2 C13^2.
        AssertThrow(c.C11_GPa > std::abs(c.C12_GPa) &&
                      (c.C11_GPa + c.C12_GPa) * c.C33_GPa >
                        2. * c.C13_GPa * c.C13_GPa,
                    ExcMessage(where + "C11, C12, C13, C33: the stiffness is "
                                       "not positive definite (it needs C11 > "
                                       "|C12| and (C11 + C12) C33 > 2 C13^2): "
                                       "some strain would release energy."));
      }
    } // namespace

    LawTable::LawTable(const SteelParameters        &steel,
                       const CeramicParameters      &ceramic,
                       const std::optional<double> &expansion_from)
      : ceramic(ceramic)
      , expansion_from(expansion_from)
      , crystal_stiffness(
          transversely_isotropic_stiffness(1e9 * ceramic.C11_GPa,
                                           1e9 * ceramic.C12_GPa,
                                           1e9 * ceramic.C13_GPa,
                                           1e9 * ceramic.C33_GPa,
                                           1e9 * ceramic.C44_GPa))
      , steel_thermal{steel.density,
                      steel.specific_heat,
                      steel.thermal_conductivity,
                      steel.taylor_quinney_coefficient}
      , ceramic_thermal{ceramic.density,
                        ceramic.specific_heat,
                        ceramic.thermal_conductivity,
                        0.}
      , steel_kinematics(steel.kinematics == "full" ? Kinematics::full :
                                                      Kinematics::f_bar)
    {
      const double steel_alpha =
        expansion_from ? 1e-6 * steel.thermal_expansion : 0.;
      const double T_alpha = expansion_from.value_or(293.);
      check_ceramic(ceramic);
      if (ceramic.model == "anisotropic" && ceramic.orientation == "file")
        orientation_of_label = read_orientation_file(ceramic.orientation_file);
      if (steel.model == "thermo-viscoplastic")
        {
          J2Thermoviscoplastic::Parameters p;
          p.youngs_modulus                = 1e9 * steel.youngs_modulus_GPa;
          p.poisson_ratio                 = steel.poisson_ratio;
          p.density                       = steel.density;
          p.yield_stress                  = 1e9 * steel.yield_stress_GPa;
          p.reference_plastic_strain      = steel.reference_plastic_strain;
          p.reference_plastic_strain_rate = steel.reference_plastic_strain_rate;
          p.rate_sensitivity_exponent     = steel.rate_sensitivity_exponent;
          p.hardening_exponent            = steel.hardening_exponent;
          p.reference_temperature         = steel.reference_temperature;
          p.melting_temperature           = steel.melting_temperature;
          p.thermal_softening_exponent    = steel.thermal_softening_exponent;
          p.melt_residual_fraction        = steel.melt_residual_fraction;
          p.taylor_quinney_coefficient    = steel.taylor_quinney_coefficient;
          p.specific_heat                 = steel.specific_heat;
          p.thermal_conductivity          = steel.thermal_conductivity;
          p.thermal_expansion               = steel_alpha;
          p.expansion_reference_temperature = T_alpha;
          laws.emplace_back(std::make_unique<J2Thermoviscoplastic>(p));
        }
      else
        {
          IsotropicHencky::Parameters s;
          s.youngs_modulus = 1e9 * steel.youngs_modulus_GPa;
          s.poisson_ratio  = steel.poisson_ratio;
          s.density        = steel.density;
          s.thermal_expansion               = steel_alpha;
          s.expansion_reference_temperature = T_alpha;
          laws.emplace_back(std::make_unique<IsotropicHencky>(s));
        }
      orientations.emplace_back();
      stiffness_of_law.push_back(rotated_plane_strain_stiffness(
        isotropic_stiffness(1e9 * steel.youngs_modulus_GPa, steel.poisson_ratio),
        Tensor<2, 3>(unit_symmetric_tensor<3>())));
      eigenstress_of_law.emplace_back();
      if (ceramic.model == "isotropic")
        {
          IsotropicHencky::Parameters c;
          c.youngs_modulus = 1e9 * ceramic.youngs_modulus_GPa;
          c.poisson_ratio  = ceramic.poisson_ratio;
          c.density        = ceramic.density;
          // The mean of the crystal's expansions.
          c.thermal_expansion =
            expansion_from ? 1e-6 *
                               (2. * ceramic.thermal_expansion_a +
                                ceramic.thermal_expansion_c) /
                               3. :
                             0.;
          c.expansion_reference_temperature = T_alpha;
          laws.emplace_back(std::make_unique<IsotropicHencky>(c));
          orientations.emplace_back();
          stiffness_of_law.push_back(rotated_plane_strain_stiffness(
            isotropic_stiffness(c.youngs_modulus, c.poisson_ratio),
            Tensor<2, 3>(unit_symmetric_tensor<3>())));
          eigenstress_of_law.emplace_back();
        }
    }

    void
    LawTable::set_residual_cooling(const double temperature_change)
    {
      AssertThrow(law_of_grain.empty(),
                  ExcMessage("LawTable::set_residual_cooling() after the "
                             "first grain law was made."));
      residual_cooling = temperature_change;
    }

    unsigned int
    LawTable::law_index(const bool in_specimen, const unsigned int grain)
    {
      if (!in_specimen)
        return 0;
      if (ceramic.model == "isotropic")
        return 1;
      if (grain >= law_of_grain.size())
        law_of_grain.resize(grain + 1, numbers::invalid_unsigned_int);
      if (law_of_grain[grain] == numbers::invalid_unsigned_int)
        {
          GrainOrientation o;
          if (ceramic.orientation == "file")
            {
              AssertThrow(grain < grain_labels.size(),
                          ExcMessage("Materials/Ceramic/Orientation = file: "
                                     "the grains have no labels (they need "
                                     "Geometry/Polycrystal/Microstructure "
                                     "file)."));
              const auto it = orientation_of_label.find(grain_labels[grain]);
              AssertThrow(it != orientation_of_label.end(),
                          ExcMessage("Orientation file '" +
                                     ceramic.orientation_file + "': no line for "
                                     "grain " +
                                     std::to_string(grain_labels[grain]) + "."));
              o = it->second;
            }
          else
            o = grain_orientation(ceramic, grain);
          law_of_grain[grain] = laws.size();
          const double alpha_a = 1e-6 * ceramic.thermal_expansion_a;
          const double alpha_c = 1e-6 * ceramic.thermal_expansion_c;
          const double alpha_mean = (2. * alpha_a + alpha_c) / 3.;
          const double                 run  = expansion_from ? 1. : 0.;
          const ThermalEigenstress thermal = rotated_thermal_eigenstress(
            crystal_stiffness,
            o.rotation,
            {{(alpha_a - alpha_mean) * residual_cooling,
              (alpha_a - alpha_mean) * residual_cooling,
              (alpha_c - alpha_mean) * residual_cooling}},
            {{run * alpha_a, run * alpha_a, run * alpha_c}},
            expansion_from.value_or(293.));
          stiffness_of_law.push_back(
            rotated_plane_strain_stiffness(crystal_stiffness, o.rotation));
          eigenstress_of_law.push_back(thermal.residual);
          laws.emplace_back(std::make_unique<AnisotropicHencky>(
            stiffness_of_law.back(), ceramic.density, thermal));
          orientations.push_back(o);
        }
      return law_of_grain[grain];
    }
  } // namespace Materials
} // namespace GrainShear
