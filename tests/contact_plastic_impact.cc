// Expected: a slave node of mass m1 that touches a flat master chain at t^n
// and moves into it with normal speed v1 = 100 m/s (predicted penetration
// v1 dt, dt = 1 ns) is stopped on the surface, and the result is the
// plastic impact of m1 with the master nodes that carry it at the point it
// touches at t^n (the kernel pushes along the gap's gradient at the step's
// start; in (a) the slave also slides 20 m/s x 1 ns = 0.02 um in the step,
// so it is placed 0.02 um past the mid-point), of total mass m2: common normal
// velocity -m1 v1/(m1 + m2), contact force on the slave m1 m2 v1/((m1 +
// m2) dt), momentum conserved to round-off.
// (a) Over the middle of a segment (xi = 1/2, master nodes of mass m = 2
// each, m1 = 3): m2 = 2m, v = -300/7 = -42.857143 m/s for the slave and
// both segment nodes, the third master node keeps 0; F = 3 * 4 * 100 / (7
// dt) = 1.714286e11 N/m. The tangential velocity 20 m/s of the slave is
// unchanged (frictionless). (b) Exactly over a master node (m = 2, m1 = 3):
// m2 = m, v = -300/5 = -60 m/s for the slave and that node only. (c) Over
// a master node, m1 = 1, m = 4: v = -100/5 = -20 m/s. Checked to 1e-12
// relative: velocities, slave on the moved surface (|gap| within the
// kernel's penetration tolerance, 1e-6 of the segment), sum of m dv
// (|.| <= 1e-14 m1 v1), slave and master forces opposite.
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
    return std::abs(a - b) <= 1e-12 * std::max(1., std::abs(b));
  }

  void
  impact(const std::string &name,
         const double       x_slave,
         const double       m1,
         const double       m,
         const double       m2,
         const double       v_t)
  {
    const double h = 1e-6, dt = 1e-9, v1 = 100.;
    // Master: nodes 0, 1, 2 on y = 0, outward +y. Slave: node 3.
    std::vector<Tensor<1, 2>> x = {vec(0, 0), vec(h, 0), vec(2 * h, 0)};
    std::vector<Tensor<1, 2>> v(3);
    std::vector<double>       mass(3, m);
    x.push_back(vec(x_slave + v_t * dt, -v1 * dt));
    v.push_back(vec(v_t, -v1));
    mass.push_back(m1);

    ContactSurface master, slave;
    master.nodes   = {0, 1, 2};
    master.outward = ContactSurface::Outward::left;
    slave.nodes    = {3};
    ContactKernel kernel;
    ContactResult result;
    kernel.reinit(ContactParameters(), {slave, master}, {{0, 1}}, 0., result);
    kernel.correct({dealii::make_array_view(x),
                    dealii::make_array_view(v),
                    dealii::make_array_view(mass),
                    dt},
                   result);

    std::vector<Tensor<1, 2>> v_new = v, x_new = x;
    for (unsigned int l = 0; l < result.node_ids.size(); ++l)
      {
        v_new[result.node_ids[l]] += result.velocity_increment[l];
        x_new[result.node_ids[l]] += dt * result.velocity_increment[l] +
                                     result.position_increment[l];
      }
    const double expected = -m1 * v1 / (m1 + m2);
    bool         ok = close(v_new[3][1], expected) && close(v_new[3][0], v_t);
    for (unsigned int i = 0; i < 3; ++i)
      {
        const bool carries = std::abs(x_slave - i * h) < h;
        ok = ok && close(v_new[i][1], carries ? expected : 0.) &&
             v_new[i][0] == 0.;
      }
    // The slave on the moved segment: interpolate the master at its x.
    const unsigned int a = std::min(1u, static_cast<unsigned int>(x_slave / h));
    const double       xi  = (x_new[3][0] - x_new[a][0]) / h;
    const double y_surface = (1 - xi) * x_new[a][1] + xi * x_new[a + 1][1];
    Tensor<1, 2> momentum;
    for (unsigned int i = 0; i < 4; ++i)
      momentum += mass[i] * (v_new[i] - v[i]);
    const auto  &slave_result = result.surfaces[0][0];
    Tensor<1, 2> master_force;
    for (const auto &node : result.surfaces[1])
      master_force += node.force;
    const double force = m1 * m2 * v1 / ((m1 + m2) * dt);

    deallog << name << ": slave v_y = " << v_new[3][1]
            << " m/s (analytic -m1 v1/(m1 + m2) = " << expected
            << "), velocities as expected: " << (ok ? "yes" : "no")
            << std::endl;
    deallog << name
            << ": contact force on the slave F_y = " << slave_result.force[1]
            << " N/m (analytic " << force << "), masters get the opposite: "
            << (close(slave_result.force[1], force) &&
                    close(master_force[1], -force) &&
                    std::abs(master_force[0]) <= 1e-12 * force ?
                  "yes" :
                  "no")
            << std::endl;
    deallog << name << ": on the surface after correction: "
            << (std::abs(x_new[3][1] - y_surface) <= 1e-6 * h &&
                    std::abs(slave_result.gap) <= 1e-6 * h ?
                  "yes" :
                  "no")
            << ", momentum conserved: "
            << (momentum.norm() <= 1e-14 * m1 * v1 &&
                    result.momentum_change.norm() <= 1e-14 * m1 * v1 ?
                  "yes" :
                  "no")
            << ", status slave: "
            << (slave_result.status == ContactStatus::slave ? "yes" : "no")
            << std::endl;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(7);
  impact("(a) mid-segment", 0.5e-6, 3., 2., 4., 20.);
  impact("(b) over a node", 1e-6, 3., 2., 2., 0.);
  impact("(c) over a node, m1 = 1, m = 4", 1e-6, 1., 4., 4., 0.);
  deallog << "OK" << std::endl;
}
