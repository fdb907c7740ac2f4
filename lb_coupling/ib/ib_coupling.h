/* -*- c++ -*- ----------------------------------------------------------
   WETLB - resolved immersed-boundary coupling of spheres to a D3Q19 block: direct forcing with
   multi-direct-forcing iterations, retracted markers, and the inner-fluid correction of the force and
   torque. Lattice units throughout (dx = 1, dt_lb = 1, reference density 1). Pure physics: no LAMMPS
   or MPI header; the caller exchanges the velocity halo and reduces the sums.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_COUPLING_H
#define WETLB_IB_COUPLING_H

#include "delta_kernel.h"
#include "exact_sum.h"
#include "fluid_grid.h"
#include "halo_exchange.h"
#include "markers.h"
#include "retraction.h"

#include <cstdint>
#include <map>
#include <vector>

namespace WETLB {
namespace IB {

  // A sphere in lattice units: centre x in the global lattice frame (node g sits at g + 1/2), velocity
  // per lattice step, angular velocity per lattice step, radius in dx. Each rank gives the spheres
  // that reach its block (at least), once each, ordered by tag, with the same values on every rank
  // that holds them.
  struct Sphere {
    long tag;
    double x[3], v[3], omega[3], radius;
  };

  // What the fluid near a sphere does when the collision law changes the sphere's velocity by an
  // impulse (see Coupler::impulse_flow):
  enum class ImpulseFlow {
    Forced,      // nothing at once: the direct forcing turns the fluid around over the next steps,
                 // and the sphere pays for the inner fluid and a kernel-wide shell (the old scheme)
    Rigid,       // the fluid inside the sphere takes the rigid-body jump at once, at no cost
    Potential    // and the fluid outside the impulsive potential flow (a dipole, imaged in walls)
  };

  struct CouplingOptions {
    DeltaKernel kernel = DeltaKernel::Roma3;
    int iterations = 2;    // direct-forcing passes per lattice step (Breugem 2012)
    // markers at radius R - r_d, r_d = retraction + retraction_slope / d (dx; d in dx): a fixed
    // retraction (slope 0) or the calibrated one (retraction.h)
    double retraction = 0.3;
    double retraction_slope = 0.0;
    // the calibrated retraction blended towards the inertial one by the sphere Reynolds number
    // reynolds + reynolds_per_diameter * d (retraction.h, blended_retraction): one Re for every
    // sphere, or one velocity scale; both 0: as measured in Stokes flow
    double reynolds = 0.0;
    double reynolds_per_diameter = 0.0;
    double retraction_of(double radius) const
    {
      const double stokes = retraction + retraction_slope / (2.0 * radius);
      const double re = reynolds + reynolds_per_diameter * 2.0 * radius;
      if (!(re > 0.0)) return stokes;
      return blended_retraction(stokes, re, 2.0 * radius);
    }
    ImpulseFlow impulse_flow = ImpulseFlow::Potential;
    double impulse_reach = 3.0;    // the potential flow is set out to this many radii
    double impulse_shell = 1.0;    // the rigid jump reaches this far (dx) outside the surface
    // jumps with |dV| + R |dOmega| below this (lattice velocity) are left to the forcing (Forced):
    // the small plastic impulses of resting contact, every step, at no cost
    double impulse_min = 1e-3;
  };

  // Per-sphere sums that the caller reduces over ranks (exactly, see ExactSum), in this order:
  enum SumIndex {
    kMarkerForce = 0,      // - sum_m F_m dV_m            (3)
    kMarkerTorque = 3,     // - sum_m r_m x F_m dV_m      (3)
    kInnerMomentum = 6,    // sum_nodes alpha rho u       (3)
    kInnerAngular = 9,     // sum_nodes alpha d x rho u   (3)
    kInnerVolume = 12,     // sum_nodes alpha             (1)
    kJumpMomentum = 13,    // sum_nodes alpha rho du of impulse_flow   (3)
    kJumpAngular = 16,     // sum_nodes alpha d x rho du               (3)
    kSums = 19
  };

  // Inner integrals of a sphere kept from one lattice step to the next: momentum (3), angular
  // momentum (3) and volume (1) of the fluid inside it (kInnerMomentum .. kInnerVolume).
  constexpr int kInnerValues = 7;

  // Force and torque of one sphere (lattice units) from its complete sums (kSums, reduced over
  // every rank that holds a part of it): force = -sum F_m dV_m + d/dt sum alpha rho u, torque alike
  // (the inner-fluid correction). previous: the inner integrals of the last lattice step, nullptr
  // for a sphere seen for the first time (no inner-fluid term); inner gets this step's.
  // The inner-fluid term counts every change of the inner fluid's momentum except what
  // impulse_flow put there (kJumpMomentum, kJumpAngular): a jump the forcing is left to
  // (ImpulseFlow::Forced, or below impulse_min) reaches the inner fluid through the markers,
  // whose force and the inner change then cancel, so the sphere is not charged for turning its
  // own inner fluid around. Shifting the last inner integral by V dU for such jumps as well
  // would charge them twice (a sphere resting on a wall would feel rho_f V times its free
  // acceleration, a feedback that drives its load towards -m g).
  void sphere_load(const ExactSum *sums, const double *previous, double force[3], double torque[3],
                   double inner[kInnerValues]);

  // One step of the coupling (Uhlmann 2005, Breugem 2012, in lattice-Boltzmann form):
  //  begin:      u*(x) = (sum_q c_q f_q + F_ext / 2) / rho at the nodes near the spheres, from the
  //              streamed populations (FluidBlock::incoming_moments); the force field still
  //              holds the last step's force (accumulate replaces it).
  //  iterate:    (repeated) U_m = sum_x u(x) delta(x - X_m) at each marker; dF_m = 2 (U_b - U_m)
  //              with U_b = V + Omega x r_m the rigid-body velocity of the surface, since the Guo
  //              scheme's velocity is u = u* + F / (2 rho); F_m += dF_m; the node force density
  //              f(x) += sum_m dF_m delta(x - X_m) dV_m is summed in the velocity window, and
  //              u(x) += f / (2 rho) prepares the next pass. Between passes the caller exchanges the
  //              velocity halo (pack_face / unpack_halo / copy_periodic, width halo(), only the
  //              faces with face_needed).
  //  accumulate: f(x) into the block's force field (the last step's nodes no ball holds now
  //              cleared, the forced rows flagged); the sums above over the markers homed here
  //              (the nearest node is local) and the local nodes, with the solid volume fraction
  //              alpha of each node's cell from the signed distance at its 8 corners (the
  //              level-set estimate of Kempe & Froehlich 2012). An isolated sphere's rows (no
  //              other ball shares a node with its ball) are stored, and their inner sums taken,
  //              by its last pass while they are in cache; accumulate does the others.
  //  loads:      after the reduction, force = -sum F_m dV_m + d/dt sum alpha rho u and torque alike
  //              (the inner-fluid correction: the fluid inside the sphere keeps its own momentum, which
  //              makes density ratios down to 1 stable).
  // Every rank that holds a sphere computes the markers that touch its nodes in the same order, from
  // the same data: the force field, and after the exact reduction the loads, are the same bits on
  // any decomposition.
  class Coupler {
   public:
    // One record of the velocity window per node, 8 doubles (a cache line): what a pass reads and
    // writes at a node together, u* and 1 / (2 rho) for the interpolation and the velocity update,
    // the force density spread this step, and rho. Spreading adds w dF to lanes 4 .. 6 and
    // w dF / (2 rho) to lanes 0 .. 2 as 4-lane vectors, dF's fourth lane zero: lanes 3 and 7 are
    // unchanged (x + 0 = x).
    enum Lane { kU = 0, kHalfInvRho = 3, kF = 4, kRho = 7, kRecord = 8 };
    // global_n: lattice size; lo, n: the nodes this block owns (global index lo .. lo + n - 1)
    Coupler(const int global_n[3], const bool periodic[3], const int lo[3], const int n[3],
            const CouplingOptions &options);

    // largest block (halo of the window included) a coupler takes: the passes address the window
    // with int offsets
    static constexpr std::size_t max_window_nodes() { return 0x7fffffff / kRecord; }

    // halo width of the velocity window: a marker whose stencil touches a local node reads nodes up
    // to this far outside (2 for Roma3, 3 for Peskin4)
    int halo() const { return halo_; }

    void begin(const std::vector<Sphere> &spheres, LB::FluidBlock &grid, const double force_ext[3]);
    // The impulsive flow of the collision law's jumps (6 per sphere in the order of begin's list:
    // velocity and angular velocity changes since the last step that were not hydrodynamic, lattice
    // units), after begin and before iterate. A sphere whose velocity jumps by dV in a liquid sets
    // the liquid into the impulsive potential flow of the new velocity at once (Lamb 1932, Sec. 92;
    // the liquid's share of the impulse, its added mass, is inside the measured e of the law). With
    // ImpulseFlow::Potential the streamed populations at the nodes near the sphere get, at fixed
    // density (FluidBlock::shift_incoming),
    //   du = dV + dOmega x d                                  inside (node centre at d, |d| < R)
    //   du = (R^3 / 2 r^3) (3 (dV . e_r) e_r - dV)            outside, out to impulse_reach R,
    // plus the mirror image of the dipole in every wall within reach (zero normal flow there),
    // blended by the node's solid fraction alpha. The dipole carries no momentum over a sphere
    // around the centre; the inner part is the inner fluid of the correction, whose change here
    // is excluded from the d/dt term of loads. The direct forcing then has only the tangential
    // slip of the surface left to correct instead of the whole inner fluid and a kernel-wide
    // shell, which took back up to half the law's rebound within a lattice step.
    void impulse_flow(const std::vector<double> &jumps, LB::FluidBlock &grid);
    // one direct-forcing pass; called options.iterations times a step (with the window halo
    // exchanged before each), or more (a sphere then gets one pass per call)
    void iterate(LB::FluidBlock &grid);
    void accumulate();
    // per-sphere sums, kSums per sphere in the order of the list given to begin
    std::vector<ExactSum> &sums() { return sums_; }
    // force and torque of each sphere of begin's list (lattice units) from the reduced sums
    // (sphere_load), remembering each sphere's inner integrals by tag for the next step: for a
    // caller that reduces every sphere's sums on every rank (the unit tests, the kernel benchmark);
    // fix lb/ibm calls sphere_load for the spheres a rank owns, their state in per-atom arrays.
    void loads(std::vector<double> &force, std::vector<double> &torque);

    // velocity window halo exchange: faces of halo() layers, x then y then z (a face spans the
    // halos of the dimensions before it)
    std::size_t face_values(int dim) const;
    void pack_face(int dim, int side, double *buffer) const;
    void unpack_halo(int dim, int side, const double *buffer);
    void copy_periodic(int dim);
    // whether the halo across face (dim, side) may be read this step: some sphere (of begin's
    // list) comes within reach of the face's plane. Both neighbours decide the same from the same
    // spheres and plane, so the exchange of a face no stencil reads can be left out on both sides.
    bool face_needed(int dim, int side) const { return face_needed_[dim][side < 0 ? 0 : 1]; }

    // largest |U_b - U_m| over the local markers at the start of their last pass (lattice velocity)
    double last_slip() const { return slip_; }
    // markers whose stencil touches a local node (this step)
    std::size_t markers() const { return markers_.size(); }
    // bytes held: the velocity window and its density fields, the markers and boxes of the step
    std::size_t memory_bytes() const;

   private:
    struct Box {
      int sphere;
      int lo[3], hi[3];    // local own nodes, hi exclusive
      double centre[3];    // the sphere's centre in local node coordinates (this image)
      // begin loads the nodes within the kernel's half-width (per axis) of the ball of radius
      // reach (R - r_d: the markers) and within inner of the centre (load_range)
      double reach, inner;
    };
    // A marker as the passes read it: the kernel weights per dimension, and per dimension the
    // node offsets (in window records, stride of the dimension included) of the points it
    // interpolates from (window, from the first halo layer) and spreads to (its own nodes),
    // with a bit per point in wmask / omask where there is such a node (none beyond a wall, no
    // own node outside the block).
    struct Marker {
      double dforce[4];       // this pass (the fourth lane zero: see Record)
      double ub[3];           // rigid-body velocity of the surface
      double force[3];        // accumulated force density
      double weight[3][4];    // kernel weights per dimension
      int window[3][4];       // window record offset per dimension
      int own[3][4];          // record offset of the own node per dimension
      unsigned char wmask[3], omask[3];
      bool home;
      bool full;    // every mask full: a node at every point of both stencils
      int sphere;
      double dv;      // volume of the marker, 4 pi (R - r_d)^2 / N_m
      double r[3];    // offset from the centre
    };
    // a row of a box's ball: nodes i0 .. i1 - 1 of row (j, k)
    struct Row {
      int box, j, k, i0, i1;
    };

    CouplingOptions options_;
    int global_[3], lo_[3], n_[3], halo_, points_;
    bool periodic_[3];
    int wn_[3];                     // window size per dimension
    std::vector<double> window_;    // window records (Lane), kRecord per node
    std::vector<Box> boxes_;
    // the balls' rows of this step, and those whose force the field holds (the last step's)
    std::vector<Row> rows_, previous_rows_;
    std::vector<Row> sorted_rows_;          // begin's scratch for the counting sort
    std::vector<std::size_t> row_start_;    // of rows_ by (j, k)
    std::vector<Marker> markers_;
    std::vector<Sphere> spheres_;
    std::vector<ExactSum> sums_;
    std::vector<double> span_rho_, span_mom_;
    // inner_sums' scratch: per node the x offset and whether alpha = 1, the shell nodes' x, y, z
    // offsets and fractions, per row its span; store_force's rows for it
    std::vector<double> span_dx_, shell_[4];
    std::vector<char> span_whole_;
    struct InnerSpan {
      int i0, count;       // the row's nodes in the inner ball
      std::size_t node;    // the first of them in span_dx_ / span_whole_
      double dy, dz;       // centre - node in y and z
    };
    std::vector<InnerSpan> inner_spans_;
    std::vector<std::size_t> chunk_;
    // make_markers' scratch: per marker and dimension the position and first stencil point, per
    // stencil point the offset and the kernel weight
    std::vector<double> stencil_x_, stencil_r_, stencil_w_;
    std::vector<long> stencil_first_;
    std::map<int, std::vector<Point>> directions_;    // unit markers by count
    std::map<long, std::vector<double>> previous_;
    double slip_ = 0.0;
    bool field_cleared_ = false;    // the block's force field was cleared once (then per ball)
    // per sphere: its markers first_marker_[s] .. first_marker_[s + 1] - 1, and whether no other
    // sphere's ball shares a local node with its ball (then a pass interpolates and spreads its
    // markers in one go, while they are in cache)
    std::vector<std::size_t> first_marker_;
    std::vector<char> isolated_;
    // per sphere: isolated, and every stencil point of its markers an own node of the block (no
    // halo read, no periodic image): no other sphere and no halo exchange changes what its passes
    // read, so the first call of iterate runs all its passes in a row while its ball is in cache
    std::vector<char> contained_;
    // per sphere: its rows rows_[sphere_rows_[first_row_[s]]] .. (first_row_[s + 1] excluded),
    // and whether its passes stored them already (store_sphere)
    std::vector<std::size_t> first_row_, sphere_rows_;
    std::vector<char> stored_;
    int pass_ = 0;                   // calls of iterate since begin
    double slip_contained_ = 0.0;    // squared slip of the contained spheres' last pass
    // per window node: (step stamp << kClaimBits) | sphere of the last ball that loaded it in
    // the step of the stamp (8 bits, counted modulo 256: a stale claim can only make two spheres
    // share, which is always safe)
    static constexpr int kClaimBits = 24;
    std::vector<std::uint32_t> claim_;
    std::uint32_t stamp_ = 0;
    bool face_needed_[3][2] = {{true, true}, {true, true}, {true, true}};    // face_needed
    LB::FluidBlock *grid_ = nullptr;
    bool flows(const Sphere &s, const double *jump) const;

    // index in the block's force field (FluidBlock::field_index, with the block's size cached)
    std::size_t findex(int i, int j, int k) const { return LB::node_index(n_, i, j, k); }
    // node index in the window (records at kRecord times it)
    std::size_t windex(int i, int j, int k) const
    {
      return (static_cast<std::size_t>(k + halo_) * wn_[1] + (j + halo_)) * wn_[0] + (i + halo_);
    }
    // local own index of global node g, or -1 (inline: the marker set-up calls it 7 times a marker)
    int own_index(int d, long g) const
    {
      const long N = global_[d];
      if (periodic_[d]) {
        // one period off in the common case, without the integer divisions of the modulo
        if (g < 0)
          g += N;
        else if (g >= N)
          g -= N;
        if (g < 0 || g >= N) g = ((g % N) + N) % N;
      } else if (g < 0 || g >= N)
        return -1;
      const long l = g - lo_[d];
      return (l >= 0 && l < n_[d]) ? static_cast<int>(l) : -1;
    }
    // position in the window counted from its first (halo) layer, 0 .. n + 2 halo - 1; -1: no node
    int window_index(int d, long g) const
    {
      const long N = global_[d];
      if (!periodic_[d] && (g < 0 || g >= N)) return -1;    // beyond a wall: no node
      long l = g - lo_[d];
      if (periodic_[d]) {
        while (l < -halo_) l += N;
        while (l >= n_[d] + halo_) l -= N;
      }
      return (l >= -halo_ && l < n_[d] + halo_) ? static_cast<int>(l + halo_) : -1;
    }
    template <int P> void iterate_points();
    template <int P> void make_markers(const std::vector<char> &relevant);
    // the nodes of box b's row (j, k) within its ball (all of the row if it has no centre)
    static bool ball_range(const Box &b, double ball, int j, int k, int &i0, int &i1);
    static bool load_range(const Box &b, double support, int j, int k, int &i0, int &i1);
    void store_force(LB::FluidBlock &grid);
    void store_row(const Row &r, double *const field[3]);
    void store_sphere(std::size_t s);
    void prefetch_sphere(std::size_t s) const;
    void unstore_spheres();
    void inner_sums(const std::size_t *list, std::size_t n);
    void add_boxes(int sphere, const Sphere &s);
    void offset(const Sphere &s, const long g[3], double d[3]) const;
    void impulse_velocity(const Sphere &s, const double d[3], const double dv[3],
                          double du[3]) const;
    void face_range(int dim, int lo[3], int hi[3]) const;
  };

  // The velocity window of a Coupler as halo faces for LB::exchange_halos (doubles, x, y, z): only
  // the faces some stencil reads (face_needed), no walls (the window only reads across them).
  class WindowHalo : public LB::HaloFaces {
   public:
    explicit WindowHalo(Coupler &coupler) : coupler_(coupler) {}
    LB::HaloValue value_type() const override { return LB::HaloValue::Double; }
    std::size_t face_values(int dim) const override { return coupler_.face_values(dim); }
    void pack_face(int dim, int side, void *buffer) const override
    {
      coupler_.pack_face(dim, side, static_cast<double *>(buffer));
    }
    void unpack_halo(int dim, int side, const void *buffer) override
    {
      coupler_.unpack_halo(dim, side, static_cast<const double *>(buffer));
    }
    void copy_periodic(int dim) override { coupler_.copy_periodic(dim); }
    bool face_needed(int dim, int side) const override { return coupler_.face_needed(dim, side); }

   private:
    Coupler &coupler_;
  };

  // half the diagonal of a cell: a node farther than this from the surface is fully in or out
  constexpr double kHalfDiagonal = 0.8660254037844387;

  // Solid volume fraction of the cell [p - 1/2, p + 1/2]^3 around a node, for a sphere of radius R
  // whose centre is at displacement d from the node: the level-set estimate of Kempe & Froehlich
  // (2012), sum_corners -phi H(-phi) / sum_corners |phi| with phi = |corner - centre| - R.
  double solid_fraction(const double d[3], double radius);
  // the same for n nodes at offsets (dx[i], dy[i], dz[i]): the same bits as one by one
  void solid_fractions(int n, const double *dx, const double *dy, const double *dz, double radius,
                       double *alpha);

}    // namespace IB
}    // namespace WETLB

#endif
