#ifndef grainshear_physics_f_bar_h
#define grainshear_physics_f_bar_h

#include <deal.II/base/tensor.h>

#include <cmath>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * The F-bar kinematics of a Q1 cell in plane strain (de Souza Neto,
     * Perić, Dutko & Owen 1996), one cell at a time (doc/model.md,
     * "Locking-free steel: F-bar", derives every formula).
     *
     * The law at Gauss point q sees F̄_q = α_q F_q, α_q = (J_0/J_q)^(1/2),
     * J_q = det F_q, J_0 = det F_0 and F_0 the deformation gradient at the
     * cell centre: the isochoric part of F_q with the volume change of the
     * centre (det F̄_q = J_0; F_zz = 1 stays). For a Q1 cell J_0 is also the
     * cell's deformed-to-reference area ratio, Σ_q J_q JxW_q / Σ_q JxW_q.
     *
     * The nodal force is the exact derivative of Π = Σ_q W(F̄_q) JxW_q:
     *   ∂Π/∂u_a = Σ_q JxW_q P_q ∇N_a(X_q) + T_0 ∇N_a(X_0),
     *   P_q = α_q (P̄_q − s_q F̄_q⁻ᵀ),  s_q = ½ P̄_q : F̄_q,
     *   T_0 = (Σ_q JxW_q s_q) F_0⁻ᵀ,
     * with P̄_q the law's first Piola stress at F̄_q. The centre term T_0 is
     * what couples the points of a cell.
     *
     * Templates on the number type so that a batch of cells in
     * structure-of-arrays layout (one lane per cell) can run the same code.
     */
    namespace FBar
    {
      using dealii::Tensor;

      /// det of a 2x2 tensor.
      template <typename Number>
      inline Number
      determinant_2x2(const Tensor<2, 2, Number> &A)
      {
        return A[0][0] * A[1][1] - A[0][1] * A[1][0];
      }

      /**
       * Replace the n_q deformation gradients @p F of one cell by
       * F̄_q = α_q F_q, given the centre gradient @p F0; write α_q into
       * @p alpha. Where J_q or J_0 is not positive α_q is NaN, and so is
       * F̄_q: the law reports the point as failed, as it would for F_q.
       */
      template <unsigned int n_q, typename Number>
      inline void
      modify_deformation_gradients(const Tensor<2, 2, Number> &F0,
                                   Tensor<2, 2, Number>       *F,
                                   Number                     *alpha)
      {
        using std::sqrt;
        const Number J0 = determinant_2x2(F0);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            alpha[q] = sqrt(J0 / determinant_2x2(F[q]));
            F[q] *= alpha[q];
          }
      }

      /**
       * Turn the law's stresses @p P (P̄_q at F̄_q, in place) into the
       * effective stresses P_q = α_q (P̄_q − s_q F̄_q⁻ᵀ) that the full
       * scatter Σ_q JxW_q P_q ∇N_a(X_q) uses, and return the centre stress
       * T_0 = (Σ_q JxW_q s_q) F_0⁻ᵀ, to be scattered as T_0 ∇N_a(X_0).
       * @p F_bar are the F̄_q the law saw, @p JxW the weights.
       */
      template <unsigned int n_q, typename Number>
      inline Tensor<2, 2, Number>
      effective_stresses(const Tensor<2, 2, Number> &F0,
                         const Tensor<2, 2, Number> *F_bar,
                         const Number               *alpha,
                         const Number               *JxW,
                         Tensor<2, 2, Number>       *P)
      {
        // det F̄_q = α_q² J_q = J_0: one reciprocal per cell.
        const Number inv_J0     = Number(1.) / determinant_2x2(F0);
        Number       weighted_s = Number(0.);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            const Tensor<2, 2, Number> &Fb = F_bar[q];
            const Number                s =
              0.5 * (P[q][0][0] * Fb[0][0] + P[q][0][1] * Fb[0][1] +
                     P[q][1][0] * Fb[1][0] + P[q][1][1] * Fb[1][1]);
            // s F̄⁻ᵀ = s cof(F̄) / det F̄
            const Number c = s * inv_J0;
            P[q][0][0]     = alpha[q] * (P[q][0][0] - c * Fb[1][1]);
            P[q][0][1]     = alpha[q] * (P[q][0][1] + c * Fb[1][0]);
            P[q][1][0]     = alpha[q] * (P[q][1][0] + c * Fb[0][1]);
            P[q][1][1]     = alpha[q] * (P[q][1][1] - c * Fb[0][0]);
            weighted_s += JxW[q] * s;
          }
        const Number         c0 = weighted_s * inv_J0;
        Tensor<2, 2, Number> T0;
        T0[0][0] = c0 * F0[1][1];
        T0[0][1] = -c0 * F0[1][0];
        T0[1][0] = -c0 * F0[0][1];
        T0[1][1] = c0 * F0[0][0];
        return T0;
      }
    } // namespace FBar
  }   // namespace Physics
} // namespace GrainShear

#endif
