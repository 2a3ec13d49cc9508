#ifndef grainshear_materials_elastic_stiffness_h
#define grainshear_materials_elastic_stiffness_h

#include <deal.II/base/tensor.h>

#include <array>

namespace GrainShear
{
  namespace Materials
  {
    /// 6x6 stiffness in standard Voigt order (11, 22, 33, 23, 13, 12), Pa.
    using VoigtStiffness = std::array<std::array<double, 6>, 6>;

    /**
     * Transversely isotropic stiffness with symmetry axis 3 (Table 1 of the
     * paper, renumbered to standard Voigt order: C44 = C55 are the 23 and 13
     * shears, C66 = ½(C11 − C12) the 12 shear).
     */
    VoigtStiffness
    transversely_isotropic_stiffness(const double C11,
                                     const double C12,
                                     const double C13,
                                     const double C33,
                                     const double C44);

    /// Isotropic stiffness from Young's modulus E (Pa) and Poisson ratio ν.
    VoigtStiffness
    isotropic_stiffness(const double E, const double nu);

    /**
     * Rotation taking crystal axes to the global frame for a grain whose
     * crystal axis @p axis_along_z (0, 1 or 2) lies along global z and whose
     * other two axes (in cyclic order, so the frame stays right-handed) are
     * turned by @p angle (rad) in the x-y plane. Column k is crystal axis k.
     */
    dealii::Tensor<2, 3>
    grain_rotation(const unsigned int axis_along_z, const double angle);

    /**
     * Plane-strain stiffness of a rotated crystal: the 3x3 block acting on
     * (H_xx, H_yy, 2 H_xy) and the row giving S_zz. With one crystal axis
     * along z the in-plane and out-of-plane shears decouple exactly.
     */
    struct PlaneStrainStiffness
    {
      /// D[a][b], a, b in (xx, yy, xy), engineering shear on the strain side.
      std::array<std::array<double, 3>, 3> in_plane;
      /// S_zz = zz_row · (H_xx, H_yy, 2 H_xy).
      std::array<double, 3> zz_row;
    };

    /**
     * The stress C : ε* of an eigenstrain ε* (a thermal strain) given in the
     * crystal frame by its normal components (shears zero), rotated to the
     * global frame by @p R: the in-plane components (xx, yy, xy), σ*_zz and
     * the energy density ½ ε* : C : ε* of the eigenstrain held at zero total
     * strain (plane strain: ε_zz = 0; the out-of-plane shears of a general
     * rotation carry no in-plane force and are left out, as in
     * rotated_plane_strain_stiffness()).
     */
    struct PlaneStrainEigenstress
    {
      std::array<double, 3> in_plane{};
      double                zz             = 0.;
      double                energy_density = 0.;
    };

    PlaneStrainEigenstress
    rotated_eigenstress(const VoigtStiffness        &crystal,
                        const dealii::Tensor<2, 3>  &R,
                        const std::array<double, 3> &crystal_eigenstrain);

    /**
     * The eigenstress of a grain as a function of its temperature T: the
     * residual eigenstrain of the cooling pre-step plus the thermal
     * expansion α (T − T0) of the run, ε*(Θ) = ε_res + α Θ, Θ = T − T0:
     *   s*(Θ) = s_res + β Θ (β = 𝒞 : α),
     *   ψ*(Θ) = ½ ε* : 𝒞 : ε* = ψ_res + c0 Θ + ½ c1 Θ².
     */
    struct ThermalEigenstress
    {
      PlaneStrainEigenstress residual;   ///< s_res, ψ_res
      PlaneStrainEigenstress per_kelvin; ///< β (in plane, zz) (Pa/K)
      double c0 = 0.; ///< α : 𝒞 : ε_res (Pa/K)
      double c1 = 0.; ///< α : 𝒞 : α (Pa/K²)
      double reference_temperature = 0.; ///< T0 (K)
      bool   expands = false;            ///< α ≠ 0

      /// Θ = T − T0, or 0 for a grain without thermal expansion.
      double
      theta(const double temperature) const
      {
        return expands ? temperature - reference_temperature : 0.;
      }
    };

    /// ThermalEigenstress of a crystal with the normal eigenstrain
    /// @p residual and the expansion @p alpha (crystal frame, 1/K) from
    /// @p reference_temperature, rotated by @p R.
    ThermalEigenstress
    rotated_thermal_eigenstress(const VoigtStiffness        &crystal,
                                const dealii::Tensor<2, 3>  &R,
                                const std::array<double, 3> &residual,
                                const std::array<double, 3> &alpha,
                                const double                 reference_temperature);

    /// Rotate @p crystal by @p R (C'_ijkl = R_ia R_jb R_kc R_ld C_abcd),
    /// reduce.
    PlaneStrainStiffness
    rotated_plane_strain_stiffness(const VoigtStiffness       &crystal,
                                   const dealii::Tensor<2, 3> &R);

    /**
     * Largest in-plane wave speed (m/s) of a plane-strain stiffness: the
     * maximum over propagation directions n of sqrt(λ_max(Q(n))/ρ), with the
     * acoustic tensor Q_ik = C_ijkl n_j n_l, sampled every 0.25°.
     */
    double
    max_in_plane_wave_speed(const PlaneStrainStiffness &D, const double rho);

    /// Wave speeds (m/s) along in-plane direction @p n: {quasi-longitudinal,
    /// quasi-shear}.
    std::array<double, 2>
    in_plane_wave_speeds(const PlaneStrainStiffness &D,
                         const double                rho,
                         const dealii::Tensor<1, 2> &n);
  } // namespace Materials
} // namespace GrainShear

#endif
