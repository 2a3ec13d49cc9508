#include <grainshear/output/progress.h>

#include <iomanip>
#include <sstream>
#include <string>

namespace GrainShear
{
  namespace Output
  {
    Progress::Progress(std::ostream &out,
                       const double  interval_s,
                       const double  end_time)
      : out(out)
      , interval(interval_s)
      , end_time(end_time)
      , start(std::chrono::steady_clock::now())
    {}

    double
    Progress::elapsed() const
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                           start)
        .count();
    }

    namespace
    {
      /// A duration for people: seconds, minutes, hours or days.
      std::string
      readable(const double seconds)
      {
        std::ostringstream s;
        s << std::fixed << std::setprecision(1);
        if (seconds < 120)
          s << seconds << " s";
        else if (seconds < 7200)
          s << seconds / 60 << " min";
        else if (seconds < 2 * 86400)
          s << seconds / 3600 << " h";
        else
          s << seconds / 86400 << " days";
        return s.str();
      }
    } // namespace

    void
    Progress::update(const double time, const unsigned int step)
    {
      if (interval <= 0)
        return;
      const double wall = elapsed();
      if (warmup_step == 0 && step > 0)
        {
          warmup_step = step;
          warmup_wall = wall;
        }
      const unsigned int warm = step - warmup_step;
      if (!estimated && warmup_step > 0 && time > 0 &&
          ((warm >= 5 && wall - warmup_wall >= 1.) || warm >= 200))
        {
          estimated                = true;
          const double per_step    = (wall - warmup_wall) / warm;
          const double total_steps = step * end_time / time;
          out << "Time to solution: " << warm << " steps in "
              << std::setprecision(3) << wall - warmup_wall << " s ("
              << 1e3 * per_step << " ms per step); the whole run, about "
              << std::fixed << std::setprecision(0) << total_steps
              << " steps, will take about "
              << readable(wall + per_step * (total_steps - step))
              << std::defaultfloat << (note.empty() ? "" : " (" + note + ")")
              << std::endl;
        }
      if (wall - last_print < interval)
        return;
      // The time left at the rate since the previous line (the mean rate
      // for the first one).
      const bool   recent = last_print > 0 && time > last_print_time;
      const double rate   = recent ? (wall - last_print) / (time - last_print_time) :
                            time > 0 ? wall / time :
                                       0.;
      const double eta    = rate * (end_time - time);
      last_print          = wall;
      last_print_time     = time;
      out << "  t = " << std::fixed << std::setprecision(4) << 1e6 * time
          << " / " << 1e6 * end_time << " us, step " << step << ", wall "
          << std::setprecision(1) << wall << " s, about " << eta << " s left"
          << std::defaultfloat << std::endl;
    }
  } // namespace Output
} // namespace GrainShear
