#include <grainshear/solver/mesh_refinement.h>

#include <algorithm>
#include <cmath>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    void
    MeshRefinementParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Solver");
      prm.enter_subsection("Mesh refinement");
      prm.add_parameter(
        "Adaptive",
        enabled,
        "Refine and coarsen the steel anvils during the run by the plastic "
        "work rate (Sec. 2.2.1; doc/adaptivity.md): a cell's target size is "
        "h* = h_0 min(1, (Reference plastic work rate / Ẇ^p)^(1/2)), h_0 its "
        "initial size. The ceramic keeps its mesh.",
        Patterns::Bool());
      prm.add_parameter("Interval",
                        interval,
                        "Steps between two adaptations of the mesh.",
                        Patterns::Integer(1));
      prm.add_parameter("Maximum levels",
                        max_levels,
                        "Largest number of refinements of a cell of the "
                        "initial mesh (each halves its size and about "
                        "halves the stable step).",
                        Patterns::Integer(0, 8));
      prm.add_parameter(
        "Reference plastic work rate",
        reference_work_rate,
        "Ẇ_ref (GPa/µs = 1e15 W/m^3): cells that flow at 4 Ẇ_ref want half "
        "their initial size, at 16 Ẇ_ref a quarter. Hampden steel at its "
        "yield stress of 1 GPa and a plastic strain rate of 1e5 /s works at "
        "0.1 GPa/µs.",
        Patterns::Double(0.));
      prm.add_parameter(
        "Size tolerance",
        size_tolerance,
        "A cell is refined when its size h_k (the mean edge length in the "
        "current configuration) exceeds tolerance · h*; four siblings are "
        "coarsened when twice their sizes stay below tolerance · h*.",
        Patterns::Double(1.));
      prm.add_parameter(
        "Coarsening strain tolerance",
        coarsening_strain_tolerance,
        "Four siblings are coarsened only if the displacements of the five "
        "nodes coarsening removes differ from the parent's bilinear "
        "interpolant by less than this times the parent's size: coarsening "
        "an inhomogeneously deformed family would change its strain, which "
        "with the children's plastic history is a spurious elastic strain "
        "(stored energy the mesh change creates). The default is 2 % of "
        "the steel's yield strain sigma0/E = 4.7e-3.",
        Patterns::Double(0.));
      prm.add_parameter(
        "Plastic cell weight",
        plastic_cell_weight,
        "Cost of a steel cell that flows (its points run the return "
        "mapping) relative to an elastic cell, for the load balance after "
        "an adaptation. The default 4 is the step's cost per cell measured "
        "with the point laws (doc/adaptivity.md, \"Load balance\").",
        Patterns::Double(1.));
      prm.add_parameter(
        "Surface layer",
        surface_layer_um,
        "Width (µm) of the layer of steel along each contact surface that "
        "is refined to Maximum levels before the first step and never "
        "coarsened: the paper (Sec. 2.2.1) keeps small elements in the "
        "asperities and the layers near the contact surfaces, where the "
        "contact tractions and the plastic flow are resolved before the "
        "plastic work rate has built up. A steel cell belongs to it if a "
        "reference vertex lies within this distance of the nominal (mean) "
        "interface plane; choose it above the profile's half peak-to-valley "
        "height. 0: no layer, the plastic work rate alone decides.",
        Patterns::Double(0.));
      prm.leave_subsection();
      prm.leave_subsection();
    }

    double
    MeshRefinementParameters::target_size(const double work_rate,
                                          const double initial_size) const
    {
      const double reference = 1e15 * reference_work_rate;
      if (!(work_rate > reference))
        return initial_size;
      return initial_size * std::sqrt(reference / work_rate);
    }

    RefinementDecision
    refinement_decision(const MeshRefinementParameters &prm,
                        const double                    size,
                        const double                    target,
                        const unsigned int              level)
    {
      if (size > prm.size_tolerance * target && level < prm.max_levels)
        return RefinementDecision::refine;
      if (level > 0 && 2. * size < prm.size_tolerance * target)
        return RefinementDecision::coarsen;
      return RefinementDecision::keep;
    }

    double
    size_quality(const double size, const double target, const double eta)
    {
      const double l = std::log(size / target);
      return std::exp(-eta * eta * l * l);
    }
  } // namespace Solver
} // namespace GrainShear
