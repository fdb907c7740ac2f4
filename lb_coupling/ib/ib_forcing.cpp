/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling: the direct-forcing passes (interpolation to the markers and
   spreading of their force, the hot loops of a step) and the store of the spread force into the
   block's force field, with the markers' sums (Coupler::iterate, Coupler::accumulate).
------------------------------------------------------------------------- */

#include "ib_coupling.h"
#include "ib_coupling_detail.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace WETLB {
namespace IB {

  using detail::cross;
  using detail::kClaimMask;

  void Coupler::iterate(LB::FluidBlock &grid)
  {
    grid_ = &grid;
    if (points_ == 3)
      iterate_points<3>();
    else
      iterate_points<4>();
  }

  // the passes with the kernel's width P known to the compiler (the stencil loops unrolled). A
  // node's record is read and written as 4-lane vectors (Lane): lane by lane the arithmetic, and
  // its order, is the one of the scalar loops over the three components.
  // (iterate_points<3> and <4> are instantiated by iterate's calls above; the lambdas of the passes
  // are inlined here, and store_sphere, prefetch_sphere and unstore_spheres are kept in this file
  // with their caller)
  template <int P> void Coupler::iterate_points()
  {
    typedef double Lanes __attribute__((vector_size(4 * sizeof(double))));
    constexpr std::size_t kLanes = sizeof(Lanes);
    slip_ = 0.0;
    double slip_max = 0.0;
    // A point of the stencil with a node: by the marker's mask, or always on the path of the
    // markers whose stencils are full (Full::value: no wall within reach, the common case), where
    // the tests are compiled out and the loops become straight-line code. Both paths do the same
    // arithmetic in the same order: the same bits.
    auto has = [](auto full, unsigned char mask, int p) {
      return decltype(full)::value || (mask >> p & 1u) != 0;
    };
    // interpolate the velocity of the last pass to a marker
    const double *window = window_.data();
    // (the sum into U, not returned: a vector return is ABI-dependent without AVX)
    auto gather = [&](const Marker &mk, auto full, Lanes &U) {
      U = Lanes{0.0, 0.0, 0.0, 0.0};
#pragma GCC unroll 4
      for (int c = 0; c < P; c++) {
        if (!has(full, mk.wmask[2], c)) continue;
        const double *plane = window + mk.window[2][c];
#pragma GCC unroll 4
        for (int b = 0; b < P; b++) {
          if (!has(full, mk.wmask[1], b)) continue;
          const double wbc = mk.weight[2][c] * mk.weight[1][b];
          const double *row = plane + mk.window[1][b];
#pragma GCC unroll 4
          for (int a = 0; a < P; a++) {
            if (!has(full, mk.wmask[0], a)) continue;
            Lanes u;
            std::memcpy(&u, row + mk.window[0][a], kLanes);
            U += (wbc * mk.weight[0][a]) * u;
          }
        }
      }
    };
    auto interpolate = [&](Marker &mk) {
      Lanes U;
      if (mk.full)
        gather(mk, std::true_type(), U);
      else
        gather(mk, std::false_type(), U);
      double slip = 0.0;
      for (int d = 0; d < 3; d++) {
        mk.dforce[d] = 2.0 * (mk.ub[d] - U[d]);
        mk.force[d] += mk.dforce[d];
        slip += (mk.ub[d] - U[d]) * (mk.ub[d] - U[d]);
      }
      slip_max = std::max(slip_max, slip);    // squared: the root of the largest at the end
    };
    // spread a marker's force of this pass to the local nodes (lanes kF), and correct their
    // velocity
    double *records = window_.data();
    auto spread_with = [&](const Marker &mk, auto full) {
      Lanes df;    // the fourth lane zero
      std::memcpy(&df, mk.dforce, kLanes);
      const double dv = mk.dv;
#pragma GCC unroll 4
      for (int c = 0; c < P; c++) {
        if (!has(full, mk.omask[2], c)) continue;
        double *plane = records + mk.own[2][c];
#pragma GCC unroll 4
        for (int b = 0; b < P; b++) {
          if (!has(full, mk.omask[1], b)) continue;
          const double wbc = mk.weight[2][c] * mk.weight[1][b] * dv;
          double *row = plane + mk.own[1][b];
#pragma GCC unroll 4
          for (int a = 0; a < P; a++) {
            if (!has(full, mk.omask[0], a)) continue;
            double *record = row + mk.own[0][a];
            const Lanes g = (wbc * mk.weight[0][a]) * df;
            const double hr = record[kHalfInvRho];
            Lanes u, f;
            std::memcpy(&u, record + kU, kLanes);
            std::memcpy(&f, record + kF, kLanes);
            u += g * hr;
            f += g;
            std::memcpy(record + kU, &u, kLanes);
            std::memcpy(record + kF, &f, kLanes);
          }
        }
      }
    };
    auto spread = [&](const Marker &mk) {
      if (mk.full)
        spread_with(mk, std::true_type());
      else
        spread_with(mk, std::false_type());
    };
    auto interpolate_sphere = [&](std::size_t s) {
      for (std::size_t m = first_marker_[s]; m < first_marker_[s + 1]; m++)
        interpolate(markers_[m]);
    };
    // Every marker interpolates the velocity of the last pass before any marker spreads into the
    // nodes it reads: first the spheres that share nodes with others, then sphere by sphere the
    // isolated ones (which read and write only their own ball) followed by each sphere's
    // spreading, in the order of the markers, so that every node gets its terms in the same order.
    // The contained spheres (see contained_) take all their passes in the first call, one sphere
    // after the other: the same operations on the same records in the same order as pass by pass.
    const std::size_t ns = spheres_.size();
    auto spread_sphere = [&](std::size_t s) {
      for (std::size_t m = first_marker_[s]; m < first_marker_[s + 1]; m++) spread(markers_[m]);
    };
    if (pass_ == 0) {
      for (std::size_t s = 0; s < ns; s++) {
        if (!contained_[s]) continue;
        prefetch_sphere(s);
        for (int it = 0; it < options_.iterations; it++) {
          slip_max = 0.0;
          interpolate_sphere(s);
          spread_sphere(s);
          slip_contained_ = std::max(slip_contained_, slip_max);
        }
        store_sphere(s);
      }
      slip_max = 0.0;
    }
    pass_++;
    if (pass_ > options_.iterations) {
      // more calls than passes: from here the contained spheres take theirs with the others
      std::fill(contained_.begin(), contained_.end(), 0);
      slip_contained_ = 0.0;
      unstore_spheres();
    }
    const bool last = pass_ == options_.iterations;
    for (std::size_t s = 0; s < ns; s++)
      if (!isolated_[s]) interpolate_sphere(s);
    for (std::size_t s = 0; s < ns; s++) {
      if (contained_[s]) continue;
      if (last && isolated_[s]) prefetch_sphere(s);
      if (isolated_[s]) interpolate_sphere(s);
      spread_sphere(s);
      if (last && isolated_[s]) store_sphere(s);
    }
    // (the square root is monotone and correctly rounded: the root of the largest square is the
    // largest root)
    slip_ = std::sqrt(std::max(slip_max, slip_contained_));
  }

