#ifndef grainshear_solver_time_stepping_h
#define grainshear_solver_time_stepping_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

namespace GrainShear
{
  namespace Solver
  {
    /// Subsection "Solver/Time stepping" (paper units: µs).
    struct TimeSteppingParameters
    {
      double       end_time_us   = 1.;  ///< simulated time (µs)
      double       safety_factor = 0.5; ///< Δt = safety · min(h / c)
      unsigned int max_steps     = 0;   ///< 0: no limit
      /// Steps between re-evaluations of Δt in the current configuration
      /// (0: the reference mesh's Δt throughout).
      unsigned int stable_step_interval = 10;

      void
      declare(dealii::ParameterHandler &prm);
    };

    /// The stable time step and where it is set.
    struct StableTimeStep
    {
      double           dt      = 0; ///< s, safety factor included
      double           transit = 0; ///< smallest h / c (s)
      dealii::Point<2> where;       ///< centre of the limiting cell (m)
      unsigned int     body = 0;    ///< its body id
      double safety = 0;            ///< the safety factor used
      bool cohesive_limited = false; ///< Δt lowered by the cohesive springs
      bool heat_limited = false;    ///< Δt set by explicit conduction instead
    };
  } // namespace Solver
} // namespace GrainShear

#endif
