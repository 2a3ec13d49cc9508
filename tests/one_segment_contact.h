// One correction of the contact kernel for the end-neighbour tests: a master
// segment 0-1, optionally with node 2 as its end neighbour after node 1,
// and one slave, node 3; unit masses, at rest, Δt = 1 ns.
#ifndef grainshear_tests_one_segment_contact_h
#define grainshear_tests_one_segment_contact_h

#include <deal.II/base/array_view.h>
#include <deal.II/base/tensor.h>

#include <grainshear/physics/contact.h>

#include <vector>

namespace GrainShearTests
{
  struct OneSegmentCorrection
  {
    GrainShear::Physics::ContactResult result;
    /// The slave's displacement by the correction, Δt Δv + Δs (m).
    dealii::Tensor<1, 2> moved;
    /// The slave's contact status.
    int status = 0;
  };

  /// @p x: positions of nodes 0-3 (m).
  inline OneSegmentCorrection
  correct_one_slave(std::vector<dealii::Tensor<1, 2>>                   x,
                    const GrainShear::Physics::ContactSurface::Outward outward,
                    const bool                                          neighbour,
                    const GrainShear::Physics::ContactParameters       &prm = {})
  {
    using namespace GrainShear::Physics;
    std::vector<dealii::Tensor<1, 2>> v(4);
    std::vector<double>               m(4, 1.);
    ContactSurface                    master, slave;
    master.nodes   = {0, 1};
    master.outward = outward;
    if (neighbour)
      master.after = 2;
    slave.nodes = {3};
    ContactKernel        kernel;
    OneSegmentCorrection out;
    kernel.reinit(prm, {master, slave}, {{1, 0}}, 0., out.result);
    kernel.correct({dealii::make_array_view(x),
                    dealii::make_array_view(v),
                    dealii::make_array_view(m),
                    1e-9},
                   out.result);
    unsigned int l = 0;
    while (out.result.node_ids[l] != 3)
      ++l;
    out.moved = 1e-9 * out.result.velocity_increment[l] +
                out.result.position_increment[l];
    out.status = int(out.result.surfaces[1][0].status);
    return out;
  }
} // namespace GrainShearTests

#endif
