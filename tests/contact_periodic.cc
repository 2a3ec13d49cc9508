// Expected: periodic contact (Fig. 4a) with the minimum-image convention.
// A flat periodic master chain, nodes at x = 0, 1, ..., 9 um (mass 1), L =
// 10 um, so its last segment joins node 9 to node 0 across x = L = 0. A
// slave node (mass 1) penetrating by delta = v dt = 10 nm (v = 10 m/s,
// dt = 1 ns) at xi along a segment gets the impulse lambda along the gap's
// gradient that closes the gap: lambda = (delta / dt) / K with K = 1/m_s +
// N_a^2/m_a + N_b^2/m_b = 1 + 1/16 + 9/16 = 13/8, lambda = 80/13; the
// segment nodes get dv = -N lambda / m: for N = 1/4, -20/13 = -1.538462
// m/s, for N = 3/4, -60/13 = -4.615385 m/s.
// (a) Slave at x = L - 0.25 um: the seam segment, xi = 3/4: nodes 9 (N =
// 1/4, dv = -1.538462) and 0 (N = 3/4, dv = -4.615385). (b) The same after the
// slave slid two more widths (x = 3L - 0.25 um) and (c) with the whole
// master chain slid by -2L: the same nodes and values. (d) Slave at x =
// 0.25 um: segment (0, 1), nodes 0 (N = 3/4) and 1 (N = 1/4). (e) Large
// sliding: the slave at 160 positions x = 0.125 + 0.25 j um spanning four
// widths, one kernel for all, finds each time the segment under it, nodes
// floor(x) and floor(x) + 1 modulo 10, and ends on the surface (|gap| <=
// 1e-12 um). (f) A slave predicted 50 nm above the seam segment: no
// contact, no force, no spurious impact at x = 0 / L.
#include <grainshear/physics/contact.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace GrainShear::Physics;
using dealii::deallog;
using dealii::Tensor;

namespace
{
  using GrainShearTests::vec;

  struct Setup
  {
    std::vector<Tensor<1, 2>> x, v;
    std::vector<double>       m;
    ContactKernel             kernel;
    ContactResult             result;

    explicit Setup(const double shift)
    {
      ContactSurface master, slave;
      master.periodic = true;
      master.outward  = ContactSurface::Outward::left;
      for (unsigned int i = 0; i < 10; ++i)
        {
          master.nodes.push_back(i);
          x.push_back(vec(i * 1e-6 + shift, 0.));
          v.push_back(vec(0., 0.));
          m.push_back(1.);
        }
      slave.nodes = {10};
      x.push_back(vec(0., 0.));
      v.push_back(vec(0., -10.));
      m.push_back(1.);
      kernel.reinit(
        ContactParameters(), {slave, master}, {{0, 1}}, 10e-6, result);
    }

    /// Slave predicted at (x_s, y_s); returns "nodes i (dv), j (dv)".
    std::string
    drop(const double x_s, const double y_s)
    {
      x[10] = vec(x_s, y_s);
      kernel.correct({dealii::make_array_view(x),
                      dealii::make_array_view(v),
                      dealii::make_array_view(m),
                      1e-9},
                     result);
      std::ostringstream out;
      out << std::setprecision(7);
      bool first = true;
      for (unsigned int k = 0; k < 10; ++k)
        if (result.surfaces[1][k].status & ContactStatus::master)
          {
            out << (first ? "" : ", ") << k << " (dv_y "
                << result.velocity_increment[k][1] << ")";
            first = false;
          }
      return first ? std::string("none") : out.str();
    }
  };
} // namespace

int
main()
{
  GrainShearTests::initlog(7);
  const double L = 10e-6, delta = 10e-9;
  {
    Setup s(0.);
    deallog << "(a) x = L - 0.25 um: master nodes "
            << s.drop(L - 0.25e-6, -delta) << std::endl;
    deallog << "(b) x = 3L - 0.25 um: master nodes "
            << s.drop(3 * L - 0.25e-6, -delta) << std::endl;
    deallog << "(d) x = 0.25 um: master nodes " << s.drop(0.25e-6, -delta)
            << std::endl;
    bool all = true;
    for (unsigned int j = 0; j < 160; ++j)
      {
        const double       xs = (0.125 + 0.25 * j) * 1e-6;
        const unsigned int a = static_cast<unsigned int>(0.125 + 0.25 * j) % 10;
        s.drop(xs, -delta);
        for (unsigned int k = 0; k < 10; ++k)
          {
            const bool expected = (k == a || k == (a + 1) % 10);
            all                 = all && (bool(s.result.surfaces[1][k].status &
                               ContactStatus::master) == expected);
          }
        all = all && std::abs(s.result.surfaces[0][0].gap) <= 1e-18;
      }
    deallog << "(e) 160 positions over four widths: each found the segment "
               "under it and ends on it: "
            << (all ? "yes" : "no") << std::endl;
    deallog << "(f) predicted 50 nm above the seam: master nodes "
            << s.drop(L - 0.1e-6, 50e-9) << ", slave force zero: "
            << (s.result.surfaces[0][0].force.norm() == 0. &&
                    s.result.surfaces[0][0].status ==
                      ContactStatus::no_contact ?
                  "yes" :
                  "no")
            << std::endl;
  }
  {
    Setup s(-2 * L);
    deallog << "(c) master slid by -2L, x = L - 0.25 um: master nodes "
            << s.drop(L - 0.25e-6, -delta) << std::endl;
  }
  deallog << "OK" << std::endl;
}
