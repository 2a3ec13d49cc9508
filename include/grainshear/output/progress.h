#ifndef grainshear_output_progress_h
#define grainshear_output_progress_h

#include <chrono>
#include <ostream>
#include <string>

namespace GrainShear
{
  namespace Output
  {
    /**
     * A progress line at a wall-clock interval: simulated time, steps, wall
     * time and the estimated time left (from the mean wall time per
     * simulated microsecond so far). Once, after a warm-up (at least 5
     * steps and 1 s of wall time, or 200 steps, counted from the end of the
     * first step so that the fields written at t = 0 and the first step's
     * one-time costs do not count), the time to solution: the wall time per
     * step and what the whole run will take, so that a user sees at once
     * whether a run takes minutes or days (what limits Δt is printed at
     * setup). The progress lines estimate the time left from the rate since
     * the previous line, so an estimate follows a step cost that grows
     * (crack-face contact as facets fail); set_note() says so at the time
     * to solution.
     */
    class Progress
    {
    public:
      Progress(std::ostream &out,
               const double  interval_s,
               const double  end_time);

      /// Print a line if the interval has passed since the last one.
      void
      update(const double time, const unsigned int step);

      /// Wall time since construction (s).
      double
      elapsed() const;

      /// A caveat appended to the time to solution (why it may be low).
      void
      set_note(const std::string &text)
      {
        note = text;
      }

    private:
      std::ostream                               &out;
      const double                                interval;
      const double                                end_time;
      const std::chrono::steady_clock::time_point start;
      double                                      last_print = 0;
      /// Simulated time at the last progress line (s).
      double      last_print_time = 0;
      std::string note;
      bool                                        estimated  = false;
      /// Wall time and step at the end of the first step (the warm-up's
      /// start); step 0 until then.
      double       warmup_wall = 0;
      unsigned int warmup_step = 0;
    };
  } // namespace Output
} // namespace GrainShear

#endif
