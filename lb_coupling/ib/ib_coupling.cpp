/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling of spheres to a D3Q19 block
------------------------------------------------------------------------- */

#include "ib_coupling.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace WETLB {
namespace IB {

  namespace {
    constexpr double kPi = 3.14159265358979323846;
    constexpr std::uint32_t kClaimMask = (1u << 24) - 1;    // the sphere of a claim
    // the inner-fluid sums take the nodes within R + kHalfDiagonal + kInnerMargin of the centre:
    // every node with alpha > 0, whatever the rounding of the local centre (a ball's rows hold them)
    constexpr double kInnerMargin = 1e-6;
    typedef double Lanes4 __attribute__((vector_size(4 * sizeof(double))));

    void cross(const double a[3], const double b[3], double out[3])
    {
      out[0] = a[1] * b[2] - a[2] * b[1];
      out[1] = a[2] * b[0] - a[0] * b[2];
      out[2] = a[0] * b[1] - a[1] * b[0];
    }
  }    // namespace

  Coupler::Coupler(const int global_n[3], const bool periodic[3], const int lo[3], const int n[3],
                   const CouplingOptions &options) :
      options_(options)
  {
    halo_ = options.kernel == DeltaKernel::Roma3 ? 2 : 3;
    points_ = options.kernel == DeltaKernel::Roma3 ? 3 : 4;
    for (int d = 0; d < 3; d++) {
      global_[d] = global_n[d];
      periodic_[d] = periodic[d];
      lo_[d] = lo[d];
      n_[d] = n[d];
      wn_[d] = n[d] + 2 * halo_;
    }
    const std::size_t size = static_cast<std::size_t>(wn_[0]) * wn_[1] * wn_[2];
    if (size > max_window_nodes())
      throw std::length_error("IB::Coupler: the velocity window of the block exceeds " +
                              std::to_string(max_window_nodes()) + " nodes");
    window_.resize(kRecord * size);
    claim_.assign(size, 0);
    for (std::size_t w = 0; w < size; w++) {
      double *r = &window_[kRecord * w];
      std::fill(r, r + kRecord, 0.0);
      r[kHalfInvRho] = 0.5;
      r[kRho] = 1.0;
    }
  }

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

  bool Coupler::ball_range(const Box &b, double ball, int j, int k, int &i0, int &i1)
  {
    i0 = b.lo[0], i1 = b.hi[0];
    const bool whole =
        !(std::isfinite(b.centre[0]) && std::isfinite(b.centre[1]) && std::isfinite(b.centre[2]));
    if (!whole) {
      const double dy = j + 0.5 - b.centre[1], dz = k + 0.5 - b.centre[2];
      const double left = ball * ball - dy * dy - dz * dz;
      if (left < 0.0) return false;
      const double half = std::sqrt(left);
      i0 = std::max(i0, static_cast<int>(std::floor(b.centre[0] - half - 0.5)));
      i1 = std::min(i1, static_cast<int>(std::ceil(b.centre[0] + half - 0.5)) + 1);
    }
    return i0 < i1;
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

  namespace {
    // the impulsive potential flow of a sphere of radius R whose velocity jumped by dv, at offset d
    // from its centre (r clamped to R inside): (R^3 / 2 r^3) (3 (dv . e_r) e_r - dv)
    void add_dipole(const double d[3], const double dv[3], double radius, double du[3])
    {
      const double r2 = std::max(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], radius * radius);
      const double r = std::sqrt(r2);
      const double scale = 0.5 * radius * radius * radius / (r2 * r);
      const double dvr = (dv[0] * d[0] + dv[1] * d[1] + dv[2] * d[2]) / r2;
      for (int e = 0; e < 3; e++) du[e] += scale * (3.0 * dvr * d[e] - dv[e]);
    }
  }    // namespace

  // node - centre of sphere s for the node at global g, nearest image (global frame: the same bits
  // on any rank)
  void Coupler::offset(const Sphere &s, const long g[3], double d[3]) const
  {
    for (int e = 0; e < 3; e++) {
      d[e] = (g[e] + 0.5) - s.x[e];
      if (periodic_[e]) d[e] -= global_[e] * std::round(d[e] / global_[e]);
    }
  }

