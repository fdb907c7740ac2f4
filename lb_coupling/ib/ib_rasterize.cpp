/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling, the start of a lattice step (Coupler::begin): the spheres
   rasterized into boxes and rows of the block, u* loaded into the velocity window, the nodes
   claimed by sphere (which spheres are isolated), the halo faces needed, and the markers made.
------------------------------------------------------------------------- */

#include "ib_coupling.h"
#include "ib_coupling_detail.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace WETLB {
namespace IB {

  using detail::cross;
  using detail::kClaimMask;
  using detail::kInnerMargin;

  namespace {
    constexpr double kPi = 3.14159265358979323846;
    typedef double Lanes4 __attribute__((vector_size(4 * sizeof(double))));
  }    // namespace

  // the local nodes within R + kernel support + 1 of the centre, split at periodic images
  void Coupler::add_boxes(int sphere, const Sphere &s)
  {
    std::vector<std::pair<int, int>> ranges[3];
    std::vector<double> shifts[3];    // centre in local coordinates for each range
    const double reach = s.radius + kernel_support(options_.kernel) + 1.0;
    for (int d = 0; d < 3; d++) {
      const long a = static_cast<long>(std::floor(s.x[d] - reach - 0.5));
      const long b = static_cast<long>(std::ceil(s.x[d] + reach - 0.5));    // inclusive
      const long N = global_[d];
      auto clip = [&](long first, long last, long shift) {
        const long f = std::max(first, static_cast<long>(lo_[d]));
        const long l = std::min(last, static_cast<long>(lo_[d] + n_[d] - 1));
        if (f <= l) {
          ranges[d].emplace_back(static_cast<int>(f - lo_[d]), static_cast<int>(l - lo_[d] + 1));
          shifts[d].push_back(s.x[d] + shift * N - lo_[d]);
        }
      };
      if (!periodic_[d])
        clip(std::max(a, 0L), std::min(b, N - 1), 0);
      else if (b - a + 1 >= N)
        // the whole period: one range, no ball to restrict it (NaN centre)
        clip(0, N - 1, 0), shifts[d].back() = NAN;
      else
        for (long k = -2; k <= 2; k++) clip(a + k * N, b + k * N, k);
    }
    for (std::size_t x = 0; x < ranges[0].size(); x++)
      for (std::size_t y = 0; y < ranges[1].size(); y++)
        for (std::size_t z = 0; z < ranges[2].size(); z++)
          boxes_.push_back({sphere,
                            {ranges[0][x].first, ranges[1][y].first, ranges[2][z].first},
                            {ranges[0][x].second, ranges[1][y].second, ranges[2][z].second},
                            {shifts[0][x], shifts[1][y], shifts[2][z]},
                            0.0,
                            0.0});
  }

  // The nodes of box b's row (j, k) that begin loads: those within the kernel's half-width s
  // along every axis of a point of the ball of radius b.reach (a marker's stencil reaches no
  // farther), and those within b.inner of the centre (the cells the sphere touches, for the
  // inner-fluid sums). All of the row if the box has no centre.
  bool Coupler::load_range(const Box &b, double support, int j, int k, int &i0, int &i1)
  {
    i0 = b.lo[0], i1 = b.hi[0];
    const bool whole =
        !(std::isfinite(b.centre[0]) && std::isfinite(b.centre[1]) && std::isfinite(b.centre[2]));
    if (whole) return i0 < i1;
    const double dy = j + 0.5 - b.centre[1], dz = k + 0.5 - b.centre[2];
    double half = -1.0;
    const double left = b.inner * b.inner - dy * dy - dz * dz;
    if (left >= 0.0) half = std::sqrt(left);
    const double ey = std::max(std::fabs(dy) - support, 0.0);
    const double ez = std::max(std::fabs(dz) - support, 0.0);
    const double stencil = b.reach * b.reach - ey * ey - ez * ez;
    if (stencil >= 0.0) half = std::max(half, support + std::sqrt(stencil));
    if (half < 0.0) return false;
    i0 = std::max(i0, static_cast<int>(std::floor(b.centre[0] - half - 0.5)));
    i1 = std::min(i1, static_cast<int>(std::ceil(b.centre[0] + half - 0.5)) + 1);
    return i0 < i1;
  }

