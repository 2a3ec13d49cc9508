// Expected: a flat periodic slave chain (10 nodes of mass 1, L = 10 um,
// nodes at x = i + 0.5 um) lands on a flat master chain (10 nodes of mass
// 2 at x = i um, at rest) with v = (v_t, -10) m/s, touching at t^n, dt =
// 1 ns. Every slave sits mid-segment (N = 1/2, 1/2) and every master node
// carries two half slaves, so all contacts are alike: step 2 gives the
// slave P = (p_t, p_n) with p_n = m_s * 10 = 10 N s/m, each master node
// responds with dv_m = -(P/2 + P/2) / (2 + 1/2 + 1/2) = -P/3 and each slave
// with dv_s = P / m_s + (dv_m + dv_m) / 2 = (2/3) P: the impulse on each
// slave is (2/3) P, on each master node -(2/3) P (momentum conserved), so
// the ratio of tangential to normal force is |p_t| / p_n, and v_y = -10 +
// (2/3) 10 = -10/3 for all.
// The kernel's Gauss-Seidel iterations converge to these values up to
// their stopping rule: velocities and force ratios are checked to 1e-7
// relative.
// mu is read from a "Physics/Contact" parameter string.
// (a) mu = 0, v_t = 50: p_t = 0: no tangential force, slave v_x = 50,
// master v_x = 0 (to 1e-12 m/s: round-off in the depths tilts the
// segments by ~1e-30 rad).
// (b) mu = 0.3, v_t = 50 (sliding): the stick impulse -m_s v_t = -50
// exceeds mu p_n = 3, so p_t = -3: |tangential| / normal force = mu = 0.3
// on every slave, slave v_x = 50 - (2/3) 3 = 48, master v_x = 3/3 = 1,
// status slipping.
// (c) mu = 0.3, v_t = 2 (stick): -m_s v_t = -2, |2| <= 3, so p_t = -2:
// ratio 0.2 < mu, the relative tangential velocity after is zero: slave
// and master v_x = 2 - (2/3) 2 = 2/3 = 0.6666667, status not slipping.
#include <deal.II/base/parameter_handler.h>

#include <grainshear/physics/contact.h>

#include <cmath>

#include "tests.h"

using namespace GrainShear::Physics;
using dealii::deallog;
using dealii::Tensor;

namespace
{
  using GrainShearTests::vec;

  bool
  close(const double a, const double b)
  {
    return std::abs(a - b) <= 1e-7 * std::max(1., std::abs(b));
  }

  /// The contact parameters with mu as read from a parameter file.
  ContactParameters
  parameters(const double mu)
  {
    ContactParameters        prm;
    dealii::ParameterHandler handler;
    prm.declare(handler);
    handler.parse_input_from_string("subsection Physics\n"
                                    "  subsection Contact\n"
                                    "    set Friction coefficient = " +
                                    std::to_string(mu) +
                                    "\n"
                                    "  end\n"
                                    "end\n");
    return prm;
  }

  void
  slide(const std::string &name, const double mu, const double v_t)
  {
    const double              L = 10e-6, dt = 1e-9;
    std::vector<Tensor<1, 2>> x, v;
    std::vector<double>       m;
    ContactSurface            master, slave;
    master.periodic = slave.periodic = true;
    master.outward                   = ContactSurface::Outward::left;
    slave.outward                    = ContactSurface::Outward::right;
    for (unsigned int i = 0; i < 10; ++i)
      {
        master.nodes.push_back(x.size());
        x.push_back(vec(i * 1e-6, 0.));
        v.push_back(vec(0., 0.));
        m.push_back(2.);
      }
    for (unsigned int i = 0; i < 10; ++i)
      {
        slave.nodes.push_back(x.size());
        x.push_back(vec((i + 0.5) * 1e-6, -10. * dt)); // predicted
        v.push_back(vec(v_t, -10.));
        m.push_back(1.);
      }
    const ContactParameters prm = parameters(mu);
    ContactKernel           kernel;
    ContactResult           result;
    kernel.reinit(prm, {slave, master}, {{0, 1}}, L, result);
    kernel.correct({dealii::make_array_view(x),
                    dealii::make_array_view(v),
                    dealii::make_array_view(m),
                    dt},
                   result);
    std::vector<Tensor<1, 2>> v_new = v;
    for (unsigned int l = 0; l < result.node_ids.size(); ++l)
      v_new[result.node_ids[l]] += result.velocity_increment[l];

    double ratio_min = 1e300, ratio_max = -1e300;
    bool   slipping = true, sticking = true;
    for (const auto &node : result.surfaces[0])
      {
        const double r = std::abs(node.tangential_force) / node.normal_force;
        ratio_min      = std::min(ratio_min, r);
        ratio_max      = std::max(ratio_max, r);
        slipping       = slipping && (node.status & ContactStatus::slipping);
        sticking       = sticking && !(node.status & ContactStatus::slipping);
      }
    bool uniform = true;
    for (unsigned int i = 0; i < 20; ++i)
      uniform = uniform && close(v_new[i][0], v_new[i < 10 ? 0 : 10][0]) &&
                close(v_new[i][1], -10. / 3.);
    Tensor<1, 2> momentum;
    for (unsigned int i = 0; i < 20; ++i)
      momentum += m[i] * (v_new[i] - v[i]);

    // Values below 1e-12 are round-off of zero and printed as 0.
    auto zero = [](const double a) { return std::abs(a) < 1e-12 ? 0. : a; };
    deallog << name << ": |tangential| / normal force on the slaves = "
            << (close(ratio_min, ratio_max) ? zero(ratio_max) : -1.)
            << ", slave v_x = " << v_new[10][0]
            << " m/s, master v_x = " << zero(v_new[0][0])
            << " m/s, all v_y = -10/3 and alike: " << (uniform ? "yes" : "no")
            << std::endl;
    deallog << name << ": slipping: "
            << (slipping ? "all" : (sticking ? "none" : "some"))
            << ", momentum conserved: "
            << (momentum.norm() <= 1e-13 * 100. ? "yes" : "no") << std::endl;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(7);
  slide("(a) mu = 0, v_t = 50", 0., 50.);
  slide("(b) mu = 0.3, v_t = 50", 0.3, 50.);
  slide("(c) mu = 0.3, v_t = 2", 0.3, 2.);
  deallog << "OK" << std::endl;
}