  // the flow outside a sphere whose velocity jumped by dv (the dipole of the body radius R +
  // shell and its images in the walls within reach), at offset d from the centre
  void Coupler::impulse_velocity(const Sphere &s, const double d[3], const double dv[3],
                                 double du[3]) const
  {
    for (int e = 0; e < 3; e++) du[e] = 0.0;
    if (options_.impulse_flow != ImpulseFlow::Potential) return;
    const double body = s.radius + options_.impulse_shell;
    add_dipole(d, dv, body, du);
    // images in the walls within reach: the dipole mirrored at the plane, its moment with the
    // normal component reversed, so that the flow through the wall vanishes
    const double reach = options_.impulse_reach * s.radius;
    for (int e = 0; e < 3; e++) {
      if (periodic_[e]) continue;
      for (int side = 0; side < 2; side++) {
        const double wall = side == 0 ? 0.0 : static_cast<double>(global_[e]);
        if (std::fabs(s.x[e] - wall) >= reach) continue;
        double di[3] = {d[0], d[1], d[2]}, dvi[3] = {dv[0], dv[1], dv[2]};
        di[e] = d[e] + 2.0 * (s.x[e] - wall);
        dvi[e] = -dv[e];
        add_dipole(di, dvi, body, du);
      }
    }
  }

  bool Coupler::flows(const Sphere &s, const double *jump) const
  {
    if (options_.impulse_flow == ImpulseFlow::Forced) return false;
    const double dv = std::sqrt(jump[0] * jump[0] + jump[1] * jump[1] + jump[2] * jump[2]);
    const double dw = std::sqrt(jump[3] * jump[3] + jump[4] * jump[4] + jump[5] * jump[5]);
    return dv + s.radius * dw >= options_.impulse_min && dv + s.radius * dw > 0.0;
  }

