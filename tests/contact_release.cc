// Expected: no adhesion. Master: a flat segment, nodes a (x = 0) and b
// (x = 1 um) of mass 1 on y = 0, outward +y; dt = 1 ns.
// (a) A slave node (mass 1) that touched the master at t^n and separates
// at v = (5, 10) m/s is predicted 10 nm above it: no force, no status,
// dv = 0 exactly, also with Coulomb mu = 0.5 (no tangential force without a
// normal one).
// (b) A slave 2 nm inside the master at t^n but separating at 10 m/s is
// predicted 8 nm above: no force.
// (c) Two slaves on the segment: A (mass 10, at xi = 0.1, predicted 0.1 um
// deep, v_y = -100 m/s) and B (mass 1e-3, at xi = 0.9, 1e-4 um deep,
// v_y = -0.1 m/s). A alone closes its gap with the impulse lambda = (delta /
// dt) / K, K = 1/10 + 0.9^2 + 0.1^2 = 0.92, lambda = 100 / 0.92 =
// 108.6957 N s/m: v_A = -100 + lambda / 10 = -89.13043, v_a = -0.9 lambda =
// -97.82609, v_b = -0.1 lambda = -10.86957 m/s. The segment under B then
// moved down by dt (0.1 * 97.83 + 0.9 * 10.87) = 19.6 nm, far more than B's
// 0.1 nm: B's gap is open when its turn comes, so it gets nothing (no
// adhesion): B keeps v_B = -0.1 m/s, no force, no status, above the moved
// segment; A lies on it; the momentum change 10 * 10.86957 - 97.82609 -
// 10.86957 = 0.
#include <grainshear/physics/contact.h>

#include <cmath>

#include "tests.h"

using namespace GrainShear::Physics;
using dealii::deallog;
using dealii::Tensor;

namespace
{
  using GrainShearTests::vec;

  const double dt = 1e-9;

  struct Run
  {
    std::vector<Tensor<1, 2>> x, v;
    std::vector<double>       m;
    ContactResult             result;

    Run(const std::vector<Tensor<1, 2>> &slave_x,
        const std::vector<Tensor<1, 2>> &slave_v,
        const std::vector<double>       &slave_m,
        const double                     mu)
    {
      x = {vec(0., 0.), vec(1e-6, 0.)};
      v = {vec(0., 0.), vec(0., 0.)};
      m = {1., 1.};
      ContactSurface master, slave;
      master.nodes   = {0, 1};
      master.outward = ContactSurface::Outward::left;
      slave.outward  = ContactSurface::Outward::right;
      for (unsigned int i = 0; i < slave_x.size(); ++i)
        {
          slave.nodes.push_back(x.size());
          x.push_back(slave_x[i]);
          v.push_back(slave_v[i]);
          m.push_back(slave_m[i]);
        }
      ContactParameters prm;
      prm.friction_coefficient = mu;
      ContactKernel kernel;
      kernel.reinit(prm, {slave, master}, {{0, 1}}, 0., result);
      kernel.correct({dealii::make_array_view(x),
                      dealii::make_array_view(v),
                      dealii::make_array_view(m),
                      dt},
                     result);
    }

    bool
    untouched() const
    {
      bool none = true;
      for (const auto &dv : result.velocity_increment)
        none = none && dv.norm() == 0.;
      for (const auto &s : result.surfaces)
        for (const auto &node : s)
          none = none && node.status == ContactStatus::no_contact &&
                 node.force.norm() == 0.;
      return none;
    }
  };
} // namespace

int
main()
{
  GrainShearTests::initlog(7);
  for (const double mu : {0., 0.5})
    {
      Run a({vec(0.5e-6, 10. * dt)}, {vec(5., 10.)}, {1.}, mu);
      deallog << "(a) separating after touching, mu = " << mu
              << ": no force, no status: " << (a.untouched() ? "yes" : "no")
              << std::endl;
    }
  Run b({vec(0.5e-6, -2e-9 + 10. * dt)}, {vec(0., 10.)}, {1.}, 0.);
  deallog << "(b) inside at t^n, separating faster: no force: "
          << (b.untouched() ? "yes" : "no") << std::endl;

  Run c({vec(0.1e-6, -0.1e-6), vec(0.9e-6, -1e-10)},
        {vec(0., -100.), vec(0., -0.1)},
        {10., 1e-3},
        0.);
  // Local numbering follows the node ids: a, b, A, B.
  std::vector<double> vy(4);
  Tensor<1, 2>        momentum;
  for (unsigned int l = 0; l < 4; ++l)
    {
      vy[l] = c.v[l][1] + c.result.velocity_increment[l][1];
      momentum += c.m[l] * c.result.velocity_increment[l];
    }
  deallog << "(c) v_A = " << vy[2] << ", v_a = " << vy[0] << ", v_b = " << vy[1]
          << ", v_B = " << vy[3] << " m/s" << std::endl;
  const auto &A = c.result.surfaces[0][0], &B = c.result.surfaces[0][1];
  deallog << "(c) A: slave, on the segment: "
          << (A.status == ContactStatus::slave && std::abs(A.gap) <= 1e-18 ?
                "yes" :
                "no")
          << "; B released: no force, no status, above the segment: "
          << (B.status == ContactStatus::no_contact && B.force.norm() == 0. &&
                  c.result.velocity_increment[3].norm() == 0. && B.gap > 0. ?
                "yes" :
                "no")
          << "; momentum conserved: "
          << (momentum.norm() <= 1e-13 * 1000. ? "yes" : "no") << std::endl;
  deallog << "OK" << std::endl;
}
