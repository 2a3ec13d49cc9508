// The stop of fig5-polycrystal at 0.0287 us (doc/cohesive.md, "Crack faces",
// "End of a chain"; doc/paper.md): a crack-face node of one grain wedged
// into the mouth of a released, not yet failed facet of another grain at a
// four-grain point. The geometry is the run's, at the step it stopped
// (positions relative to the corner node b, um): the master is the failed
// face a -> b of grain 696, a = (-0.0978, -0.5540), b = (0, 0), outward to
// the right of its travel (+x), whose boundary goes on beyond b along the
// released facet to the end neighbour c = (-0.3898, 0.1141)
// (ContactSurface::after; a convex corner at b). Slave S = (-0.0592, 0.0104)
// (the corner node of grain 697) projects on a-b at xi = 0.9999 (just within
// its span), 60.1 nm behind its line, but only 6.6 nm behind the line b-c:
// the nearest face of the grain is the released facet, which carries no
// contact. Unit masses at rest, dt = 1 ns, crack faces' kernel (no position
// correction).
// References:
// (a) with the neighbour: no contact (status 0, nothing moved) and no
//     crack-face penetration reported (0 nm, the run's Penetration stop is
//     0.1 x 0.5 um = 50 nm). Before the kernel let the nearest face decide
//     here, the node was taken for 60.1 nm deep, as in (b) (penetration
//     60.1 nm > 50 nm: the run's exit 3; in the run, moving, it was a
//     contact that only stopped its approach and kept the depth).
// (b) without the neighbour (the kernel cannot know the corner): 60.1 nm
//     deep; at rest no impulse acts (status 0: the crack faces' kernel
//     keeps the depth a step begins with and only stops an approach).
// (c) S' = (-0.0592, -0.08), further down the face: 44.4 nm behind a-b and
//     93.4 nm behind b-c, nearer to the failed face: a contact with it,
//     with position correction pushed out by 44.4 nm / K along the face's
//     normal, K = 1 + (1 - xi)^2 + xi^2 = 1.7335 (xi = 0.8417): 25.61 nm
//     on the slave (status 1), penetration left 0.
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

  void
  run(const char *name, const Tensor<1, 2> &s, const bool neighbour, const bool shifts)
  {
    const double um = 1e-6;
    const std::vector<Tensor<1, 2>> x = {vec(-0.0978 * um, -0.5540 * um),
                                   vec(0., 0.),
                                   vec(-0.3898 * um, 0.1141 * um),
                                   s};
    ContactParameters prm;
    prm.position_correction = shifts;
    const auto c = GrainShearTests::correct_one_slave(
      x, ContactSurface::Outward::right, neighbour, prm);
    const auto &result = c.result;
    const Tensor<1, 2> moved = c.moved;
    deallog << name << (neighbour ? ", with the neighbour" : ", without")
            << ": status " << c.status
            << ", penetration " << 1e9 * result.max_penetration
            << " nm, slave moved by " << 1e9 * moved.norm()
            << " nm, momentum change 0: "
            << (result.momentum_change.norm() < 1e-30) << std::endl;
  }
} // namespace

int
main()
{
  GrainShearTests::initlog(4);
  const double um = 1e-6;
  run("(a) in the mouth", vec(-0.0592 * um, 0.0104 * um), true, false);
  run("(b) in the mouth", vec(-0.0592 * um, 0.0104 * um), false, false);
  run("(c) down the face", vec(-0.0592 * um, -0.08 * um), true, true);
}
