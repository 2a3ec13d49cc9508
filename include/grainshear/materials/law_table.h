#ifndef grainshear_materials_law_table_h
#define grainshear_materials_law_table_h

#include <deal.II/base/parameter_handler.h>

#include <grainshear/materials/bulk_law.h>
#include <grainshear/materials/elastic_stiffness.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Which deformation gradient the law of a cell sees at its Gauss points:
     * F_q itself (full), or F̄_q = (J_0/J_q)^(1/2) F_q with J_0 the Jacobian
     * at the cell centre (F-bar, physics/f_bar.h), which does not lock in
     * isochoric plastic flow.
     */
    enum class Kinematics
    {
      full,
      f_bar
    };

    /// Steel anvils (Table 2), subsection "Materials/Steel", paper units.
    struct SteelParameters
    {
      std::string model = "thermo-viscoplastic"; ///< or "elastic"
      std::string kinematics = "F-bar";          ///< or "full"
      double youngs_modulus_GPa = 214.3; ///< E (GPa)
      double poisson_ratio      = 0.299; ///< ν
      double density            = 7861.; ///< ρ (kg/m^3)
      double yield_stress_GPa   = 1.;    ///< σ0 (GPa), Eq. 5
      double reference_plastic_strain      = 0.026; ///< ε0, Eq. 5
      double reference_plastic_strain_rate = 1000.; ///< ε̇0 (1/s), Eq. 3
      double rate_sensitivity_exponent     = 3.;    ///< α_r, Eq. 3
      double hardening_exponent            = 1000.; ///< β, Eq. 5
      double reference_temperature         = 293.;  ///< T0 (K), Eq. 5
      double melting_temperature           = 1700.; ///< Tm (K), Eq. 5
      double thermal_softening_exponent    = 0.5;   ///< γ, Eq. 5
      double melt_residual_fraction        = 0.01;  ///< flow stress fraction kept at Tm
      double taylor_quinney_coefficient    = 0.9;   ///< δ, Table 3
      double specific_heat                 = 477.;  ///< c (J/kg/K), Table 3
      double thermal_conductivity          = 38.;   ///< k (W/m/K), Table 3
      /// α (1e-6/K), AISI 4340 near room temperature
      double thermal_expansion             = 12.3;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// Ceramic specimen (Table 1), subsection "Materials/Ceramic", paper units.
    struct CeramicParameters
    {
      std::string model =
        "anisotropic"; ///< "anisotropic" (Table 1) or "isotropic"
      double C11_GPa = 465., C12_GPa = 124., C13_GPa = 117., C33_GPa = 563.,
             C44_GPa = 233.;  ///< standard Voigt order, axis 3 symmetric
      double density = 3980.; ///< ρ (kg/m^3); a choice, the paper gives none
      double youngs_modulus_GPa  = 380.; ///< E (GPa) for the isotropic option
      double poisson_ratio       = 0.22; ///< ν for the isotropic option
      /// "random" per grain, "fixed", or "file" (Orientation file)
      std::string  orientation   = "random";
      /// Grain label, then Bunge Euler angles φ1 Φ φ2 (degrees) per line.
      std::string  orientation_file = "";
      std::string  axis_along_z  = "random"; ///< "1", "2", "3" or "random"
      double       angle_degrees = 0.;       ///< in-plane angle for "fixed"
      unsigned int seed          = 1; ///< seed of the random orientations
      double specific_heat        = 795.; ///< c (J/kg/K), Table 3
      double thermal_conductivity = 26.;  ///< k (W/m/K), Table 3
      /// Linear thermal expansion perpendicular to and along the crystal
      /// axis 3 (the c axis), 1e-6/K: secant values of sapphire between
      /// room temperature and ~1500 K (doc/residual_stress.md).
      double thermal_expansion_a = 8.3, thermal_expansion_c = 9.1;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// Orientation of one grain: crystal axis along z and in-plane angle
    /// (rad); for a grain of an orientation file, the crystal axis nearest z
    /// and the in-plane angle of the next one (what the fields show), and
    /// its full rotation.
    struct GrainOrientation
    {
      unsigned int axis_along_z = 2;
      double       angle        = 0.;
      /// Crystal axes to the global frame (column k = crystal axis k).
      dealii::Tensor<2, 3> rotation;
    };

    /**
     * Rotation of Bunge Euler angles (φ1, Φ, φ2, rad), the ZXZ convention of
     * texture analysis (EBSD, Neper): g = R_z(φ2) R_x(Φ) R_z(φ1) takes
     * specimen to crystal coordinates, and its transpose, returned here,
     * takes the crystal axes to the specimen frame (x, y in the plane of the
     * simulation, z out of it).
     */
    dealii::Tensor<2, 3>
    bunge_rotation(const double phi1, const double Phi, const double phi2);

    /**
     * Orientations by grain label from a file: one grain per line,
     * "label phi1 Phi phi2" (Bunge Euler angles in degrees), '#' starts a
     * comment. Throws naming the file and line on bad input or a repeated
     * label.
     */
    std::map<std::uint64_t, GrainOrientation>
    read_orientation_file(const std::string &file_name);

    /**
     * Orientation of grain @p grain_id: fixed, or drawn from a hash of
     * (seed, grain id) so it depends neither on the number of MPI ranks nor on
     * the order in which grains are visited.
     */
    GrainOrientation
    grain_orientation(const CeramicParameters &ceramic,
                      const unsigned int       grain_id);

    /// Thermal data of a material (SI), for the heat equation and heating.
    struct ThermalProperties
    {
      double density;              ///< ρ (kg/m^3)
      double specific_heat;        ///< c (J/kg/K)
      double conductivity;         ///< k (W/m/K)
      double taylor_quinney;       ///< δ: heat fraction of the plastic work
    };

    /**
     * The bulk laws of a run (SI inside): law 0 is the steel of flyer and
     * target; the specimen has one law if isotropic, else one per grain
     * (each with its own rotated stiffness), created on first request.
     */
    class LawTable
    {
    public:
      /// @p expansion_from: with a value, the laws carry the thermal strain
      /// α (T − T0) from that temperature T0 (Physics/Heat/Thermal
      /// expansion); without, none.
      LawTable(const SteelParameters        &steel,
               const CeramicParameters      &ceramic,
               const std::optional<double> &expansion_from = {});

      /// Index of the law of a cell (in the specimen or not) of grain @p grain.
      unsigned int
      law_index(const bool in_specimen, const unsigned int grain);

      /**
       * Give the anisotropic grains the residual eigenstrain of a cooling by
       * @p temperature_change (K, negative when cooling) from a stress-free
       * state: ε* = (α − ᾱ I) ΔT with α = diag(α_a, α_a, α_c) in the crystal
       * frame and ᾱ = (2 α_a + α_c)/3 (solver/residual_stress.h: the
       * aggregate's mean contraction is taken up by the reference
       * configuration; the mismatch of each grain with it stays). Call
       * before the first law_index().
       */
      void
      set_residual_cooling(const double temperature_change);

      /// The small-strain plane-strain stiffness of law @p index at F = I
      /// (the elastic part for the steel).
      const PlaneStrainStiffness &
      small_strain_stiffness(const unsigned int index) const
      {
        return stiffness_of_law[index];
      }

      /// The eigenstress s* = 𝒞 : ε* of law @p index (zero without an
      /// eigenstrain).
      const PlaneStrainEigenstress &
      eigenstress(const unsigned int index) const
      {
        return eigenstress_of_law[index];
      }

      /// The label of every grain id (StackMesh::grain_label), by which an
      /// orientation file names its grains.
      void
      set_grain_labels(const std::vector<std::uint64_t> &labels)
      {
        grain_labels = labels;
      }

      const BulkLaw &
      law(const unsigned int index) const
      {
        return *laws[index];
      }
      unsigned int
      n_laws() const
      {
        return laws.size();
      }
      /// Kinematics of the cells of law @p index: the steel's choice for law
      /// 0, full for the ceramic.
      Kinematics
      kinematics(const unsigned int index) const
      {
        return index == 0 ? steel_kinematics : Kinematics::full;
      }

      /// Thermal data of the material of law @p index (Table 3).
      const ThermalProperties &
      thermal(const unsigned int index) const
      {
        return index == 0 ? steel_thermal : ceramic_thermal;
      }

      /// Orientation of the grain that law @p index belongs to (specimen laws
      /// only).
      const GrainOrientation &
      orientation_of_law(const unsigned int index) const
      {
        return orientations[index];
      }

    private:
      const CeramicParameters               ceramic;
      std::vector<std::unique_ptr<BulkLaw>> laws;
      std::vector<PlaneStrainStiffness>     stiffness_of_law;
      std::vector<PlaneStrainEigenstress>   eigenstress_of_law;
      /// ΔT of set_residual_cooling() (K); 0: no residual eigenstrain.
      double residual_cooling = 0.;
      /// T0 of the thermal strains of the run, if they are on.
      const std::optional<double> expansion_from;
      std::vector<GrainOrientation>         orientations;
      /// Orientation = file: the file's orientations, and each grain's label.
      std::map<std::uint64_t, GrainOrientation> orientation_of_label;
      std::vector<std::uint64_t>                grain_labels;
      std::vector<unsigned int>             law_of_grain;
      VoigtStiffness                        crystal_stiffness;
      const ThermalProperties               steel_thermal, ceramic_thermal;
      const Kinematics                      steel_kinematics;
    };
  } // namespace Materials
} // namespace GrainShear

#endif
