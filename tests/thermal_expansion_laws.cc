// Thermal strains in the bulk laws (Physics/Heat/Thermal expansion,
// doc/residual_stress.md), checked against exact statements:
// 1. free expansion in plane strain: heated by dT = 200 K, a body free in
//    its plane and held at eps_zz = 0 carries no in-plane stress when its
//    in-plane Hencky strain is the free strain. Isotropic (steel, alpha =
//    12.3e-6/K): H = (1 + nu) alpha dT I, and sigma_zz J = -E alpha dT
//    exactly (Hencky: the stress is linear in H). Anisotropic grain (Table 1,
//    alpha_a = 8.3e-6, alpha_c = 9.1e-6/K, random orientation): H solves
//    D h = s*(dT), the in-plane thermal stress. Printed: |P| / (E alpha dT),
//    to be at round-off (< 1e-12), for the isotropic Hencky law, the J2 law
//    (virgin history; held at eps_zz = 0 the heated body has the deviatoric
//    stress of sigma_zz, E alpha dT = 527 MPa, below the flow stress at
//    493 K, so it stays elastic) and the grain;
// 2. dW/dT at fixed F, returned by each law for the solver's work of the
//    thermal strains, against a central difference of W in T (relative
//    error < 1e-7) at a random F;
// 3. the lane-parallel update (update_lanes) equals the scalar one
//    (update) in P, sigma_zz, W and dW/dT to 1e-13 relative, with and
//    without a residual eigenstrain.
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>
#include <grainshear/materials/anisotropic_hencky.h>
#include <grainshear/materials/hencky_strain.h>
#include <grainshear/materials/isotropic_hencky.h>
#include <grainshear/materials/j2_thermoviscoplastic.h>

#include <random>
#include <vector>

#include "tests.h"

using namespace dealii;
using namespace GrainShear::Materials;

namespace
{
  const double T0 = 293., dT = 200.;

  /// F = exp(H) for a symmetric in-plane H (a pure stretch).
  Tensor<2, 2>
  stretch(const double Hxx, const double Hyy, const double Hxy)
  {
    SymmetricTensor<2, 2> H;
    H[0][0] = Hxx;
    H[1][1] = Hyy;
    H[0][1] = Hxy;
    Tensor<2, 2> F;
    for (const auto &e : eigenvectors(H))
      F += std::exp(e.first) * outer_product(e.second, e.second);
    return F;
  }

  double
  norm(const Tensor<2, 2> &P)
  {
    return P.norm();
  }

  /// One point through update(): P, σ_zz, W, dW/dT.
  struct Result
  {
    Tensor<2, 2> P;
    double       sigma_zz = 0, W = 0, dWdT = 0;
  };

  Result
  scalar(const BulkLaw &law, const Tensor<2, 2> &F, const double T)
  {
    Result              r;
    double              Wp = 0;
    std::vector<double> old_state(law.n_state_variables()),
      new_state(law.n_state_variables());
    law.initialize_state(ArrayView<double>(old_state));
    BulkInput in;
    in.deformation_gradient = ArrayView<const Tensor<2, 2>>(&F, 1);
    in.temperature          = ArrayView<const double>(&T, 1);
    in.time_step            = 1e-12;
    BulkOutput out;
    out.first_piola            = ArrayView<Tensor<2, 2>>(&r.P, 1);
    out.sigma_zz               = ArrayView<double>(&r.sigma_zz, 1);
    out.stored_energy_density  = ArrayView<double>(&r.W, 1);
    out.plastic_work_rate      = ArrayView<double>(&Wp, 1);
    out.temperature_derivative = ArrayView<double>(&r.dWdT, 1);
    law.update(in,
               ArrayView<const double>(old_state),
               ArrayView<double>(new_state),
               out);
    return r;
  }

  /// The same point in every lane through update_lanes(); lane 1's result.
  Result
  lanes(const BulkLaw &law, const Tensor<2, 2> &F, const double T)
  {
    const unsigned int  nv = law.n_state_variables();
    std::vector<double> old_state(4 * nv + 1),
      new_state(LaneInput::width * 4 * nv + 1);
    for (unsigned int q = 0; q < 4; ++q)
      if (nv > 0)
        law.initialize_state(ArrayView<double>(old_state.data() + q * nv, nv));
    LaneInput in;
    in.has_temperature = true;
    in.time_step       = 1e-12;
    for (unsigned int l = 0; l < LaneInput::width; ++l)
      {
        in.law[l]       = &law;
        in.old_state[l] = old_state.data();
        in.new_state[l] = new_state.data() + l * 4 * nv;
        for (unsigned int q = 0; q < 4; ++q)
          {
            for (unsigned int c = 0; c < 4; ++c)
              in.deformation_gradient[q][c][l] = F[c / 2][c % 2];
            in.temperature[q][l] = T;
          }
      }
    LaneOutput out;
    law.update_lanes(in, out);
    const unsigned int l = LaneInput::width > 1 ? 1 : 0;
    Result             r;
    for (unsigned int c = 0; c < 4; ++c)
      r.P[c / 2][c % 2] = out.first_piola[0][c][l];
    r.sigma_zz = out.sigma_zz[0][l];
    r.W        = out.stored_energy_density[0][l];
    r.dWdT     = out.temperature_derivative[0][l];
    return r;
  }

