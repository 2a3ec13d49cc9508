// Expected: for every request (R_t, lambda, R_a, RMS) and width L below, the
// generated profile measured back (Eqs. 12-13, R_t = max - min, lambda = L/n
// by ISO 4287 RSm) is within 10 % of the request on all four measures, both
// on a fine sampling (8192 points) and on mesh-like nodes every 0.5 um (the
// paper's converged element size is below 1 um, Sec. 3), and
// check_measures() accepts the nodes. The reference is the request itself
// and the 10 % tolerance of Geometry/Roughness (doc/roughness.md). The number of peaks is derived, not
// measured: n = the integer nearest L/lambda that gives L/n within 10 % of
// lambda (60/15 = 4, 60/20 = 3, 60/10 = 6, 60/30 = 2, 100/15 = 6.67 -> 7
// with L/7 = 14.29 um, -4.8 %; 50/10 = 5; 40/5 = 8; 100/25 = 4; 60/12 = 5),
// and the measured count must equal it. Requests: the paper's mesh B
// (1.2, 15, 0.20, 0.24 um) and the Fig. 7 spacings 10, 20, 30 um on 60 um,
// mesh B on the 100 um full-scale width, a sinusoid-like one (R_a = 2A/pi,
// RMS = A/sqrt 2 for A = 0.5), a peaked one, a square-ish one, a fine one
// and a coarse one.
#include <grainshear/geometry/roughness.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "tests.h"

using namespace GrainShear::Geometry;
using dealii::deallog;

namespace
{
  struct Request
  {
    double       L, rt, lambda, ra, rms;
    unsigned int seed, n_expected;
  };

  bool
  within(const std::array<double, 4> &e)
  {
    for (const double x : e)
      if (!(std::abs(x) <= 0.1))
        return false;
    return true;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(4);
  const Request requests[] = {{60, 1.2, 15, 0.20, 0.24, 1, 4},
                              {60, 1.2, 15, 0.20, 0.24, 2, 4},
                              {60, 1.2, 20, 0.20, 0.24, 1, 3},
                              {60, 1.2, 10, 0.20, 0.24, 1, 6},
                              {60, 1.2, 30, 0.20, 0.24, 1, 2},
                              {100, 1.2, 15, 0.20, 0.24, 1, 7},
                              {50, 1.2, 10, 0.20, 0.24, 1, 5},
                              {60, 1.0, 20, 0.3183, 0.3536, 1, 3},
                              {60, 1.0, 10, 0.15, 0.20, 3, 6},
                              {60, 1.0, 12, 0.40, 0.43, 4, 5},
                              {40, 0.5, 5, 0.08, 0.10, 5, 8},
                              {100, 2.0, 25, 0.30, 0.40, 6, 4}};
  for (const auto &r : requests)
    {
      RoughnessParameters p;
      p.model                = "generated";
      p.peak_to_valley_um    = r.rt;
      p.peak_spacing_um      = r.lambda;
      p.ra_um                = r.ra;
      p.rms_um               = r.rms;
      p.seed                 = r.seed;
      p.subsection           = "Geometry/Roughness/Test";
      const double   L       = 1e-6 * r.L;
      SurfaceProfile profile = generate_profile(p, L);

      const auto fine = measure_profile(profile.sample_uniform(8192), L);
      const auto nodes =
        measure_profile(profile.sample_uniform(
                          static_cast<unsigned int>(std::round(r.L / 0.5))),
                        L);
      bool accepted = true;
      try
        {
          check_measures(nodes, p, "mesh-like nodes");
        }
      catch (const std::exception &)
        {
          accepted = false;
        }
      deallog << "L = " << r.L << " um, request R_t " << r.rt << ", lambda "
              << r.lambda << ", R_a " << r.ra << ", RMS " << r.rms
              << " um, seed " << r.seed << ": n = " << fine.n_peaks
              << " (expected " << r.n_expected << "), within 10 %: fine "
              << (within(relative_errors(fine, p)) ? "yes" : "no")
              << ", nodes every 0.5 um " << (accepted ? "yes" : "no")
              << std::endl;
      // The figures themselves go to the screen, not into the compared log.
      const auto e = relative_errors(fine, p), eh = relative_errors(nodes, p);
      std::cout << std::fixed << std::setprecision(2) << "L = " << r.L
                << " request " << r.rt << '/' << r.lambda << '/' << r.ra << '/'
                << r.rms << " seed " << r.seed << ": " << to_string(fine)
                << "; errors % (R_t, lambda, R_a, RMS): fine " << 100 * e[0]
                << ' ' << 100 * e[1] << ' ' << 100 * e[2] << ' ' << 100 * e[3]
                << ", h = 0.5 um " << 100 * eh[0] << ' ' << 100 * eh[1] << ' '
                << 100 * eh[2] << ' ' << 100 * eh[3]
                << "; s = " << profile.shape().shape
                << ", m_b = " << profile.shape().bump << std::endl;
    }
  deallog << "OK" << std::endl;
}
