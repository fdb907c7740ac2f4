/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_LONG_SUM_H
#define WETLB_COLLISION_LONG_SUM_H

#include <array>
#include <cmath>
#include <cstdint>

namespace WETLB {
namespace Collision {

  // The exact sum of doubles, as integers (a "superaccumulator": Kulisch's long accumulator in
  // 32-bit digits). Every double is an integer multiple of 2^-1126 below 2^1024; each term is
  // split into three 32-bit digits added into 64-bit bins, so that 2^31 terms can be added without
  // a carry, and two sums (the parts of ranks: MPI_Allreduce of the bins with MPI_SUM) merge by
  // adding bins. The value does not depend on the order of the terms nor on how they were split
  // over the ranks: the bins are brought to one canonical form before the conversion to double.
  // (WETLB::IB::ExactSum is a fixed-point sum, at 2^-64 for terms below 2^62: one integer, for
  // the coupling's sums of known scale. This one takes any double: energies in any units.)
  class LongSum {
   public:
    static constexpr int kBins = 70;
    std::array<std::int64_t, kBins> bins{};

    void add(double x)
    {
      if (x == 0.0 || !std::isfinite(x)) return;
      int e = 0;
      const double m = std::frexp(x, &e);    // x = m 2^e, 1/2 <= |m| < 1
      const auto mantissa = static_cast<std::int64_t>(std::ldexp(m, 53));    // exact
      const int shift = e - 53 + kOffset;    // x = mantissa 2^(shift - kOffset)
      const int bin = shift / 32;
      const unsigned __int128 u =
          static_cast<unsigned __int128>(mantissa < 0 ? -mantissa : mantissa) << (shift % 32);
      const std::int64_t sign = mantissa < 0 ? -1 : 1;
      for (int d = 0; d < 3; d++)
        bins[bin + d] += sign * static_cast<std::int64_t>((u >> (32 * d)) & 0xffffffffu);
    }

    void add(const LongSum &other)
    {
      for (int k = 0; k < kBins; k++) bins[k] += other.bins[k];
    }

    double value() const
    {
      std::array<std::int64_t, kBins> b = bins;
      normalize(b);
      const bool negative = b[kBins - 1] < 0;
      if (negative) {    // the magnitude's digits
        for (std::int64_t &digit : b) digit = -digit;
        normalize(b);
      }
      double sum = 0.0;
      for (int k = kBins - 1; k >= 0; k--)
        sum += std::ldexp(static_cast<double>(b[k]), 32 * k - kOffset);
      return negative ? -sum : sum;
    }

   private:
    // digits in [0, 2^32), the sign in the top bin: the one form of a sum
    static void normalize(std::array<std::int64_t, kBins> &b)
    {
      for (int k = 0; k + 1 < kBins; k++) {
        const std::int64_t carry = b[k] >> 32;    // floor(b / 2^32)
        b[k] -= carry * (std::int64_t(1) << 32);
        b[k + 1] += carry;
      }
    }

    static constexpr int kOffset = 1152;    // 36 digits below 2^0
  };

}    // namespace Collision
}    // namespace WETLB

#endif