  void Coupler::begin(const std::vector<Sphere> &spheres, LB::FluidBlock &grid,
                      const double force_ext[3])
  {
    grid.enable_force_field();
    grid_ = &grid;
    // the force field keeps the last step's force until accumulate stores this step's (store_force)

    spheres_ = spheres;
    boxes_.clear();
    markers_.clear();
    sums_.assign(kSums * spheres.size(), ExactSum());
    std::vector<char> relevant(spheres.size(), 0);
    for (std::size_t s = 0; s < spheres.size(); s++) {
      const std::size_t before = boxes_.size();
      add_boxes(static_cast<int>(s), spheres[s]);
      relevant[s] = boxes_.size() > before;
    }
    // The faces whose halo a stencil may read: a sphere within reach = R + support + halo + 1 of
    // the face, along d of its plane and along each other dimension of the block's extent there.
    // Both neighbours across the face test the same plane (its global index reduced to the period)
    // and the same extents (a brick grid's neighbours across a face share the others), and both
    // hold every sphere that passes (their owned and ghost spheres, the ghost cutoff covering the
    // reach), so they decide alike: an exchange one side left out would deadlock the other.
    for (int d = 0; d < 3; d++)
      for (int side = 0; side < 2; side++) {
        long plane = lo_[d] + (side == 0 ? 0 : n_[d]);
        if (periodic_[d]) plane %= global_[d];
        bool needed = false;
        for (const Sphere &sp : spheres) {
          const double reach = sp.radius + kernel_support(options_.kernel) + halo_ + 1.0;
          bool near = true;
          for (int e = 0; e < 3 && near; e++) {
            // distance along e from the face's extent (the plane along d), the nearest image
            const double from = e == d ? static_cast<double>(plane) : static_cast<double>(lo_[e]);
            const double to = e == d ? from : static_cast<double>(lo_[e] + n_[e]);
            double dist = sp.x[e] < from ? from - sp.x[e] : (sp.x[e] > to ? sp.x[e] - to : 0.0);
            if (periodic_[e]) {
              const double centre = 0.5 * (from + to), half = 0.5 * (to - from);
              double off = sp.x[e] - centre;
              off -= global_[e] * std::round(off / global_[e]);
              dist = std::max(0.0, std::fabs(off) - half);
            }
            near = dist < reach;
          }
          if (near) {
            needed = true;
            break;
          }
        }
        face_needed_[d][side] = needed;
      }

    // the rows of the balls: the nodes that any kernel of a box's markers reaches (within the
    // half-width w along each axis of the marker sphere R - r_d) or any cell inside the sphere
    // touches (load_range)
    rows_.clear();
    const double support = kernel_support(options_.kernel);
    for (std::size_t bi = 0; bi < boxes_.size(); bi++) {
      Box &b = boxes_[bi];
      const Sphere &sp = spheres[b.sphere];
      b.reach = sp.radius - options_.retraction_of(sp.radius) + 1e-9;
      b.inner = sp.radius + kHalfDiagonal + kInnerMargin + 1e-9;
      for (int k = b.lo[2]; k < b.hi[2]; k++)
        for (int j = b.lo[1]; j < b.hi[1]; j++) {
          int i0, i1;
          if (load_range(b, support, j, k, i0, i1))
            rows_.push_back({static_cast<int>(bi), j, k, i0, i1});
        }
    }
    // in memory order (planes, then rows, then along the row): the 19 population streams, the
    // window and the force field are then read and written forwards, as the hardware prefetchers
    // follow them (every use of rows_ below is independent of their order). A counting sort by
    // (k, j): the rows of one (j, k) stay in the order of their boxes.
    {
      const std::size_t ny = n_[1], keys = ny * n_[2];
      row_start_.assign(keys + 1, 0);
      for (const Row &r : rows_) row_start_[r.j + ny * r.k + 1]++;
      for (std::size_t key = 0; key < keys; key++) row_start_[key + 1] += row_start_[key];
      sorted_rows_.resize(rows_.size());
      for (const Row &r : rows_) sorted_rows_[row_start_[r.j + ny * r.k]++] = r;
      rows_.swap(sorted_rows_);
    }
    // the rows of each sphere (in memory order), for store_sphere
    first_row_.assign(spheres.size() + 1, 0);
    for (const Row &r : rows_) first_row_[boxes_[r.box].sphere + 1]++;
    for (std::size_t sp = 0; sp < spheres.size(); sp++) first_row_[sp + 1] += first_row_[sp];
    sphere_rows_.resize(rows_.size());
    {
      std::vector<std::size_t> next(first_row_.begin(), first_row_.end() - 1);
      for (std::size_t n = 0; n < rows_.size(); n++)
        sphere_rows_[next[boxes_[rows_[n].box].sphere]++] = n;
    }
    stored_.assign(spheres.size(), 0);
    // u* from the streamed populations at the nodes of the rows (a row that meets a ball can get
    // a force, and the kernel reads the field there), the force lanes of the records cleared for
    // the spreading; the populations and records of the rows ahead prefetched (short rows of 19
    // streams).
    // Each node claimed by the sphere whose ball loads it: a node claimed twice in a step makes
    // both spheres not isolated.
    isolated_.assign(spheres.size(), 1);
    stamp_ = (stamp_ + 1) & 0xffu;
    const std::uint32_t stamp = stamp_ << kClaimBits;
    // more spheres than a claim can name: none counts as isolated
    if (spheres.size() > kClaimMask) std::fill(isolated_.begin(), isolated_.end(), 0);
    // lanes 0 .. 2: F_ext / 2 (exact), lane 3: the 1 / 2 of 1 / (2 rho)
    const Lanes4 half_force = {0.5 * force_ext[0], 0.5 * force_ext[1], 0.5 * force_ext[2], 0.5};
    constexpr std::size_t kAhead = 2;    // rows prefetched ahead
    for (std::size_t r = 0; r < std::min(kAhead, rows_.size()); r++)
      grid.prefetch_incoming_span(rows_[r].i0, rows_[r].i1, rows_[r].j, rows_[r].k);
    for (std::size_t r = 0; r < rows_.size(); r++) {
      if (r + kAhead < rows_.size()) {
        const Row &next = rows_[r + kAhead];
        grid.prefetch_incoming_span(next.i0, next.i1, next.j, next.k);
        const std::size_t wn = windex(next.i0, next.j, next.k);
        for (int i = 0; i < next.i1 - next.i0; i++)
          __builtin_prefetch(&window_[kRecord * (wn + i)], 1);    // for writing
        __builtin_prefetch(&claim_[wn], 1);
      }
      const Row &row = rows_[r];
      const int i0 = row.i0, i1 = row.i1, j = row.j, k = row.k, sphere = boxes_[row.box].sphere;
      const std::uint32_t mine = stamp | (static_cast<std::uint32_t>(sphere) & kClaimMask);
      const int count = i1 - i0;
      span_rho_.resize(count);
      // one spare value: the last node's momentum is read as four lanes (the fourth replaced)
      span_mom_.resize(3 * count + 1);
      grid.incoming_moments_span(i0, i1, j, k, span_rho_.data(), span_mom_.data());
      const std::size_t w0 = windex(i0, j, k);
      std::uint32_t *claim = &claim_[w0];
      for (int i = 0; i < count; i++) {
        if ((claim[i] & ~kClaimMask) == stamp && claim[i] != mine)
          isolated_[sphere] = isolated_[claim[i] & kClaimMask] = 0;
        claim[i] = mine;
      }
      // the record of a node as two 4-lane vectors: {(m + F_ext / 2) / rho, 1 / (2 rho)} by one
      // division of lanes (each lane the division of the scalar form, so the same bits), and
      // {0, 0, 0, rho} (Lane)
      double *record = &window_[kRecord * w0];
      for (int i = 0; i < count; i++, record += kRecord) {
        const double rho = span_rho_[i];
        Lanes4 m;
        std::memcpy(&m, &span_mom_[3 * i], sizeof m);
        m[3] = 0.0;
        const Lanes4 top = (m + half_force) / rho;
        const Lanes4 bottom = {0.0, 0.0, 0.0, rho};
        std::memcpy(record + kU, &top, sizeof top);
        std::memcpy(record + kF, &bottom, sizeof bottom);
      }
    }

    if (points_ == 3)
      make_markers<3>(relevant);
    else
      make_markers<4>(relevant);
    pass_ = 0;
    slip_contained_ = 0.0;
  }

