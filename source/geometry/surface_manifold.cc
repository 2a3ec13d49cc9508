#include <deal.II/base/exceptions.h>

#include <grainshear/geometry/surface_manifold.h>

#include <cmath>

namespace GrainShear
{
  namespace Geometry
  {
    using namespace dealii;

    namespace
    {
      double
      height(const std::shared_ptr<const SurfaceProfile> &p, const double x)
      {
        return p ? p->value(x) : 0.;
      }

      // dp/dx by central differences: the profiles are smooth or piecewise
      // linear on a scale far above 1e-9 of the period.
      double
      slope(const std::shared_ptr<const SurfaceProfile> &p, const double x)
      {
        if (!p)
          return 0.;
        const double d = 1e-9 * p->period();
        return (p->value(x + d) - p->value(x - d)) / (2. * d);
      }
    } // namespace

    SurfaceShiftManifold::SurfaceShiftManifold(
      const double                          y_lo,
      const double                          y_hi,
      std::shared_ptr<const SurfaceProfile> lower,
      std::shared_ptr<const SurfaceProfile> upper)
      : ChartManifold<2, 2, 2>()
      , y_lo(y_lo)
      , y_hi(y_hi)
      , half(0.5 * (y_hi - y_lo))
      , lower(std::move(lower))
      , upper(std::move(upper))
    {
      AssertThrow(y_hi > y_lo, ExcInternalError());
      // The largest |p| of a profile: sample it finely.
      for (const auto *p : {&this->lower, &this->upper})
        if (*p)
          for (const auto &point : (*p)->sample_uniform(4096))
            AssertThrow(std::abs(point[1]) < 0.5 * half,
                        ExcMessage("A surface profile's height (" +
                                   std::to_string(1e6 * point[1]) +
                                   " µm) is not small against the body "
                                   "thickness (" +
                                   std::to_string(2e6 * half) +
                                   " µm): the rough surface would fold the "
                                   "mesh. Use a thicker body or a smaller "
                                   "peak-to-valley height."));
    }

    std::unique_ptr<Manifold<2, 2>>
    SurfaceShiftManifold::clone() const
    {
      return std::make_unique<SurfaceShiftManifold>(y_lo, y_hi, lower, upper);
    }

    Point<2>
    SurfaceShiftManifold::push_forward(const Point<2> &X) const
    {
      const double w_lo = std::max(0., 1. - (X[1] - y_lo) / half);
      const double w_hi = std::max(0., 1. - (y_hi - X[1]) / half);
      return Point<2>(X[0],
                      X[1] + height(lower, X[0]) * w_lo +
                        height(upper, X[0]) * w_hi);
    }

    Point<2>
    SurfaceShiftManifold::pull_back(const Point<2> &x) const
    {
      // y(Y) is linear on each half and y(mid) = mid: invert the half the
      // point lies in.
      const double mid = y_lo + half;
      if (x[1] <= mid)
        {
          const double p = height(lower, x[0]);
          return Point<2>(x[0],
                          (x[1] - p * (1. + y_lo / half)) / (1. - p / half));
        }
      const double p = height(upper, x[0]);
      return Point<2>(x[0], (x[1] - p * (1. - y_hi / half)) / (1. + p / half));
    }

    DerivativeForm<1, 2, 2>
    SurfaceShiftManifold::push_forward_gradient(const Point<2> &X) const
    {
      const bool   in_lo = X[1] - y_lo < half;
      const double w_lo  = std::max(0., 1. - (X[1] - y_lo) / half);
      const double w_hi  = std::max(0., 1. - (y_hi - X[1]) / half);
      DerivativeForm<1, 2, 2> grad;
      grad[0][0] = 1.;
      grad[0][1] = 0.;
      grad[1][0] = slope(lower, X[0]) * w_lo + slope(upper, X[0]) * w_hi;
      grad[1][1] = 1. + (in_lo ? -height(lower, X[0]) / half :
                                 height(upper, X[0]) / half);
      return grad;
    }
  } // namespace Geometry
} // namespace GrainShear
