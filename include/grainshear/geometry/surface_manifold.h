#ifndef grainshear_geometry_surface_manifold_h
#define grainshear_geometry_surface_manifold_h

#include <deal.II/grid/manifold.h>

#include <grainshear/geometry/roughness.h>

#include <memory>

namespace GrainShear
{
  namespace Geometry
  {
    /**
     * The map that puts the rough surfaces of one body on their profiles
     * (paper Sec. 2.4.1, Fig. 4), as a chart manifold so that refinement
     * places new surface nodes on the profile too (a moved coarse mesh alone
     * would give straight midpoints, and p4est rebuilds migrated cells from
     * the coarse mesh). The chart is the flat body [y_lo, y_hi] in the
     * reference stack coordinates (X, Y); the physical point is
     *   x = X,  y = Y + p_lo(X) w_lo(Y) + p_hi(X) w_hi(Y),
     *   w_lo = max(0, 1 − (Y − y_lo)/D),  w_hi = max(0, 1 − (y_hi − Y)/D),
     * D = (y_hi − y_lo)/2: each profile is carried fully by its surface and
     * fades linearly to nothing at mid-thickness, so the elements near the
     * surface move almost rigidly with it (their shape changes only through
     * the slope of the profile) and the far boundaries stay flat. The map is
     * invertible while |p| < D, which is checked.
     */
    class SurfaceShiftManifold : public dealii::ChartManifold<2, 2, 2>
    {
    public:
      /// @p lower, @p upper: the profiles of the bottom and top surfaces of
      /// the body (null: flat).
      SurfaceShiftManifold(const double                                 y_lo,
                           const double                                 y_hi,
                           std::shared_ptr<const SurfaceProfile> lower,
                           std::shared_ptr<const SurfaceProfile> upper);

      std::unique_ptr<dealii::Manifold<2, 2>>
      clone() const override;

      dealii::Point<2>
      pull_back(const dealii::Point<2> &space_point) const override;

      dealii::Point<2>
      push_forward(const dealii::Point<2> &chart_point) const override;

      dealii::DerivativeForm<1, 2, 2>
      push_forward_gradient(const dealii::Point<2> &chart_point) const override;

    private:
      double                                y_lo, y_hi, half;
      std::shared_ptr<const SurfaceProfile> lower, upper;
    };
  } // namespace Geometry
} // namespace GrainShear

#endif