  namespace {
    // std::lround(x) (halves away from zero) without the library call, for |x| < 2^62
    inline long round_half_away(double x)
    {
      const long t = static_cast<long>(x);               // toward zero, exact
      const double frac = x - static_cast<double>(t);    // exact
      return t + (frac >= 0.5 ? 1 : 0) - (frac <= -0.5 ? 1 : 0);
    }
  }    // namespace

  // the markers whose stencil touches a local node, in the order of the spheres and of their
  // unit markers
  // (make_markers<3> and <4> are instantiated by begin's calls above)
  template <int P> void Coupler::make_markers(const std::vector<char> &relevant)
  {
    const int stride[3] = {kRecord, kRecord * wn_[0], kRecord * wn_[0] * wn_[1]};
    first_marker_.assign(spheres_.size() + 1, 0);
    contained_.assign(spheres_.size(), 0);
    constexpr unsigned kFull = (1u << P) - 1;
    for (std::size_t s = 0; s < spheres_.size(); s++) {
      first_marker_[s] = markers_.size();
      if (!relevant[s]) continue;
      bool contained = isolated_[s] != 0;
      const Sphere &sp = spheres_[s];
      const double rd = options_.retraction_of(sp.radius);
      const double rm = sp.radius - rd;
      const int count = marker_count(sp.radius, 1.0, rd);
      const double dv = 4.0 * kPi * rm * rm / count;
      auto found = directions_.find(count);
      if (found == directions_.end())
        found = directions_.emplace(count, unit_sphere_markers(count)).first;
      const std::vector<Point> &dirs = found->second;
      // the markers' positions, first stencil points, and the kernel weights of all their
      // stencils at once (phi_lanes, several per instruction)
      stencil_x_.resize(3 * count);
      stencil_first_.resize(3 * count);
      stencil_r_.resize(3 * P * count);
      stencil_w_.resize(3 * P * count);
      // (the offsets from the centre first, then the positions, as two loops: the sum not
      // contracted with the product into one rounding, as the markers' r are stored)
      for (int m = 0; m < count; m++)
        for (int d = 0; d < 3; d++) stencil_x_[3 * m + d] = rm * dirs[m][d];
      for (int m = 0; m < count; m++)
        for (int d = 0; d < 3; d++) {
          const double x = sp.x[d] + stencil_x_[3 * m + d];
          const long g0 = options_.kernel == DeltaKernel::Roma3
              ? round_half_away(x - 0.5) - 1
              : static_cast<long>(std::floor(x - 0.5)) - 1;
          stencil_x_[3 * m + d] = x;
          stencil_first_[3 * m + d] = g0;
          for (int p = 0; p < P; p++) stencil_r_[P * (3 * m + d) + p] = x - ((g0 + p) + 0.5);
        }
      phi_lanes(options_.kernel, 3 * P * count, stencil_r_.data(), stencil_w_.data());
      for (int m = 0; m < count; m++) {
        if (markers_.size() == markers_.capacity()) markers_.reserve(2 * markers_.size() + 64);
        markers_.emplace_back();
        Marker &mk = markers_.back();
        bool touches = true, home = true, full = true;
        const double *x = &stencil_x_[3 * m];
        for (int d = 0; d < 3; d++) mk.r[d] = rm * dirs[m][d];
        for (int d = 0; d < 3 && touches; d++) {
          const long g0 = stencil_first_[3 * m + d];
          bool any = false;
          unsigned wmask = 0, omask = 0;
          for (int p = 0; p < P; p++) {
            const long g = g0 + p;
            const double w = stencil_w_[P * (3 * m + d) + p];
            const int wi = window_index(d, g), oi = own_index(d, g);
            mk.weight[d][p] = w;
            mk.window[d][p] = wi >= 0 ? wi * stride[d] : 0;
            mk.own[d][p] = oi >= 0 ? (oi + halo_) * stride[d] : 0;
            if (wi >= 0) wmask |= 1u << p;
            if (oi >= 0) omask |= 1u << p;
            any |= oi >= 0 && w != 0.0;
          }
          for (int p = P; p < 4; p++) {
            mk.weight[d][p] = 0.0;
            mk.window[d][p] = mk.own[d][p] = 0;
          }
          mk.wmask[d] = static_cast<unsigned char>(wmask);
          mk.omask[d] = static_cast<unsigned char>(omask);
          contained &= wmask == kFull && omask == kFull;
          for (int p = 0; p < P; p++) contained &= mk.window[d][p] == mk.own[d][p];
          touches = any;
          home &= own_index(d, static_cast<long>(std::floor(x[d]))) >= 0;
          full &= wmask == kFull && omask == kFull;
        }
        if (!touches) {
          markers_.pop_back();
          continue;
        }
        mk.sphere = static_cast<int>(s);
        mk.dv = dv;
        mk.home = home;
        mk.full = full;
        double wr[3];
        cross(sp.omega, mk.r, wr);
        for (int d = 0; d < 3; d++) {
          mk.ub[d] = sp.v[d] + wr[d];
          mk.force[d] = mk.dforce[d] = 0.0;
        }
        mk.dforce[3] = 0.0;
      }
      // (a marker whose stencil has no own node was dropped: its stencil may read the halo)
      contained_[s] =
          contained && markers_.size() - first_marker_[s] == static_cast<std::size_t>(count);
    }
    first_marker_[spheres_.size()] = markers_.size();
  }

}    // namespace IB
}    // namespace WETLB
