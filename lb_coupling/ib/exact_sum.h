/* -*- c++ -*- ----------------------------------------------------------
   WETLB - an order-independent (exact fixed-point) sum of doubles, so that a sum split over any
   number of MPI ranks gives the same bits as on one rank. Pure: no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_EXACT_SUM_H
#define WETLB_IB_EXACT_SUM_H

#include <cmath>
#include <cstdint>
#include <limits>

namespace WETLB {
namespace IB {

  // Each term is rounded once to a multiple of 2^-64 and added to a 128-bit integer: integer addition
  // is associative, so the total does not depend on the order of the terms or how they are grouped.
  // Terms must stay below 2^62 in magnitude (the sums of the coupling are lattice-unit momenta and
  // forces, many orders below). A term that is NaN, infinite or not below 2^62 is not added (its
  // conversion to an integer would be undefined) but counted, and makes value() NaN, so that a
  // diverged fluid shows as NaN loads downstream instead of as arbitrary finite ones. For an MPI
  // reduction the accumulator is cut into four 32-bit limbs held in int64 plus the count of such
  // terms (MPI_INT64_T, MPI_SUM), which cannot overflow below 2^31 ranks.
  class ExactSum {
   public:
    static constexpr int kLimbs = 5;
    static constexpr double kMaxTerm = 0x1p62;    // largest magnitude of a term (exclusive)

    // x 2^64 is exact (a power of two, as ldexp); below 2^63 the truncation to int64 is the same
    // integer as the one to __int128 (a libgcc call) and costs a single instruction. The range is
    // checked before any cast: both comparisons are false for NaN.
    // From 2^63 to 2^125 y is an integer split exactly into h 2^62 + l, both below 2^63 (h: y 2^-62
    // truncated, at most 53 significant bits; l = y - h 2^62 exact), which avoids the libgcc
    // conversion (terms of 1/2 and more, such as the solid fractions of the inner-fluid sums).
    void add(double x)
    {
      const double y = x * 0x1p64;
      if (std::fabs(y) < 0x1p63)
        acc_ += static_cast<unsigned __int128>(static_cast<std::int64_t>(y));
      else if (std::fabs(y) < 0x1p125) {
        const std::int64_t h = static_cast<std::int64_t>(y * 0x1p-62);
        const std::int64_t l = static_cast<std::int64_t>(y - static_cast<double>(h) * 0x1p62);
        acc_ += (static_cast<unsigned __int128>(static_cast<__int128>(h)) << 62) +
            static_cast<unsigned __int128>(static_cast<__int128>(l));
      } else if (std::fabs(y) < kMaxTerm * 0x1p64)
        acc_ += static_cast<unsigned __int128>(static_cast<__int128>(y));
      else
        invalid_++;
    }
    // the sum of both sums' terms (integer addition: the same bits in any grouping)
    ExactSum &operator+=(const ExactSum &other)
    {
      acc_ += other.acc_;
      invalid_ += other.invalid_;
      return *this;
    }
    double value() const
    {
      if (invalid_ != 0) return std::numeric_limits<double>::quiet_NaN();
      return std::ldexp(static_cast<double>(signed_total()), -kScaleBits);
    }
    // terms that were not finite or too large (see add)
    std::int64_t invalid_terms() const { return invalid_; }

    void to_limbs(std::int64_t out[kLimbs]) const
    {
      for (int k = 0; k < 3; k++)
        out[k] = static_cast<std::int64_t>((acc_ >> (32 * k)) & 0xffffffffu);
      out[3] = static_cast<std::int64_t>(signed_total() >> 96);    // signed top limb
      out[4] = invalid_;
    }
    static ExactSum from_limbs(const std::int64_t in[kLimbs])
    {
      ExactSum s;
      for (int k = 0; k < 4; k++)
        s.acc_ += static_cast<unsigned __int128>(in[k]) << (32 * k);
      s.invalid_ = in[4];
      return s;
    }

   private:
    static constexpr int kScaleBits = 64;    // the scale 0x1p64 of add
    // the total modulo 2^128: unsigned, so that its additions are defined even where the total
    // leaves the signed range (terms below 2^62 keep it inside for any realistic count)
    unsigned __int128 acc_ = 0;
    __int128 signed_total() const { return static_cast<__int128>(acc_); }
    std::int64_t invalid_ = 0;
  };

}    // namespace IB
}    // namespace WETLB

#endif
