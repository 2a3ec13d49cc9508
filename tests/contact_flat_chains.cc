// Expected: two periodic chains (L = 10 um) pressed together, the top one
// (mass 1 per um of surface) moving at v = (3, -10) m/s onto the bottom one
// (mass 2 per um, at rest), touching at t^n, dt = 1 ns (predicted
// penetration 10 nm), frictionless, symmetric passes. After correction:
// no node of either chain penetrates the other (penetration left <= the
// tolerance, 1e-6 of the shortest segment), the total momentum change is
// zero to round-off (|sum m dv| <= 1e-13 of the impact momentum), every
// node's contact force is compressive or zero.
// (a) Aligned flat chains, nodes every 1 um: each top node sits on a bottom
// node at t^n (predicted 3 nm further, v_x dt: the kernel pushes along the
// gap's gradient at the step's start), so each pair is a plastic impact of
// masses 1 and 2: both get
// v_y = -10/3 = -3.333333 m/s; x velocities unchanged (3 and 0: the
// normals are exactly vertical, no tangential impulse).
// (b) Non-matching flat chains: top nodes every 0.625 um shifted by 0.1 um
// (mass 0.625 each), bottom every 1 um (mass 2): no penetration, and the
// mean normal velocity of the whole is the momentum over the mass, -100/30
// = -3.333333 m/s, to round-off. The nodes' normal velocities differ (each
// slave moves with the master points it sits on), so after the first pass
// the segments are tilted by at most dt |dv_y| / h = 1e-9 * 10 / 0.625e-6
// = 1.6e-2 rad and the second pass gives x impulses of at most that times
// the normal ones: |dv_x| <= 0.016 max |dv_y| (checked: <= 1 %).
// (c) Non-matching rough chains: both follow y = 0.2 sin(2 pi x / 5) um
// (top shifted up to touch at t^n), spacings as in (b): no penetration
// left, momentum conserved in x and y, forces compressive (normals not
// vertical, so x impulses appear; their sum is zero).
#include <grainshear/physics/contact.h>

#include <cmath>

#include "tests.h"

using namespace GrainShear::Physics;
using dealii::deallog;
using dealii::Tensor;

namespace
{
  using GrainShearTests::vec;

  void
  press(const std::string &name,
        const unsigned int n_top,
        const double       shift,
        const double       amplitude,
        const bool         aligned)
  {
    const double L = 10e-6, dt = 1e-9;
    auto         profile = [&](const double x) {
      return amplitude * std::sin(2. * M_PI * x / 5e-6);
    };
    std::vector<Tensor<1, 2>> x, v;
    std::vector<double>       m;
    ContactSurface            bottom, top;
    bottom.periodic = top.periodic = true;
    bottom.outward                 = ContactSurface::Outward::left;
    top.outward                    = ContactSurface::Outward::right;
    for (unsigned int i = 0; i < 10; ++i)
      {
        bottom.nodes.push_back(x.size());
        x.push_back(vec(i * 1e-6, profile(i * 1e-6)));
        v.push_back(vec(0., 0.));
        m.push_back(2.);
      }
    for (unsigned int i = 0; i < n_top; ++i)
      {
        const double xi = shift + i * L / n_top;
        top.nodes.push_back(x.size());
        x.push_back(vec(xi, profile(xi) - 10. * dt)); // predicted
        v.push_back(vec(3., -10.));
        m.push_back(L / n_top * 1e6);
      }
    ContactKernel kernel;
    ContactResult result;
    kernel.reinit(ContactParameters(), {top, bottom}, {{0, 1}}, L, result);
    kernel.correct({dealii::make_array_view(x),
                    dealii::make_array_view(v),
                    dealii::make_array_view(m),
                    dt},
                   result);

    std::vector<Tensor<1, 2>> v_new = v;
    for (unsigned int l = 0; l < result.node_ids.size(); ++l)
      v_new[result.node_ids[l]] += result.velocity_increment[l];
    const double impact      = 10. * 10.;   // |sum m v| of the top chain
    const double force_scale = impact / dt; // N/m
    Tensor<1, 2> momentum, total;
    double       mass        = 0.;
    bool         x_unchanged = true, compressive = true;
    for (unsigned int i = 0; i < x.size(); ++i)
      {
        momentum += m[i] * (v_new[i] - v[i]);
        total += m[i] * v_new[i];
        mass += m[i];
      }
    double dvy_max = 0.;
    for (unsigned int i = 0; i < x.size(); ++i)
      dvy_max = std::max(dvy_max, std::abs(v_new[i][1] - v[i][1]));
    for (unsigned int i = 0; i < x.size(); ++i)
      x_unchanged = x_unchanged && (aligned ? std::abs(v_new[i][0] - v[i][0]) <= 1e-9 :
                                              std::abs(v_new[i][0] - v[i][0]) <=
                                                0.01 * dvy_max);
    for (const auto &s : result.surfaces)
      for (const auto &node : s)
        compressive = compressive && node.normal_force >= -1e-9 * force_scale;
    deallog << name << ": penetration left within tolerance: "
            << (result.converged ? "yes" : "no") << ", momentum conserved: "
            << (momentum.norm() <= 1e-13 * impact ? "yes" : "no")
            << ", forces compressive: " << (compressive ? "yes" : "no")
            << std::endl;
    if (amplitude == 0.)
      {
        bool uniform = true;
        for (const auto &vi : v_new)
          // (to the Gauss-Seidel convergence of the kernel's iterations:
          // gaps to 1e-3 of the tolerance, velocities to about 1e-6 m/s)
          uniform = uniform && std::abs(vi[1] + 10. / 3.) <= 1e-9;
        deallog << name << ": mean v_y = " << total[1] / mass
                << " m/s (analytic -10/3), x velocities unchanged"
                << (aligned ? ": " : " to 1 % of the normal change: ")
                << (x_unchanged ? "yes" : "no");
        if (aligned)
          deallog << ", every node v_y = -10/3: " << (uniform ? "yes" : "no");
        deallog << std::endl;
      }
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(7);
  press("(a) aligned flat", 10, 3. * 1e-9, 0., true);
  press("(b) non-matching flat", 16, 0.1e-6, 0., false);
  press("(c) non-matching rough", 16, 0.1e-6, 0.2e-6, false);
  deallog << "OK" << std::endl;
}