  // A row's force density into the block's force field
  void Coupler::store_row(const Row &r, double *const field[3])
  {
    const std::size_t f = findex(0, r.j, r.k);
    const double *record = &window_[kRecord * windex(r.i0, r.j, r.k)];
    for (int i = r.i0; i < r.i1; i++, record += kRecord)
      for (int c = 0; c < 3; c++) field[c][f + i] = record[kF + c];
  }

  // The rows of an isolated sphere after its last pass, while its ball is in cache: no other
  // sphere writes its nodes, so its force and velocity there are final. Not when accumulate is to
  // clear the whole field first. (inner_sums, in ib_inner.cpp, runs once per sphere or chunk of
  // rows, far longer than a call: it need not be inlined here.)
  void Coupler::store_sphere(std::size_t s)
  {
    if (!field_cleared_ || grid_ == nullptr) return;
    double *field[3] = {grid_->force_field(0), grid_->force_field(1), grid_->force_field(2)};
    for (std::size_t n = first_row_[s]; n < first_row_[s + 1]; n++)
      store_row(rows_[sphere_rows_[n]], field);
    inner_sums(sphere_rows_.data() + first_row_[s], first_row_[s + 1] - first_row_[s]);
    stored_[s] = 1;
  }

  // the lines of the force field that store_sphere(s) writes, requested before the passes that
  // precede it (they take far longer than the requests)
  void Coupler::prefetch_sphere(std::size_t s) const
  {
    if (!field_cleared_ || grid_ == nullptr) return;
    for (std::size_t n = first_row_[s]; n < first_row_[s + 1]; n++) {
      const Row &r = rows_[sphere_rows_[n]];
      const std::size_t f = findex(r.i0, r.j, r.k);
      for (int c = 0; c < 3; c++) {
        const double *first = grid_->force_field(c) + f;
        __builtin_prefetch(first, 1);
        __builtin_prefetch(first + (r.i1 - r.i0) - 1, 1);
      }
    }
  }

