#ifndef grainshear_physics_exchange_volume_h
#define grainshear_physics_exchange_volume_h

#include <cstdint>
#include <map>
#include <vector>

namespace GrainShear
{
  namespace Physics
  {
    /**
     * Bytes this rank receives in the setup exchanges of the couplings
     * (the gathers of CohesiveForce, GrainBoundaryTies, ContactInterfaces
     * and CrackFaceContact::collect()), for the setup report and
     * contrib/benchmark_exchange.sh. TimeLoop::setup_couplings() resets it.
     */
    namespace ExchangeVolume
    {
      inline std::uint64_t &
      setup_bytes()
      {
        static std::uint64_t bytes = 0;
        return bytes;
      }

      /// Count what an all_gather delivered to this rank.
      template <typename T>
      void
      count(const std::vector<std::vector<T>> &received)
      {
        for (const auto &chunk : received)
          setup_bytes() += chunk.size() * sizeof(T);
      }

      /// Count what a some_to_some delivered to this rank.
      template <typename T>
      void
      count(const std::map<unsigned int, std::vector<T>> &received)
      {
        for (const auto &[rank, chunk] : received)
          setup_bytes() += chunk.size() * sizeof(T);
      }
    } // namespace ExchangeVolume
  } // namespace Physics
} // namespace GrainShear

#endif
