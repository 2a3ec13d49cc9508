#ifndef grainshear_materials_hencky_strain_h
#define grainshear_materials_hencky_strain_h

#include <deal.II/base/tensor.h>

#include <grainshear/materials/lanes.h>

#include <cmath>

namespace GrainShear
{
  namespace Materials
  {
    /**
     * Hencky (logarithmic) strain H = ½ ln C of the in-plane right
     * Cauchy-Green tensor C = FᵀF (plane strain: C_zz = 1, so H_zz = 0).
     *
     * For a symmetric 2x2 matrix with eigenvalues m ± d, Sylvester's formula
     * gives ln C = ½ ln(det C) I + g (C − m I) with
     * g = (ln λ1 − ln λ2)/(λ1 − λ2) = atanh(d/m)/d, which needs one sqrt, one
     * log and one atanh and no eigenvectors. For d/m → 0 the series
     * g = (1 + x²/3 + x⁴/5)/m, x = d/m, avoids the 0/0.
     */
    inline dealii::Tensor<2, 2>
    hencky_strain(const dealii::Tensor<2, 2> &C)
    {
      const double m   = 0.5 * (C[0][0] + C[1][1]);
      const double h   = 0.5 * (C[0][0] - C[1][1]);
      const double b   = 0.5 * (C[0][1] + C[1][0]);
      const double d   = std::sqrt(h * h + b * b);
      const double det = C[0][0] * C[1][1] - b * b;
      const double x   = d / m;
      const double x2  = x * x;
      const double g =
        (x > 1e-3) ? std::atanh(x) / d : (1. + x2 * (1. / 3. + x2 * 0.2)) / m;
      const double trace_part = 0.25 * std::log(det); // ½ · ½ ln det C
      dealii::Tensor<2, 2> H;
      H[0][0] = trace_part + 0.5 * g * h;
      H[1][1] = trace_part - 0.5 * g * h;
      H[0][1] = H[1][0] = 0.5 * g * b;
      return H;
    }

    /**
     * hencky_strain() on lanes, for C = [[C00, C01], [C01, C11]]: the same
     * formula, with Lanes::log and Lanes::sqrt. g m = atanh(x)/x is its
     * Taylor series Σ_(k ≤ 8) x^(2k)/(2k + 1) for x ≤ 1/8 (truncation below
     * 3e-18 relative; hencky_strain() uses a shorter one up to x = 1e-3 and
     * std::atanh beyond, which agree with it to an ulp), and std::atanh for
     * the lanes beyond 1/8 (principal stretches differing by more than
     * ~13 %, rare). Writes H00, H11, H01 and returns C's determinant.
     */
    DEAL_II_ALWAYS_INLINE inline Lanes::Double
    hencky_strain(const Lanes::Double &C00,
                  const Lanes::Double &C11,
                  const Lanes::Double &C01,
                  Lanes::Double       &H00,
                  Lanes::Double       &H11,
                  Lanes::Double       &H01)
    {
      const Lanes::Double m   = 0.5 * (C00 + C11);
      const Lanes::Double h   = 0.5 * (C00 - C11);
      const Lanes::Double d   = Lanes::sqrt(h * h + C01 * C01);
      const Lanes::Double det = C00 * C11 - C01 * C01;
      const Lanes::Double x   = d / m;
      // Σ_(k ≤ 8) y^k/(2k + 1), y = x², in Estrin's form.
      const Lanes::Double y  = x * x;
      const Lanes::Double y2 = y * y;
      const Lanes::Double y4 = y2 * y2;
      Lanes::Double       g =
        ((1. + y * (1. / 3.)) + y2 * (1. / 5. + y * (1. / 7.)) +
         y4 * ((1. / 9. + y * (1. / 11.)) + y2 * (1. / 13. + y * (1. / 15.)) +
               y4 * (1. / 17.))) /
        m;
      const Lanes::Mask large = x > Lanes::Double(0.125);
      if (Lanes::any(large))
        for (unsigned int l = 0; l < Lanes::width; ++l)
          if (Lanes::lane(large, l))
            g.v[l] = std::atanh(x[l]) / d[l];
      const Lanes::Double trace_part = 0.25 * Lanes::log(det);
      const Lanes::Double gh         = 0.5 * g * h;
      H00                            = trace_part + gh;
      H11                            = trace_part - gh;
      H01                            = 0.5 * g * C01;
      return det;
    }

    /// C = FᵀF for the in-plane block of F.
    inline dealii::Tensor<2, 2>
    right_cauchy_green(const dealii::Tensor<2, 2> &F)
    {
      dealii::Tensor<2, 2> C;
      C[0][0] = F[0][0] * F[0][0] + F[1][0] * F[1][0];
      C[1][1] = F[0][1] * F[0][1] + F[1][1] * F[1][1];
      C[0][1] = C[1][0] = F[0][0] * F[0][1] + F[1][0] * F[1][1];
      return C;
    }
  } // namespace Materials
} // namespace GrainShear

#endif
