#ifndef grainshear_physics_facet_kinematics_h
#define grainshear_physics_facet_kinematics_h

#include <deal.II/base/tensor.h>

namespace GrainShear
{
  namespace Physics
  {
    using namespace dealii;

    /**
     * Current frame and jump at the two Lobatto points of a grain-boundary
     * facet (CohesiveForce, GrainBoundaryTies): the mid-surface frame
     * (n from side 0 to side 1, t = (−n_y, n_x)) and [[u]] = u(side 1) −
     * u(side 0) at each point.
     */
    struct FacetKinematics
    {
      Tensor<1, 2> n, t;
      Tensor<1, 2> jump[2];
      Tensor<1, 2> mid[2]; ///< ½ (u_0 + u_1) at the points
    };

    /**
     * From the facet's nodal displacements @p u (8: [s][a][c]), the shape
     * values @p N of its points (8: [e][s][a]) and its geometry @p geo
     * (X0 (2), X1 (2), reference normal (2), weight): the frame of the
     * current mid-surface x_mid(e) = X_e + ½ (u_0(e) + u_1(e)) through its
     * two points, oriented like the reference normal, and the jumps.
     * Objective: a rigid rotation is neither slip nor opening.
     */
    inline void
    facet_kinematics(const double *u, const double *N, const double *geo,
                     FacetKinematics &k)
    {
      Tensor<1, 2> us[2][2]; // [e][s]
      for (unsigned int e = 0; e < 2; ++e)
        for (unsigned int s = 0; s < 2; ++s)
          for (unsigned int c = 0; c < 2; ++c)
            us[e][s][c] = N[4 * e + 2 * s] * u[4 * s + c] +
                          N[4 * e + 2 * s + 1] * u[4 * s + 2 + c];
      Tensor<1, 2> x[2];
      for (unsigned int e = 0; e < 2; ++e)
        {
          k.mid[e]  = 0.5 * (us[e][0] + us[e][1]);
          k.jump[e] = us[e][1] - us[e][0];
          x[e][0]   = geo[2 * e] + k.mid[e][0];
          x[e][1]   = geo[2 * e + 1] + k.mid[e][1];
        }
      Tensor<1, 2> tangent = x[1] - x[0];
      const double length  = tangent.norm();
      Tensor<1, 2> T_ref;
      T_ref[0] = geo[2] - geo[0];
      T_ref[1] = geo[3] - geo[1];
      // A facet squeezed to (almost) a point keeps its reference frame.
      if (!(length > 1e-6 * T_ref.norm()))
        tangent = T_ref;
      tangent /= tangent.norm();
      // n = ±(t_y, −t_x), the sign of the reference normal.
      const double sign =
        (T_ref[1] * geo[4] - T_ref[0] * geo[5]) >= 0. ? 1. : -1.;
      k.n[0] = sign * tangent[1];
      k.n[1] = -sign * tangent[0];
      k.t[0] = -k.n[1];
      k.t[1] = k.n[0];
    }
  } // namespace Physics
} // namespace GrainShear

#endif
