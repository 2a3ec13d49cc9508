#include <deal.II/base/exceptions.h>

#include <grainshear/output/history_comparison.h>

#include <algorithm>
#include <cmath>

namespace GrainShear
{
  namespace Output
  {
    std::vector<double>
    at_time_resolution(const std::vector<double> &time,
                       const std::vector<double> &value,
                       const double               resolution)
    {
      AssertThrow(time.size() == value.size(),
                  dealii::ExcMessage(
                    "at_time_resolution: " + std::to_string(time.size()) +
                    " times but " + std::to_string(value.size()) + " values."));
      const std::size_t n = time.size();
      if (!(resolution > 0.) || n < 2)
        return value;

      // The integral of the piecewise-linear interpolant from time[0] to t.
      std::vector<double> cumulative(n, 0.);
      for (std::size_t k = 1; k < n; ++k)
        cumulative[k] = cumulative[k - 1] + 0.5 * (time[k] - time[k - 1]) *
                                              (value[k] + value[k - 1]);
      const auto integral_to = [&](const double t) {
        const std::size_t k =
          std::upper_bound(time.begin(), time.end(), t) - time.begin();
        if (k == 0)
          return 0.;
        if (k == n)
          return cumulative[n - 1];
        const double s  = (t - time[k - 1]) / (time[k] - time[k - 1]);
        const double vt = value[k - 1] + s * (value[k] - value[k - 1]);
        return cumulative[k - 1] +
               0.5 * (t - time[k - 1]) * (value[k - 1] + vt);
      };

      std::vector<double> averaged(n);
      for (std::size_t i = 0; i < n; ++i)
        {
          const double a = std::max(time.front(), time[i] - 0.5 * resolution);
          const double b = std::min(time.back(), time[i] + 0.5 * resolution);
          averaged[i] =
            (b > a) ? (integral_to(b) - integral_to(a)) / (b - a) : value[i];
        }
      return averaged;
    }

    double
    relative_l1_distance(const std::vector<double> &a,
                         const std::vector<double> &reference)
    {
      const std::size_t n   = std::min(a.size(), reference.size());
      double            num = 0, den = 0;
      for (std::size_t i = 0; i < n; ++i)
        {
          num += std::abs(a[i] - reference[i]);
          den += std::abs(reference[i]);
        }
      return den > 0. ? num / den : 0.;
    }
  } // namespace Output
} // namespace GrainShear
