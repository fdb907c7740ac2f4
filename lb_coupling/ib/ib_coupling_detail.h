/* -*- c++ -*- ----------------------------------------------------------
   WETLB - what the files of the immersed-boundary coupling (ib_*.cpp, the member functions of
   Coupler) share beyond ib_coupling.h: a few constants and a small helper. Private: included by
   those files only.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_COUPLING_DETAIL_H
#define WETLB_IB_COUPLING_DETAIL_H

#include <cstdint>

namespace WETLB {
namespace IB {
  namespace detail {

    // the sphere of a claim (Coupler::claim_): its low Coupler::kClaimBits bits
    constexpr std::uint32_t kClaimMask = (1u << 24) - 1;
    // the inner-fluid sums take the nodes within R + kHalfDiagonal + kInnerMargin of the centre:
    // every node with alpha > 0, whatever the rounding of the local centre (a ball's rows hold
    // them)
    constexpr double kInnerMargin = 1e-6;

    // out = a x b (inline: called per marker and per node of the inner sums)
    inline void cross(const double a[3], const double b[3], double out[3])
    {
      out[0] = a[1] * b[2] - a[2] * b[1];
      out[1] = a[2] * b[0] - a[0] * b[2];
      out[2] = a[0] * b[1] - a[1] * b[0];
    }

  }    // namespace detail
}    // namespace IB
}    // namespace WETLB

#endif
