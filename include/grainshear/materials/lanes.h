#ifndef grainshear_materials_lanes_h
#define grainshear_materials_lanes_h

#include <deal.II/base/config.h>

#include <cmath>
#include <cstdint>
#include <cstring>

/**
 * Lane-parallel arithmetic for the batched bulk kernel
 * (Physics::BulkForce, Kernel::batched): Lanes::Double holds one double per
 * cell of a batch of Lanes::width cells, in GCC's generic vector type, so
 * the same source compiles to whatever the target has (8 doubles are one
 * AVX-512 register, two AVX2 registers or four SSE2 registers). deal.II's
 * VectorizedArray<double> has width 1 in the Debian build, which is why
 * the kernel does not use it.
 *
 * The functions that run on lanes carry GRAINSHEAR_LANE_TARGETS: GCC then
 * compiles them once per instruction set (AVX-512, AVX2 with FMA, and the
 * x86-64 baseline) and picks the best one the CPU has when the library is
 * loaded, so the binary stays generic and runs on any x86-64.
 *
 * Width: 8 doubles. It is the AVX-512 register width of the machines the
 * project runs on, so each lane operation is one instruction there; a wider
 * batch would only raise the register pressure of the kernel (about 30
 * live lane values at its widest point), a narrower one would halve the
 * throughput.
 */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
  !defined(GRAINSHEAR_NO_TARGET_CLONES)
#  define GRAINSHEAR_LANE_TARGETS                                          \
    __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#  define GRAINSHEAR_LANE_TARGETS
#endif

namespace GrainShear
{
  namespace Lanes
  {
    /// Cells (lanes) per batch.
    constexpr unsigned int width = 8;

    /// The raw vector types (GCC vector extensions).
    typedef double       RawDouble __attribute__((vector_size(8 * width)));
    typedef std::int64_t RawInt __attribute__((vector_size(8 * width)));

    /**
     * One double per lane, with the arithmetic operators (lane by lane) and
     * conversion from a double (broadcast), so that the templates on the
     * number type (Physics::FBar, deal.II's Tensor) run on it unchanged.
     */
    struct Double
    {
      RawDouble v;

      Double() = default;
      DEAL_II_ALWAYS_INLINE
      Double(const double x)
        : v(x - RawDouble{})
      {}
      DEAL_II_ALWAYS_INLINE explicit Double(const RawDouble &x)
        : v(x)
      {}

      DEAL_II_ALWAYS_INLINE double
      operator[](const unsigned int l) const
      {
        return v[l];
      }

      DEAL_II_ALWAYS_INLINE Double &
      operator+=(const Double &o)
      {
        v += o.v;
        return *this;
      }
      DEAL_II_ALWAYS_INLINE Double &
      operator-=(const Double &o)
      {
        v -= o.v;
        return *this;
      }
      DEAL_II_ALWAYS_INLINE Double &
      operator*=(const Double &o)
      {
        v *= o.v;
        return *this;
      }
      DEAL_II_ALWAYS_INLINE Double &
      operator/=(const Double &o)
      {
        v /= o.v;
        return *this;
      }
    };

    /// A lane mask: all bits set in a lane where a comparison holds.
    struct Mask
    {
      RawInt m;
    };