  // a pass after the last regular one changes what store_sphere stored: accumulate stores it again
  void Coupler::unstore_spheres()
  {
    for (std::size_t s = 0; s < stored_.size(); s++) {
      if (!stored_[s]) continue;
      for (int e = kInnerMomentum; e <= kInnerVolume; e++) sums_[kSums * s + e] = ExactSum();
      stored_[s] = 0;
    }
  }

  // The force density spread this step into the block's force field at the nodes of the balls,
  // the rows flagged, and the inner-fluid sums of the same rows while their records are in cache;
  // then the nodes of the last step's rows that no ball of this step loaded (their claim is of an
  // older step) cleared, while those lines are in cache, and the rows no longer forced unflagged.
  // A field read from a restart file, or the first step: cleared whole first.
  void Coupler::store_force(LB::FluidBlock &grid)
  {
    double *field[3] = {grid.force_field(0), grid.force_field(1), grid.force_field(2)};
    unsigned char *flags = grid.forced_rows();
    const std::size_t ny = n_[1];
    if (!field_cleared_) {
      for (int c = 0; c < 3; c++) std::fill(field[c], field[c] + grid.nodes(), 0.0);
      std::fill(flags, flags + ny * n_[2], 0);
      field_cleared_ = true;
      previous_rows_.clear();
    }
    for (const Row &r : previous_rows_) flags[r.j + ny * r.k] = 0;
    for (const Row &r : rows_) flags[r.j + ny * r.k] = 1;
    // the rows of the spheres whose passes did not store them (store_sphere)
    constexpr std::size_t kAhead = 2;    // rows prefetched ahead
    auto pending = [&](std::size_t n) {
      return !stored_[boxes_[rows_[n].box].sphere];
    };
    constexpr std::size_t kChunk = 32;
    chunk_.clear();
    for (std::size_t n = 0; n < rows_.size(); n++) {
      if (!pending(n)) continue;
      if (n + kAhead < rows_.size() && pending(n + kAhead)) {
        const Row &next = rows_[n + kAhead];
        const std::size_t f = findex(next.i0, next.j, next.k);
        for (int c = 0; c < 3; c++) {
          __builtin_prefetch(field[c] + f, 1);
          __builtin_prefetch(field[c] + f + (next.i1 - next.i0) - 1, 1);
        }
      }
      store_row(rows_[n], field);
      // their inner sums some rows at a time, while their records are in cache
      chunk_.push_back(n);
      if (chunk_.size() == kChunk) inner_sums(chunk_.data(), chunk_.size()), chunk_.clear();
    }
    if (!chunk_.empty()) inner_sums(chunk_.data(), chunk_.size()), chunk_.clear();
    const std::uint32_t stamp = stamp_ << kClaimBits;
    for (const Row &r : previous_rows_) {
      const std::size_t f = findex(0, r.j, r.k);
      const std::uint32_t *claim = &claim_[windex(r.i0, r.j, r.k)];
      for (int i = r.i0; i < r.i1; i++, claim++)
        if ((*claim & ~kClaimMask) != stamp)
          for (int c = 0; c < 3; c++) field[c][f + i] = 0.0;
    }
    previous_rows_ = rows_;
  }

  void Coupler::accumulate()
  {
    // the force field and the inner-fluid sums, row by row
    if (grid_ && (!field_cleared_ || !rows_.empty() || !previous_rows_.empty()))
      store_force(*grid_);
    for (const Marker &mk : markers_) {
      if (!mk.home) continue;
      double f[3], t[3];
      for (int d = 0; d < 3; d++) f[d] = -mk.force[d] * mk.dv;
      cross(mk.r, f, t);
      ExactSum *s = &sums_[kSums * mk.sphere];
      for (int d = 0; d < 3; d++) {
        s[kMarkerForce + d].add(f[d]);
        s[kMarkerTorque + d].add(t[d]);
      }
    }
  }

}    // namespace IB
}    // namespace WETLB
