/* -*- c++ -*- ----------------------------------------------------------
   WETLB - an order-independent (exact fixed-point) sum of doubles, so that a sum split over any
   number of MPI ranks gives the same bits as on one rank. Pure: no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_EXACT_SUM_H
#define WETLB_IB_EXACT_SUM_H

#include <cmath>
#include <cstdint>

namespace WETLB {
namespace IB {

  // Each term is rounded once to a multiple of 2^-64 and added to a 128-bit integer: integer addition
  // is associative, so the total does not depend on the order of the terms or how they are grouped.
  // Terms must stay below 2^62 in magnitude (the sums of the coupling are lattice-unit momenta and
  // forces, many orders below). For an MPI reduction the accumulator is cut into four 32-bit limbs
  // held in int64 (MPI_INT64_T, MPI_SUM), which cannot overflow below 2^31 ranks.
  class ExactSum {
   public:
    static constexpr int kLimbs = 4;

    // x 2^64 is exact (a power of two, as ldexp); below 2^63 the truncation to int64 is the same
    // integer as the one to __int128 (a libgcc call) and costs a single instruction
    void add(double x)
    {
      const double y = x * 0x1p64;
      if (std::fabs(y) < 0x1p63)
        acc_ += static_cast<std::int64_t>(y);
      else
        acc_ += static_cast<__int128>(y);
    }
    double value() const { return std::ldexp(static_cast<double>(acc_), -kScaleBits); }

    void to_limbs(std::int64_t out[kLimbs]) const
    {
      const unsigned __int128 u = static_cast<unsigned __int128>(acc_);
      for (int k = 0; k < 3; k++) out[k] = static_cast<std::int64_t>((u >> (32 * k)) & 0xffffffffu);
      out[3] = static_cast<std::int64_t>(acc_ >> 96);    // signed top limb
    }
    static ExactSum from_limbs(const std::int64_t in[kLimbs])
    {
      ExactSum s;
      for (int k = 0; k < kLimbs; k++)
        s.acc_ += static_cast<__int128>(in[k]) * (static_cast<__int128>(1) << (32 * k));
      return s;
    }

   private:
    static constexpr int kScaleBits = 64;    // the scale 0x1p64 of add
    __int128 acc_ = 0;
  };

}    // namespace IB
}    // namespace WETLB

#endif
