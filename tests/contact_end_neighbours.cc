// ContactSurface::after, a geometry-only end neighbour. Master: the open
// surface a = (0, 0), b = (1, 0) um (outward +y), whose body goes on beyond
// b to c = (0.5, -0.3) um: a sharp convex corner at b (the body is the
// 31 deg wedge between b->a and b->c, as a grain at a junction), unit
// masses, dt = 1 ns, slaves of mass 1 at rest.
// (a) Slave S = (0.9, -0.1) um projects on a-b at xi = 0.9, 0.1 um behind
//     its line, but in front of the line b-c (signed distance
//     +0.034 um / 0.583 = 0.0583 um): outside the body. Without the
//     neighbour the kernel cannot know and pushes it out (status slave):
//     the depth 100 nm splits with the master nodes, the slave moving by
//     100 nm / K, K = 1 + 0.1^2 + 0.9^2 = 1.82: 54.95 nm; with after = c
//     it is left alone: dv = 0, ds = 0, no status.
// (b) Slave T = (0.9, -0.02) um, behind both lines (-0.0583 um from b-c):
//     inside the wedge: a contact with either, moved by 20/1.82 = 10.99 nm.
// (c) Slave U = (0.7, -0.2) um, 0.2 um behind a-b (xi = 0.7) and 0.029 um
//     in front of b-c: left alone with the neighbour, as (a).
// (d) The end node next to a neighbour is never a slave: slave surface
//     P = (0.3, -0.01), Q = (0.6, -0.01) um (outward -y), both 10 nm
//     inside the master a-b (no c here), one pass (P first). Without a
//     neighbour both are pushed out: P by 10/K_P = 6.329 nm (K_P = 1 +
//     0.7^2 + 0.3^2 = 1.58), Q, whose segment P's push lowered by
//     (0.4 x 0.7 + 0.6 x 0.3) 6.329 = 2.911 nm, by 7.089/1.52 = 4.664 nm;
//     with slave.after = R = (0.9, -0.5) um only P is, Q stays.
// Momentum change zero in all cases.
#include <grainshear/physics/contact.h>

#include <cmath>

#include "one_segment_contact.h"
#include "tests.h"

using namespace GrainShear::Physics;
using dealii::deallog;
using dealii::Tensor;

namespace
{
  using GrainShearTests::vec;

  /// One correction of slave @p s against the master, with or without c.
  void
  run(const char *name, const Tensor<1, 2> &s, const bool neighbour)
  {
    const auto c = GrainShearTests::correct_one_slave(
      {vec(0., 0.), vec(1e-6, 0.), vec(0.5e-6, -0.3e-6), s},
      ContactSurface::Outward::left,
      neighbour);
    const auto &result = c.result;
    const Tensor<1, 2> moved = c.moved;
    deallog << name << (neighbour ? ", with the neighbour" : ", without")
            << ": status " << c.status
            << ", slave moved by (" << 1e9 * moved[0]
            << ", " << 1e9 * moved[1] << ") nm, momentum change 0: "
            << (result.momentum_change.norm() < 1e-30) << std::endl;
  }
  void
  run_slave_end(const bool neighbour)
  {
    std::vector<Tensor<1, 2>> x = {vec(0., 0.), vec(1e-6, 0.), vec(0.3e-6, -1e-8),
                                   vec(0.6e-6, -1e-8), vec(0.9e-6, -0.5e-6)};
    std::vector<Tensor<1, 2>> v(5);
    std::vector<double>       m(5, 1.);
    ContactSurface            master, slave;
    master.nodes   = {0, 1};
    master.outward = ContactSurface::Outward::left;
    slave.nodes    = {2, 3};
    slave.outward  = ContactSurface::Outward::right;
    if (neighbour)
      slave.after = 4;
    ContactParameters prm;
    prm.symmetric = false; // slaves of the slave surface only
    ContactKernel kernel;
    ContactResult result;
    kernel.reinit(prm, {master, slave}, {{1, 0}}, 0., result);
    kernel.correct({dealii::make_array_view(x),
                    dealii::make_array_view(v),
                    dealii::make_array_view(m),
                    1e-9},
                   result);
    deallog << "(d) slave end " << (neighbour ? "with" : "without")
            << " the neighbour: status P " << int(result.surfaces[1][0].status)
            << ", Q " << int(result.surfaces[1][1].status) << "; y moved by";
    for (const unsigned int id : {2u, 3u})
      {
        unsigned int l = 0;
        while (result.node_ids[l] != id)
          ++l;
        deallog << ' '
                << 1e9 * (1e-9 * result.velocity_increment[l][1] +
                          result.position_increment[l][1]);
      }
    deallog << " nm; momentum change 0: "
            << (result.momentum_change.norm() < 1e-30) << std::endl;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(4);
  run("(a) outside, off the corner", vec(0.9e-6, -0.1e-6), false);
  run("(a) outside, off the corner", vec(0.9e-6, -0.1e-6), true);
  run("(b) inside the wedge", vec(0.9e-6, -0.02e-6), false);
  run("(b) inside the wedge", vec(0.9e-6, -0.02e-6), true);
  run("(c) outside, further along", vec(0.7e-6, -0.2e-6), true);
  run_slave_end(false);
  run_slave_end(true);
}