  void Coupler::impulse_flow(const std::vector<double> &jumps, LB::FluidBlock &grid)
  {
    if (options_.impulse_flow == ImpulseFlow::Forced) return;
    const double shell = options_.impulse_shell;
    for (std::size_t s = 0; s < spheres_.size(); s++) {
      const double *jump = &jumps[6 * s];
      if (!flows(spheres_[s], jump)) continue;
      const Sphere &sp = spheres_[s];
      const double body = sp.radius + shell;
      const double reach = options_.impulse_flow == ImpulseFlow::Potential
          ? std::max(options_.impulse_reach * sp.radius, body + kHalfDiagonal)
          : body + kHalfDiagonal;
      // the spheres whose body (radius + shell) a node within reach may be in: their fluid moves
      // with them, not with this sphere's flow
      std::vector<std::size_t> near;
      for (std::size_t t = 0; t < spheres_.size(); t++) {
        double d[3], r2 = 0.0;
        for (int e = 0; e < 3; e++) {
          d[e] = spheres_[t].x[e] - sp.x[e];
          if (periodic_[e]) d[e] -= global_[e] * std::round(d[e] / global_[e]);
          r2 += d[e] * d[e];
        }
        const double limit = reach + spheres_[t].radius + shell + kHalfDiagonal;
        if (r2 < limit * limit) near.push_back(t);
      }
      // the local nodes within reach: (global index, local index) per dimension, one image each
      std::vector<std::pair<long, int>> nodes[3];
      for (int d = 0; d < 3; d++) {
        const long N = global_[d];
        long a = static_cast<long>(std::floor(sp.x[d] - reach - 0.5));
        long b = static_cast<long>(std::ceil(sp.x[d] + reach - 0.5));
        if (periodic_[d])
          b = std::min(b, a + N - 1);
        else
          a = std::max(a, 0L), b = std::min(b, N - 1);
        for (long g = a; g <= b; g++) {
          const int l = own_index(d, g);
          if (l >= 0) nodes[d].emplace_back(g, l);
        }
      }
      std::vector<double> alpha(near.size()), inner(near.size());
      for (const auto &z : nodes[2])
        for (const auto &y : nodes[1])
          for (const auto &x : nodes[0]) {
            const long g[3] = {x.first, y.first, z.first};
            double d[3];
            offset(sp, g, d);
            const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (r2 > reach * reach) continue;
            // du = alpha_s (dV + dOmega x d) + (1 - sum_t alpha_t) (flow outside), alpha_t the
            // fraction of the node's cell in the body of sphere t (radius + shell)
            double own = 0.0, taken = 0.0;
            for (std::size_t c = 0; c < near.size(); c++) {
              const Sphere &st = spheres_[near[c]];
              double dt[3], minus[3];
              offset(st, g, dt);
              for (int e = 0; e < 3; e++) minus[e] = -dt[e];
              alpha[c] = solid_fraction(minus, st.radius + shell);
              inner[c] = alpha[c] > 0.0 ? solid_fraction(minus, st.radius) : 0.0;
              taken += alpha[c];
              if (near[c] == s) own = alpha[c];
            }
            const double free = std::max(0.0, 1.0 - taken);
            double du[3], rigid[3];
            cross(jump + 3, d, rigid);
            for (int e = 0; e < 3; e++) rigid[e] += jump[e];
            impulse_velocity(sp, d, jump, du);
            for (int e = 0; e < 3; e++) du[e] = own * rigid[e] + free * du[e];
            if (du[0] == 0.0 && du[1] == 0.0 && du[2] == 0.0) continue;
            grid.shift_incoming(x.second, y.second, z.second, du);
            // the window (read by the markers and the inner sums) moves with the populations
            // (outside the balls begin loaded it is not read)
            double *record = &window_[kRecord * windex(x.second, y.second, z.second)];
            for (int e = 0; e < 3; e++) record[kU + e] += du[e];
            // what this changes in the inner integrals of the spheres the node is in
            const double rho = record[kRho];
            const double mom[3] = {rho * du[0], rho * du[1], rho * du[2]};
            for (std::size_t c = 0; c < near.size(); c++) {
              if (inner[c] == 0.0) continue;
              double dt[3], l[3];
              offset(spheres_[near[c]], g, dt);
              cross(dt, mom, l);
              ExactSum *sum = &sums_[kSums * near[c]];
              for (int e = 0; e < 3; e++) {
                sum[kJumpMomentum + e].add(inner[c] * mom[e]);
                sum[kJumpAngular + e].add(inner[c] * l[e]);
              }
            }
          }
    }
  }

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

