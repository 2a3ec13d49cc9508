#include <grainshear/solver/time_stepping.h>

namespace GrainShear
{
  namespace Solver
  {
    using namespace dealii;

    void
    TimeSteppingParameters::declare(ParameterHandler &prm)
    {
      prm.enter_subsection("Solver");
      prm.enter_subsection("Time stepping");
      prm.add_parameter("End time",
                        end_time_us,
                        "Simulated time (µs).",
                        Patterns::Double(0.));
      prm.add_parameter(
        "Safety factor",
        safety_factor,
        "Δt = factor · min over cells of (shortest edge / fastest "
        "wave speed of the cell's material). Central differences "
        "on lumped Q1 elements are stable up to about 0.7; the "
        "absorbing boundaries are implicit and do not lower it.",
        Patterns::Double(1e-3, 1.));
      prm.add_parameter("Maximum number of steps",
                        max_steps,
                        "Stop after this many steps even before the end time "
                        "(0: no limit).",
                        Patterns::Integer(0));
      prm.add_parameter(
        "Stable step interval",
        stable_step_interval,
        "Every this many steps, the stable step is evaluated again in the "
        "current configuration (shortest distance between the deformed "
        "vertices of a cell over its material's reference wave speed, "
        "cohesive springs as at the start), never above the first step, "
        "and the run stops if an element has inverted (det F <= 0). A "
        "change of more than 10 % is printed. 0: the reference mesh's step "
        "throughout. A strong shock can compress cells by more than the "
        "safety factor's margin within fewer steps than the default "
        "(tests/stable_step_deforming_mesh.cc: 1300 m/s on a 2.6 km/s "
        "material at safety 0.9 needs 1).",
        Patterns::Integer(0));
      prm.leave_subsection();
      prm.leave_subsection();
    }
  } // namespace Solver
} // namespace GrainShear
