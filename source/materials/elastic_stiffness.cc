#include <grainshear/materials/elastic_stiffness.h>

#include <algorithm>
#include <cmath>

namespace GrainShear
{
  namespace Materials
  {
    namespace
    {
      // Voigt index of the symmetric pair (i, j) in order 11, 22, 33, 23,
      // 13, 12.
      unsigned int
      voigt_index(const unsigned int i, const unsigned int j)
      {
        if (i == j)
          return i;
        const unsigned int s =
          i + j; // 1: (0,1) -> 5, 2: (0,2) -> 4, 3: (1,2) -> 3
        return s == 1 ? 5 : (s == 2 ? 4 : 3);
      }

      double
      component(const VoigtStiffness &C,
                const unsigned int    i,
                const unsigned int    j,
                const unsigned int    k,
                const unsigned int    l)
      {
        return C[voigt_index(i, j)][voigt_index(k, l)];
      }
    } // namespace

    VoigtStiffness
    transversely_isotropic_stiffness(const double C11,
                                     const double C12,
                                     const double C13,
                                     const double C33,
                                     const double C44)
    {
      VoigtStiffness C{};
      C[0][0] = C[1][1] = C11;
      C[0][1] = C[1][0] = C12;
      C[0][2] = C[2][0] = C[1][2] = C[2][1] = C13;
      C[2][2]                               = C33;
      C[3][3] = C[4][4] = C44;
      C[5][5]           = 0.5 * (C11 - C12);
      return C;
    }

    VoigtStiffness
    isotropic_stiffness(const double E, const double nu)
    {
      const double lambda = E * nu / ((1. + nu) * (1. - 2. * nu));
      const double mu     = E / (2. * (1. + nu));
      return transversely_isotropic_stiffness(
        lambda + 2. * mu, lambda, lambda, lambda + 2. * mu, mu);
    }

    dealii::Tensor<2, 3>
    grain_rotation(const unsigned int axis_along_z, const double angle)
    {
      const unsigned int   first  = (axis_along_z + 1) % 3;
      const unsigned int   second = (axis_along_z + 2) % 3;
      dealii::Tensor<2, 3> R;
      R[0][first]        = std::cos(angle);
      R[1][first]        = std::sin(angle);
      R[0][second]       = -std::sin(angle);
      R[1][second]       = std::cos(angle);
      R[2][axis_along_z] = 1.;
      return R;
    }

    PlaneStrainStiffness
    rotated_plane_strain_stiffness(const VoigtStiffness       &crystal,
                                   const dealii::Tensor<2, 3> &R)
    {
      // Only the components with indices in {x, y} plus zz-xx/yy/xy are needed.
      auto rotated = [&](const unsigned int i,
                         const unsigned int j,
                         const unsigned int k,
                         const unsigned int l) {
        double sum = 0;
        for (unsigned int a = 0; a < 3; ++a)
          for (unsigned int b = 0; b < 3; ++b)
            for (unsigned int c = 0; c < 3; ++c)
              for (unsigned int d = 0; d < 3; ++d)
                sum += R[i][a] * R[j][b] * R[k][c] * R[l][d] *
                       component(crystal, a, b, c, d);
        return sum;
      };
      const unsigned int pairs[3][2] = {{0, 0}, {1, 1}, {0, 1}};

      PlaneStrainStiffness D;
      for (unsigned int p = 0; p < 3; ++p)
        {
          for (unsigned int q = 0; q < 3; ++q)
            D.in_plane[p][q] =
              rotated(pairs[p][0], pairs[p][1], pairs[q][0], pairs[q][1]);
          D.zz_row[p] = rotated(2, 2, pairs[p][0], pairs[p][1]);
        }
      return D;
    }