  // The inner-fluid sums of rows rows_[list[0]] .. rows_[list[n - 1]], each of its own sphere,
  // over the nodes with alpha > 0: integer sums, the same bits in any order and grouping of the
  // rows. The nodes off the run of whole ones (alpha = 1) of all the rows get their fractions in
  // one call, so that it takes several per instruction.
  void Coupler::inner_sums(const std::size_t *list, std::size_t n)
  {
    inner_spans_.clear();
    span_dx_.clear();
    span_whole_.clear();
    for (auto &v : shell_) v.clear();
    for (std::size_t q = 0; q < n; q++) {
      const Row &r = rows_[list[q]];
      const Box &b = boxes_[r.box];
      const Sphere &sp = spheres_[b.sphere];
      InnerSpan span{0, 0, span_dx_.size(), 0.0, 0.0};
      int i1;
      if (ball_range(b, sp.radius + kHalfDiagonal + kInnerMargin, r.j, r.k, span.i0, i1)) {
        span.count = i1 - span.i0;
        // centre - node, nearest image, in y and z for the row
        double dyz[2];
        for (int e = 1; e < 3; e++) {
          dyz[e - 1] = sp.x[e] - ((e == 1 ? lo_[1] + r.j : lo_[2] + r.k) + 0.5);
          if (periodic_[e]) dyz[e - 1] -= global_[e] * std::round(dyz[e - 1] / global_[e]);
        }
        span.dy = dyz[0], span.dz = dyz[1];
        // nodes surely farther than half a cell diagonal inside the surface have alpha = 1 (what
        // solid_fraction returns for them; the margin covers the rounding of its distance): no
        // corner distances, and their volume terms counted, then added as one exact integer term
        const double deep = sp.radius - kHalfDiagonal;
        const double deep2 = deep > 0.0 ? deep * deep * (1.0 - 1e-12) : -1.0;
        const double dyz2 = dyz[0] * dyz[0] + dyz[1] * dyz[1];
        // (x - N round(x / N) is x itself where |x| < N / 2: round gives 0; the test leaves a
        // margin for the rounding of the quotient)
        const double half_period = 0.49 * global_[0];
        for (int i = 0; i < span.count; i++) {
          double dx = sp.x[0] - ((lo_[0] + span.i0 + i) + 0.5);
          if (periodic_[0] && !(std::fabs(dx) < half_period))
            dx -= global_[0] * std::round(dx / global_[0]);
          span_dx_.push_back(dx);
          const bool whole = dx * dx + dyz2 <= deep2;
          span_whole_.push_back(whole);
          if (!whole) {
            shell_[0].push_back(dx);
            shell_[1].push_back(dyz[0]);
            shell_[2].push_back(dyz[1]);
          }
        }
      }
      inner_spans_.push_back(span);
    }
    // the fractions of the shell nodes, one call per run of rows of one sphere (its radius)
    shell_[3].resize(shell_[0].size());
    for (std::size_t q = 0, k = 0; q < n;) {
      const int sphere = boxes_[rows_[list[q]].box].sphere;
      const std::size_t first = k;
      for (; q < n && boxes_[rows_[list[q]].box].sphere == sphere; q++) {
        const InnerSpan &span = inner_spans_[q];
        for (int i = 0; i < span.count; i++) k += !span_whole_[span.node + i];
      }
      solid_fractions(static_cast<int>(k - first), &shell_[0][first], &shell_[1][first],
                      &shell_[2][first], spheres_[sphere].radius, &shell_[3][first]);
    }
    const double *alpha_shell = shell_[3].data();
    for (std::size_t q = 0; q < n; q++) {
      const InnerSpan &span = inner_spans_[q];
      if (span.count == 0) continue;
      const Row &r = rows_[list[q]];
      const int sphere = boxes_[r.box].sphere;
      // the sums in locals (kept in registers), added to the sphere's at the end
      ExactSum acc[7];
      long inside = 0;
      const double *record = &window_[kRecord * windex(span.i0, r.j, r.k)];
      for (int i = 0; i < span.count; i++, record += kRecord) {
        const double d[3] = {span_dx_[span.node + i], span.dy, span.dz};
        const bool whole = span_whole_[span.node + i] != 0;
        const double alpha = whole ? 1.0 : *alpha_shell++;
        if (alpha == 0.0) continue;
        const double rho = record[kRho];
        const double mom[3] = {rho * record[kU], rho * record[kU + 1], rho * record[kU + 2]};
        const double rr[3] = {-d[0], -d[1], -d[2]};
        double l[3];
        cross(rr, mom, l);
        for (int e = 0; e < 3; e++) {
          acc[e].add(alpha * mom[e]);
          acc[3 + e].add(alpha * l[e]);
        }
        if (whole)
          inside++;
        else
          acc[6].add(alpha);
      }
      if (inside > 0) acc[6].add(static_cast<double>(inside));
      ExactSum *sum = &sums_[kSums * sphere];
      for (int e = 0; e < 7; e++) sum[kInnerMomentum + e] += acc[e];
    }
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
  // clear the whole field first.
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

  void sphere_load(const ExactSum *sums, const double *previous, double force[3], double torque[3],
                   double inner[kInnerValues])
  {
    for (int e = 0; e < kInnerValues; e++) inner[e] = sums[kInnerMomentum + e].value();
    double old[6];
    for (int e = 0; e < 6; e++) old[e] = previous ? previous[e] : inner[e];
    if (previous) {
      // what impulse_flow put into this sphere's inner fluid (its own jump, or a neighbour's
      // flow reaching into its cells) is not a hydrodynamic force
      for (int d = 0; d < 3; d++) {
        old[d] += sums[kJumpMomentum + d].value();
        old[3 + d] += sums[kJumpAngular + d].value();
      }
    }
    for (int d = 0; d < 3; d++) {
      force[d] = sums[kMarkerForce + d].value() + (inner[d] - old[d]);
      torque[d] = sums[kMarkerTorque + d].value() + (inner[3 + d] - old[3 + d]);
    }
  }

  void Coupler::loads(std::vector<double> &force, std::vector<double> &torque)
  {
    const std::size_t ns = spheres_.size();
    force.assign(3 * ns, 0.0);
    torque.assign(3 * ns, 0.0);
    for (std::size_t s = 0; s < ns; s++) {
      auto prev = previous_.find(spheres_[s].tag);
      std::vector<double> inner(kInnerValues);
      sphere_load(&sums_[kSums * s], prev == previous_.end() ? nullptr : prev->second.data(),
                  &force[3 * s], &torque[3 * s], inner.data());
      previous_[spheres_[s].tag] = inner;
    }
  }

  std::size_t Coupler::memory_bytes() const
  {
    return (window_.capacity() + span_rho_.capacity() + span_mom_.capacity() + span_dx_.capacity() +
            shell_[0].capacity() + shell_[1].capacity() + shell_[2].capacity() +
            shell_[3].capacity() + stencil_x_.capacity() + stencil_r_.capacity() +
            stencil_w_.capacity()) *
        sizeof(double) +
        stencil_first_.capacity() * sizeof(long) + markers_.capacity() * sizeof(Marker) +
        boxes_.capacity() * sizeof(Box) +
        (rows_.capacity() + previous_rows_.capacity() + sorted_rows_.capacity()) * sizeof(Row) +
        (row_start_.capacity() + first_row_.capacity() + sphere_rows_.capacity() +
         chunk_.capacity()) *
        sizeof(std::size_t) +
        stored_.capacity() + isolated_.capacity() + contained_.capacity() + span_whole_.capacity() +
        claim_.capacity() * sizeof(std::uint32_t) + first_marker_.capacity() * sizeof(std::size_t) +
        spheres_.capacity() * sizeof(Sphere) + sums_.capacity() * sizeof(ExactSum);
  }

  void Coupler::face_range(int dim, int lo[3], int hi[3]) const
  {
    for (int d = 0; d < 3; d++) {
      lo[d] = d < dim ? -halo_ : 0;
      hi[d] = d < dim ? n_[d] + halo_ : n_[d];
    }
  }

  std::size_t Coupler::face_values(int dim) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    std::size_t count = 3 * static_cast<std::size_t>(halo_);
    for (int d = 0; d < 3; d++)
      if (d != dim) count *= hi[d] - lo[d];
    return count;
  }

  void Coupler::pack_face(int dim, int side, double *buffer) const
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? 0 : n_[dim] - halo_;
    hi[dim] = lo[dim] + halo_;
    std::size_t m = 0;
    for (int c = 0; c < 3; c++)
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) buffer[m++] = window_[kRecord * windex(i, j, k) + c];
  }

  void Coupler::unpack_halo(int dim, int side, const double *buffer)
  {
    int lo[3], hi[3];
    face_range(dim, lo, hi);
    lo[dim] = side < 0 ? -halo_ : n_[dim];
    hi[dim] = lo[dim] + halo_;
    std::size_t m = 0;
    for (int c = 0; c < 3; c++)
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) window_[kRecord * windex(i, j, k) + c] = buffer[m++];
  }

  void Coupler::copy_periodic(int dim)
  {
    std::vector<double> buffer(face_values(dim));
    pack_face(dim, +1, buffer.data());
    unpack_halo(dim, -1, buffer.data());
    pack_face(dim, -1, buffer.data());
    unpack_halo(dim, +1, buffer.data());
  }

}    // namespace IB
}    // namespace WETLB
