#ifndef grainshear_output_history_comparison_h
#define grainshear_output_history_comparison_h

#include <vector>

namespace GrainShear
{
  namespace Output
  {
    /**
     * A signal sampled at the times @p time (s, increasing) seen at a time
     * resolution @p resolution (s): the centred moving average over a
     * window of that width, by the trapezoidal rule on the samples (the
     * window shrinks to what there is at either end). A resolution of 0
     * returns the samples.
     *
     * Why: the rear velocity of a rough-contact run carries ringing, of
     * periods up to about 20 ns, from the waves between contact points, whose
     * phase changes
     * with the mesh even between two uniformly fine meshes; a comparison
     * at the time resolution of the paper's histories (they span 1 µs)
     * sees the signal that converges (doc/adaptivity.md, "The 1 % target").
     */
    std::vector<double>
    at_time_resolution(const std::vector<double> &time,
                       const std::vector<double> &value,
                       const double               resolution);

    /**
     * The L1 distance of @p a from @p reference over their common samples,
     * relative to the L1 norm of @p reference: Σ|a − r| / Σ|r| (0 if the
     * reference is zero). Both sampled at the same times.
     */
    double
    relative_l1_distance(const std::vector<double> &a,
                         const std::vector<double> &reference);
  } // namespace Output
} // namespace GrainShear

#endif