    // clang-format off
    DEAL_II_ALWAYS_INLINE inline Double operator+(const Double &a, const Double &b) { return Double(a.v + b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator-(const Double &a, const Double &b) { return Double(a.v - b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator*(const Double &a, const Double &b) { return Double(a.v * b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator/(const Double &a, const Double &b) { return Double(a.v / b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator-(const Double &a) { return Double(-a.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator+(const double a, const Double &b) { return Double(a + b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator-(const double a, const Double &b) { return Double(a - b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator*(const double a, const Double &b) { return Double(a * b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator/(const double a, const Double &b) { return Double(a / b.v); }
    DEAL_II_ALWAYS_INLINE inline Double operator+(const Double &a, const double b) { return Double(a.v + b); }
    DEAL_II_ALWAYS_INLINE inline Double operator-(const Double &a, const double b) { return Double(a.v - b); }
    DEAL_II_ALWAYS_INLINE inline Double operator*(const Double &a, const double b) { return Double(a.v * b); }
    DEAL_II_ALWAYS_INLINE inline Double operator/(const Double &a, const double b) { return Double(a.v / b); }

    DEAL_II_ALWAYS_INLINE inline Mask operator<(const Double &a, const Double &b) { return Mask{a.v < b.v}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator<=(const Double &a, const Double &b) { return Mask{a.v <= b.v}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator>(const Double &a, const Double &b) { return Mask{a.v > b.v}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator>=(const Double &a, const Double &b) { return Mask{a.v >= b.v}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator==(const Double &a, const Double &b) { return Mask{a.v == b.v}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator&(const Mask &a, const Mask &b) { return Mask{a.m & b.m}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator|(const Mask &a, const Mask &b) { return Mask{a.m | b.m}; }
    DEAL_II_ALWAYS_INLINE inline Mask operator~(const Mask &a) { return Mask{~a.m}; }
    // clang-format on

    /// a where @p mask holds, else b (bitwise, so it lowers well everywhere).
    DEAL_II_ALWAYS_INLINE inline Double
    select(const Mask &mask, const Double &a, const Double &b)
    {
      return Double(
        (RawDouble)((mask.m & (RawInt)a.v) | (~mask.m & (RawInt)b.v)));
    }

    /// Whether @p mask holds in any lane.
    DEAL_II_ALWAYS_INLINE inline bool
    any(const Mask &mask)
    {
      std::int64_t r = 0;
      for (unsigned int l = 0; l < width; ++l)
        r |= mask.m[l];
      return r != 0;
    }

    /// Whether @p mask holds in lane @p l.
    DEAL_II_ALWAYS_INLINE inline bool
    lane(const Mask &mask, const unsigned int l)
    {
      return mask.m[l] != 0;
    }

    /// Load width consecutive doubles (no alignment needed).
    DEAL_II_ALWAYS_INLINE inline Double
    load(const double *p)
    {
      Double x;
      std::memcpy(&x.v, p, sizeof(x.v));
      return x;
    }

    /// Store width consecutive doubles.
    DEAL_II_ALWAYS_INLINE inline void
    store(const Double &x, double *p)
    {
      std::memcpy(p, &x.v, sizeof(x.v));
    }

    /// √x lane by lane (correctly rounded, like std::sqrt; the compiler
    /// turns the loop into the vector instruction: the library is built
    /// with -fno-math-errno, see CMakeLists.txt).
    DEAL_II_ALWAYS_INLINE inline Double
    sqrt(const Double &x)
    {
      Double r;
      for (unsigned int l = 0; l < width; ++l)
        r.v[l] = __builtin_sqrt(x.v[l]);
      return r;
    }

    /// |x| lane by lane.
    DEAL_II_ALWAYS_INLINE inline Double
    abs(const Double &x)
    {
      return Double((RawDouble)((RawInt)x.v & ~(RawInt{} + (std::int64_t(1) << 63))));
    }

    /**
     * Natural logarithm lane by lane, with the algorithm and coefficients of
     * FreeBSD's msun e_log.c (after Sun's fdlibm): x = 2^k (1 + f) with
     * √2/2 ≤ 1 + f < √2, s = f/(2 + f), and
     *   ln(1 + f) = f − (f²/2 − s (f²/2 + R(s²)))
     * with a minimax polynomial R of degree 7 in s² (error below 2^-58.45),
     * k ln 2 in two parts. Below 1 ulp, like glibc's log, so the two differ
     * by at most an ulp. Lanes whose x is not a positive normal finite
     * number (0, subnormal, negative, infinite, NaN) are handed to std::log.
     */
    DEAL_II_ALWAYS_INLINE inline Double
    log(const Double &x)
    {
      constexpr double ln2_hi = 6.93147180369123816490e-01,
                       ln2_lo = 1.90821492927058770002e-10,
                       Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                       Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                       Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                       Lg7 = 1.479819860511658591e-01;
      const RawInt bits = (RawInt)x.v;
      // Exponent field 1 ... 2046 (positive normal finite) and sign bit 0.
      const RawInt biased   = bits >> 52;
      const RawInt valid    = (biased >= 1) & (biased <= 2046);
      const RawInt mantissa = (bits & 0x000fffffffffffffL) | 0x3ff0000000000000L;
      RawDouble    m        = (RawDouble)mantissa; // [1, 2)
      const RawInt big      = m > 1.4142135623730951;
      m                     = (RawDouble)((big & (RawInt)(0.5 * m)) | (~big & (RawInt)m));
      // k + 1023 + 2^52 as the bits of a double, minus 2^52 + 1023: k exactly.
      const RawInt k_bits = biased - big + 0x4330000000000000L; // big is −1
      const RawDouble k =
        (RawDouble)k_bits - (4503599627370496.0 + 1023.);
      const RawDouble f    = m - 1.;
      const RawDouble s    = f / (2. + f);
      const RawDouble z    = s * s;
      const RawDouble w    = z * z;
      const RawDouble t1   = w * (Lg2 + w * (Lg4 + w * Lg6));
      const RawDouble t2   = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
      const RawDouble R    = t2 + t1;
      const RawDouble hfsq = 0.5 * f * f;
      Double          r(k * ln2_hi - ((hfsq - (s * (hfsq + R) + k * ln2_lo)) - f));
      std::int64_t    all_valid = -1;
      for (unsigned int l = 0; l < width; ++l)
        all_valid &= valid[l];
      if (__builtin_expect(all_valid == 0, 0))
        for (unsigned int l = 0; l < width; ++l)
          if (valid[l] == 0)
            r.v[l] = std::log(x.v[l]);
      return r;
    }
  } // namespace Lanes
} // namespace GrainShear

#endif