  void
  check_derivative_and_lanes(const std::string &name, const BulkLaw &law)
  {
    const Tensor<2, 2> F({{1.002, 0.0013}, {-0.0008, 0.9985}});
    const double       T = T0 + 300., h = 1.;
    const Result       r = scalar(law, F, T);
    const double       fd =
      (scalar(law, F, T + h).W - scalar(law, F, T - h).W) / (2 * h);
    const Result l       = lanes(law, F, T);
    const double scale_P = norm(r.P), scale_W = std::abs(r.W);
    const double lane_error =
      std::max({norm(l.P - r.P) / scale_P,
                std::abs(l.sigma_zz - r.sigma_zz) / scale_P,
                std::abs(l.W - r.W) / scale_W,
                std::abs(l.dWdT - r.dWdT) / std::abs(r.dWdT)});
    deallog << name << ": dW/dT = " << r.dWdT / 1e3
            << " kJ/m^3/K, central difference within 1e-7: "
            << (std::abs(r.dWdT - fd) < 1e-7 * std::abs(fd))
            << "; lanes = scalar to 1e-13: " << (lane_error < 1e-13)
            << std::endl;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(4);
  const double E = 214.3e9, nu = 0.299, alpha = 12.3e-6;

  // 1. Free expansion, isotropic.
  IsotropicHencky::Parameters ip;
  ip.youngs_modulus                  = E;
  ip.poisson_ratio                   = nu;
  ip.thermal_expansion               = alpha;
  ip.expansion_reference_temperature = T0;
  const IsotropicHencky iso(ip);

  J2Thermoviscoplastic::Parameters jp;
  jp.youngs_modulus                  = E;
  jp.poisson_ratio                   = nu;
  jp.thermal_expansion               = alpha;
  jp.expansion_reference_temperature = T0;
  const J2Thermoviscoplastic j2(jp);

  const double       theta  = alpha * dT;
  const Tensor<2, 2> F_free = stretch((1. + nu) * theta, (1. + nu) * theta, 0.);
  const double       J      = determinant(F_free);
  for (const auto &[name, law] :
       {std::make_pair("isotropic Hencky", static_cast<const BulkLaw *>(&iso)),
        std::make_pair("J2", static_cast<const BulkLaw *>(&j2))})
    {
      const Result r = scalar(*law, F_free, T0 + dT);
      deallog << name << ", free expansion: |P|/(E alpha dT) = "
              << norm(r.P) / (E * theta)
              << " (< 1e-12: " << (norm(r.P) < 1e-12 * E * theta)
              << "), sigma_zz J/(-E alpha dT) = "
              << r.sigma_zz * J / (-E * theta) << std::endl;
    }

  // 1. Free expansion, an anisotropic grain.
  const VoigtStiffness crystal =
    transversely_isotropic_stiffness(465e9, 124e9, 117e9, 563e9, 233e9);
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const Tensor<2, 3>                     R = grain_rotation(1, angle(rng));
  const std::array<double, 3>            alpha_c = {{8.3e-6, 8.3e-6, 9.1e-6}};
  const ThermalEigenstress               thermal =
    rotated_thermal_eigenstress(crystal, R, {{0., 0., 0.}}, alpha_c, T0);
  const PlaneStrainStiffness D = rotated_plane_strain_stiffness(crystal, R);
  const AnisotropicHencky    grain(D, 3980., thermal);
  {
    // Free in-plane strain: D h = β dT (3x3 solve).
    FullMatrix<double> A(3, 3);
    Vector<double>     b(3), h(3);
    for (unsigned int i = 0; i < 3; ++i)
      {
        for (unsigned int j = 0; j < 3; ++j)
          A(i, j) = D.in_plane[i][j];
        b(i) = thermal.per_kelvin.in_plane[i] * dT;
      }
    A.gauss_jordan();
    A.vmult(h, b);
    const Result r = scalar(grain, stretch(h(0), h(1), 0.5 * h(2)), T0 + dT);
    const double scale = 473e9 * 8.6e-6 * dT;
    deallog << "grain, free expansion: |P|/(E alpha dT) = " << norm(r.P) / scale
            << " (< 1e-12: " << (norm(r.P) < 1e-12 * scale) << ")" << std::endl;
  }

  // 2., 3.
  check_derivative_and_lanes("isotropic Hencky", iso);
  check_derivative_and_lanes("J2", j2);
  check_derivative_and_lanes("grain", grain);
  const ThermalEigenstress with_residual = rotated_thermal_eigenstress(
    crystal, R, {{-4e-4, -4e-4, 8e-4}}, alpha_c, T0);
  const AnisotropicHencky cooled(D, 3980., with_residual);
  check_derivative_and_lanes("grain with a residual eigenstrain", cooled);
}