    PlaneStrainEigenstress
    rotated_eigenstress(const VoigtStiffness        &crystal,
                        const dealii::Tensor<2, 3>  &R,
                        const std::array<double, 3> &crystal_eigenstrain)
    {
      // In the crystal frame a normal eigenstrain gives a normal stress
      // (C couples normal components only to normal ones); σ*' = R σ* Rᵀ.
      std::array<double, 3> sigma{};
      PlaneStrainEigenstress out;
      for (unsigned int a = 0; a < 3; ++a)
        {
          for (unsigned int b = 0; b < 3; ++b)
            sigma[a] += crystal[a][b] * crystal_eigenstrain[b];
          out.energy_density += 0.5 * sigma[a] * crystal_eigenstrain[a];
        }
      for (unsigned int a = 0; a < 3; ++a)
        {
          out.in_plane[0] += R[0][a] * R[0][a] * sigma[a];
          out.in_plane[1] += R[1][a] * R[1][a] * sigma[a];
          out.in_plane[2] += R[0][a] * R[1][a] * sigma[a];
          out.zz += R[2][a] * R[2][a] * sigma[a];
        }
      return out;
    }

    ThermalEigenstress
    rotated_thermal_eigenstress(const VoigtStiffness        &crystal,
                                const dealii::Tensor<2, 3>  &R,
                                const std::array<double, 3> &residual,
                                const std::array<double, 3> &alpha,
                                const double                 reference_temperature)
    {
      ThermalEigenstress out;
      out.residual   = rotated_eigenstress(crystal, R, residual);
      out.per_kelvin = rotated_eigenstress(crystal, R, alpha);
      std::array<double, 3> sum;
      for (unsigned int a = 0; a < 3; ++a)
        sum[a] = residual[a] + alpha[a];
      // ½ (ε + α):𝒞:(ε + α) = ψ(ε) + ε:𝒞:α + ψ(α).
      out.c1 = 2. * out.per_kelvin.energy_density;
      out.c0 = rotated_eigenstress(crystal, R, sum).energy_density -
               out.residual.energy_density - out.per_kelvin.energy_density;
      out.per_kelvin.energy_density = 0.;
      out.reference_temperature     = reference_temperature;
      out.expands = alpha[0] != 0. || alpha[1] != 0. || alpha[2] != 0.;
      return out;
    }

    std::array<double, 2>
    in_plane_wave_speeds(const PlaneStrainStiffness &D,
                         const double                rho,
                         const dealii::Tensor<1, 2> &n)
    {
      // Q_ik = C_ijkl n_j n_l with C_ijkl from the plane-strain block.
      auto C = [&](const unsigned int i,
                   const unsigned int j,
                   const unsigned int k,
                   const unsigned int l) {
        auto v = [](const unsigned int a, const unsigned int b) {
          return a == b ? a : 2u;
        };
        return D.in_plane[v(i, j)][v(k, l)];
      };
      double Q[2][2] = {{0, 0}, {0, 0}};
      for (unsigned int i = 0; i < 2; ++i)
        for (unsigned int k = 0; k < 2; ++k)
          for (unsigned int j = 0; j < 2; ++j)
            for (unsigned int l = 0; l < 2; ++l)
              Q[i][k] += C(i, j, k, l) * n[j] * n[l];
      const double m    = 0.5 * (Q[0][0] + Q[1][1]);
      const double h    = 0.5 * (Q[0][0] - Q[1][1]);
      const double dist = std::sqrt(h * h + Q[0][1] * Q[0][1]);
      return {
        {std::sqrt((m + dist) / rho), std::sqrt(std::max(m - dist, 0.) / rho)}};
    }

    double
    max_in_plane_wave_speed(const PlaneStrainStiffness &D, const double rho)
    {
      double c_max = 0;
      // 720 directions over a half circle (Q(n) = Q(−n)).
      for (unsigned int s = 0; s < 720; ++s)
        {
          const double angle = M_PI * s / 720.;
          c_max              = std::max(c_max,
                           in_plane_wave_speeds(D,
                                                rho,
                                                dealii::Tensor<1, 2>(
                                                  {std::cos(angle),
                                                                std::sin(angle)}))[0]);
        }
      return c_max;
    }
  } // namespace Materials
} // namespace GrainShear
