// Unit tests of the immersed-boundary coupling (lb_coupling/ib/ib_coupling.h), no LAMMPS, no MPI:
// exact sums, momentum exchange, the direct-forcing iterations, and the same bits on one block as on
// a box cut into blocks, whose halos and velocity windows go between them in memory by the protocol
// of fix lb/ibm (halo_exchange.h).

#include "exact_sum.h"
#include "fluid_grid.h"
#include "ib_coupling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace WETLB;
using namespace WETLB::IB;
using WETLB::LB::CollisionOperator;
using WETLB::LB::CollisionParameters;
using WETLB::LB::FluidGrid;
using WETLB::LB::HaloBuffers;
using WETLB::LB::LocalTransport;

namespace {
constexpr double kPi = 3.14159265358979323846;

// a block of a periodic box with its coupler
struct Block {
  int lo[3], n[3];
  std::unique_ptr<FluidGrid> grid;
  std::unique_ptr<Coupler> coupler;
};

// the blocks of a box and the in-memory transport between them (block b is the transport's b)
struct Blocks : std::vector<Block> {
  LocalTransport transport;
  std::vector<HaloBuffers> buffers;
  Blocks(const int parts[3], const bool periodic[3]) :
      transport(parts, periodic), buffers(transport.blocks())
  {
  }
};

// the box global[] cut into parts[0] x parts[1] x parts[2] blocks
Blocks make_blocks(const int global[3], const int parts[3], const CouplingOptions &options)
{
  const bool periodic[3] = {true, true, true};
  Blocks blocks(parts, periodic);
  for (int id = 0; id < blocks.transport.blocks(); id++) {
    Block b;
    int p[3];
    blocks.transport.position(id, p);
    for (int d = 0; d < 3; d++) {
      b.lo[d] = global[d] * p[d] / parts[d];
      b.n[d] = global[d] * (p[d] + 1) / parts[d] - b.lo[d];
    }
    b.grid = std::make_unique<FluidGrid>(b.n[0], b.n[1], b.n[2]);
    b.coupler = std::make_unique<Coupler>(global, periodic, b.lo, b.n, options);
    // a smooth, non-uniform flow from the global coordinates
    for (int k = 0; k < b.n[2]; k++)
      for (int j = 0; j < b.n[1]; j++)
        for (int i = 0; i < b.n[0]; i++) {
          const double x = 2 * kPi * (b.lo[0] + i + 0.5) / global[0];
          const double y = 2 * kPi * (b.lo[1] + j + 0.5) / global[1];
          const double z = 2 * kPi * (b.lo[2] + k + 0.5) / global[2];
          const double u[3] = {0.01 * std::sin(y), 0.01 * std::cos(z) * std::sin(x),
                               0.005 * std::cos(x + y)};
          b.grid->set_equilibrium(i, j, k, 1.0 + 0.001 * std::sin(x + z), u);
        }
    blocks.push_back(std::move(b));
  }
  return blocks;
}

// one block: the whole box
Blocks make_block(const int global[3], const CouplingOptions &options)
{
  const int one[3] = {1, 1, 1};
  return make_blocks(global, one, options);
}

// the exchanges of fix lb/ibm (exchange_halos, exchange_window) between the blocks, in memory
void exchange_grid(Blocks &blocks)
{
  static const double no_walls[3][2][3] = {};
  std::vector<std::unique_ptr<LB::HaloFaces>> faces;
  for (Block &b : blocks) faces.push_back(std::make_unique<LB::PopulationHalo>(*b.grid, no_walls));
  blocks.transport.exchange(faces, blocks.buffers, 0);
}

void exchange_window(Blocks &blocks)
{
  std::vector<std::unique_ptr<LB::HaloFaces>> faces;
  for (Block &b : blocks) faces.push_back(std::make_unique<WindowHalo>(*b.coupler));
  blocks.transport.exchange(faces, blocks.buffers, 2);
}

// one coupled lattice step on all blocks; the loads (reduced exactly over the blocks)
void coupled_step(Blocks &blocks, const std::vector<Sphere> &spheres,
                  const CouplingOptions &options, std::vector<double> &force,
                  std::vector<double> &torque, const std::vector<double> *jumps = nullptr,
                  double *first_slip = nullptr)
{
  const double zero[3] = {0, 0, 0};
  exchange_grid(blocks);
  for (Block &b : blocks) b.coupler->begin(spheres, *b.grid, zero);
  if (jumps)
    for (Block &b : blocks) b.coupler->impulse_flow(*jumps, *b.grid);
  for (int it = 0; it < options.iterations; it++) {
    exchange_window(blocks);
    for (Block &b : blocks) b.coupler->iterate(*b.grid);
    if (first_slip && it == 0) {
      *first_slip = 0.0;
      for (Block &b : blocks) *first_slip = std::max(*first_slip, b.coupler->last_slip());
    }
  }
  std::vector<std::int64_t> total(ExactSum::kLimbs * kSums * spheres.size(), 0), limbs(ExactSum::kLimbs);
  for (Block &b : blocks) {
    b.coupler->accumulate();
    const auto &sums = b.coupler->sums();
    for (std::size_t k = 0; k < sums.size(); k++) {
      sums[k].to_limbs(limbs.data());
      for (int l = 0; l < ExactSum::kLimbs; l++) total[ExactSum::kLimbs * k + l] += limbs[l];
    }
  }
  for (Block &b : blocks) {
    auto &sums = b.coupler->sums();
    for (std::size_t k = 0; k < sums.size(); k++)
      sums[k] = ExactSum::from_limbs(&total[ExactSum::kLimbs * k]);
    b.coupler->loads(force, torque);
  }
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.8);
  for (Block &b : blocks) b.grid->stream_collide(p, zero);
}

double global_population(std::vector<Block> &blocks, int q, int gi, int gj, int gk)
{
  const int g[3] = {gi, gj, gk};
  for (Block &b : blocks) {
    bool inside = true;
    for (int d = 0; d < 3; d++) inside = inside && g[d] >= b.lo[d] && g[d] < b.lo[d] + b.n[d];
    if (inside) return b.grid->f(q, b.grid->index(gi - b.lo[0], gj - b.lo[1], gk - b.lo[2]));
  }
  return NAN;
}
}    // namespace

TEST(ExactSum, IndependentOfOrderAndGrouping)
{
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(10000);
  long double reference = 0.0L;
  for (double &v : x) {
    v = u(gen) * std::pow(10.0, 6 * u(gen));
    reference += v;
  }
  ExactSum forward, backward, a, b;
  for (double v : x) forward.add(v);
  for (auto it = x.rbegin(); it != x.rend(); ++it) backward.add(*it);
  for (std::size_t k = 0; k < x.size(); k++) (k % 3 ? a : b).add(x[k]);
  std::int64_t la[ExactSum::kLimbs], lb[ExactSum::kLimbs], sum[ExactSum::kLimbs];
  a.to_limbs(la);
  b.to_limbs(lb);
  for (int k = 0; k < ExactSum::kLimbs; k++) sum[k] = la[k] + lb[k];
  const double split = ExactSum::from_limbs(sum).value();
  EXPECT_EQ(forward.value(), backward.value());
  EXPECT_EQ(forward.value(), split);
  EXPECT_NEAR(forward.value(), static_cast<double>(reference), 1e-12 * std::fabs(forward.value()));
  ExactSum negative;
  negative.add(-2.5e-7);
  negative.add(-1.25);
  EXPECT_EQ(negative.value(), -1.25 - 2.5e-7);
}

// Terms from 1/2 (2^63 once scaled) up are split into two 64-bit parts instead of converted to
// __int128 in libgcc: the accumulator must hold the same integer, so the limbs are those of the
// sum of the plain conversions.
TEST(ExactSum, TermsFromOneHalfUpAreConvertedExactly)
{
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 10000; n++) {
    const int exponent = static_cast<int>(62 * std::fabs(u(gen))) - 1;    // -1 .. 60
    const double x = std::copysign(std::ldexp(1.0 + std::fabs(u(gen)), exponent), u(gen));
    ExactSum sum;
    sum.add(x);
    sum.add(0.25);
    const unsigned __int128 expected =
        static_cast<unsigned __int128>(static_cast<__int128>(x * 0x1p64)) +
        (static_cast<unsigned __int128>(1) << 62);
    std::int64_t limbs[ExactSum::kLimbs];
    sum.to_limbs(limbs);
    for (int k = 0; k < 3; k++)
      ASSERT_EQ(limbs[k], static_cast<std::int64_t>((expected >> (32 * k)) & 0xffffffffu))
          << "term " << x << " limb " << k;
    ASSERT_EQ(limbs[3], static_cast<std::int64_t>(static_cast<__int128>(expected) >> 96))
        << "term " << x;
  }
}

TEST(ExactSum, NonFiniteOrOutOfRangeTermMakesTheSumNaN)
{
  // the largest terms in range are summed exactly (split above 2^-1, __int128 above 2^61)
  ExactSum large;
  large.add(0x1p61);
  large.add(-0x1.8p60);
  large.add(0.75);
  EXPECT_EQ(large.value(), 0x1p61 - 0x1.8p60 + 0.75);
  EXPECT_EQ(large.invalid_terms(), 0);
  const double bad[] = {NAN, -NAN, INFINITY, -INFINITY, ExactSum::kMaxTerm, -ExactSum::kMaxTerm,
                        1e300};
  for (double x : bad) {
    ExactSum s;
    s.add(1.0);
    s.add(x);
    s.add(2.0);
    EXPECT_TRUE(std::isnan(s.value())) << "term " << x << " gave " << s.value();
    EXPECT_EQ(s.invalid_terms(), 1) << "term " << x;
    // split over two ranks: the NaN survives the reduction of the limbs
    ExactSum clean, poisoned;
    clean.add(1.0);
    poisoned.add(x);
    std::int64_t lc[ExactSum::kLimbs], lp[ExactSum::kLimbs], sum[ExactSum::kLimbs];
    clean.to_limbs(lc);
    poisoned.to_limbs(lp);
    for (int k = 0; k < ExactSum::kLimbs; k++) sum[k] = lc[k] + lp[k];
    EXPECT_TRUE(std::isnan(ExactSum::from_limbs(sum).value())) << "term " << x;
  }
}

TEST(SolidFraction, VolumeOfTheCellsIsTheSphereVolume)
{
  // the cell fractions sum to 4/3 pi R^3 at second order in 1/R (measured: -0.33 / R^2)
  for (double R : {4.0, 6.0, 8.0}) {
    const double c[3] = {0.13, 0.37, 0.71};
    double volume = 0.0;
    const int n = static_cast<int>(R) + 3;
    for (int k = -n; k <= n; k++)
      for (int j = -n; j <= n; j++)
        for (int i = -n; i <= n; i++) {
          const double d[3] = {c[0] - (i + 0.5), c[1] - (j + 0.5), c[2] - (k + 0.5)};
          volume += solid_fraction(d, R);
        }
    const double exact = 4.0 / 3.0 * kPi * R * R * R;
    EXPECT_NEAR(volume / exact, 1.0, 0.4 / (R * R)) << "R = " << R;
  }
}

// A node's fraction has the same bits wherever it falls in the row it is computed with (the rows of
// a block depend on the decomposition, and a vectorized loop must not give its remainder other
// bits than its body): every node of a row of 29 as one of each sub-row, and as a single node.
TEST(SolidFraction, TheSameBitsAtAnyPlaceInARow)
{
  const double R = 6.1, dy = 0.37, dz = -5.21;
  const int n = 29;
  std::vector<double> dx(n), ys(n, dy), zs(n, dz), whole(n), part(n);
  for (int i = 0; i < n; i++) dx[i] = 0.113 - (i - 14 + 0.5);
  solid_fractions(n, dx.data(), ys.data(), zs.data(), R, whole.data());
  int cut = 0;
  for (int i = 0; i < n; i++) cut += whole[i] > 0.0 && whole[i] < 1.0;
  ASSERT_GT(cut, 4);    // the row crosses the surface
  for (int first = 0; first < n; first++)
    for (int count = 1; first + count <= n; count++) {
      solid_fractions(count, dx.data() + first, ys.data(), zs.data(), R, part.data());
      for (int i = 0; i < count; i++)
        ASSERT_EQ(part[i], whole[first + i]) << "node " << first + i << " of " << first << " + " << count;
    }
  for (int i = 0; i < n; i++) {
    const double d[3] = {dx[i], dy, dz};
    EXPECT_EQ(solid_fraction(d, R), whole[i]) << "node " << i;
  }
}

// The force the markers put into the fluid is exactly the opposite of what the sphere gets from them
// (partition of unity of the kernel), and each direct-forcing pass reduces the slip between the
// interpolated velocity and the rigid-body velocity of the surface.
TEST(Coupler, MomentumExchangeIsExactAndIterationsReduceTheSlip)
{
  const int global[3] = {20, 20, 20};
  CouplingOptions options;
  options.iterations = 1;
  auto blocks = make_block(global, options);
  Block &b = blocks[0];
  const std::vector<Sphere> spheres = {
      {1, {10.2, 9.7, 10.4}, {0.01, -0.005, 0.002}, {0.0, 0.0, 0.003}, 5.0}};
  std::vector<double> force, torque;
  coupled_step(blocks, spheres, options, force, torque);
  double spread[3] = {0, 0, 0};
  for (int k = 0; k < 20; k++)
    for (int j = 0; j < 20; j++)
      for (int i = 0; i < 20; i++)
        for (int d = 0; d < 3; d++) spread[d] += b.grid->force_field(d)[b.grid->field_index(i, j, k)];
  // first step: no inner-fluid term, the load is the marker sum alone
  for (int d = 0; d < 3; d++) EXPECT_NEAR(spread[d], -force[d], 1e-14);
  EXPECT_GT(std::fabs(force[0]), 1e-3);

  // the slip at the start of passes 1 .. 6 of the next step
  const double zero[3] = {0, 0, 0};
  exchange_grid(blocks);
  b.coupler->begin(spheres, *b.grid, zero);
  std::vector<double> slip;
  for (int it = 0; it < 6; it++) {
    exchange_window(blocks);
    b.coupler->iterate(*b.grid);
    slip.push_back(b.coupler->last_slip());
  }
  for (int it = 1; it < 6; it++) EXPECT_LT(slip[it], 0.7 * slip[it - 1]) << "pass " << it;
  std::printf("  slip at passes 1..6 (of |U_b| = %.3g): %.3g %.3g %.3g %.3g %.3g %.3g\n",
              std::sqrt(0.01 * 0.01 + 0.005 * 0.005 + 0.002 * 0.002), slip[0], slip[1], slip[2],
              slip[3], slip[4], slip[5]);
}

// One block and the same box cut into blocks (through one sphere, another sphere across the periodic
// boundary): the populations after three coupled steps and the loads are the same bits.
namespace {
void expect_blocks_give_the_same_bits_as_one(const int parts[3])
{
  const int global[3] = {24, 16, 14};
  const std::string cut = std::to_string(parts[0]) + " x " + std::to_string(parts[1]) + " x " +
      std::to_string(parts[2]);
  for (auto kernel : {DeltaKernel::Roma3, DeltaKernel::Peskin4}) {
    CouplingOptions options;
    options.kernel = kernel;
    options.iterations = 3;
    const std::vector<Sphere> spheres = {
        {3, {11.8, 7.3, 6.9}, {0.004, 0.001, -0.002}, {0.001, -0.002, 0.003}, 4.5},
        {7, {0.6, 15.2, 3.1}, {-0.003, 0.002, 0.001}, {0.0, 0.002, -0.001}, 4.0}};
    auto one = make_block(global, options);
    auto split = make_blocks(global, parts, options);
    // at step 1 both spheres jump (an impulse of the collision law): the impulsive flow reaches
    // across the cut and the periodic boundary
    const std::vector<double> jumps = {0.01, -0.004, 0.006, 0.002, 0.0, -0.001,
                                       -0.008, 0.003, 0.0, 0.0, 0.001, 0.0};
    for (int step = 0; step < 3; step++) {
      std::vector<double> f1, t1, f2, t2;
      coupled_step(one, spheres, options, f1, t1, step == 1 ? &jumps : nullptr);
      coupled_step(split, spheres, options, f2, t2, step == 1 ? &jumps : nullptr);
      for (std::size_t k = 0; k < f1.size(); k++) {
        ASSERT_EQ(f1[k], f2[k]) << cut << " step " << step << " force " << k;
        ASSERT_EQ(t1[k], t2[k]) << cut << " step " << step << " torque " << k;
      }
    }
    for (int q = 0; q < LB::D3Q19::Q; q++)
      for (int k = 0; k < global[2]; k++)
        for (int j = 0; j < global[1]; j++)
          for (int i = 0; i < global[0]; i++)
            ASSERT_EQ(global_population(one, q, i, j, k), global_population(split, q, i, j, k))
                << cut << " q " << q << " node " << i << " " << j << " " << k;
  }
}
}    // namespace

TEST(Coupler, TwoBlocksGiveTheSameBitsAsOne)
{
  const int two[3] = {2, 1, 1};
  expect_blocks_give_the_same_bits_as_one(two);
}

// three blocks along x (each cut through the first sphere), and cuts along x and y, and y and z,
// where the window's edges reach the diagonal neighbour through two exchanges
TEST(Coupler, ThreeBlocksAndBlocksCutAlongTwoDimensionsGiveTheSameBitsAsOne)
{
  const int three[3] = {3, 1, 1}, xy[3] = {2, 2, 1}, yz[3] = {1, 2, 2};
  for (const int *parts : {three, xy, yz}) expect_blocks_give_the_same_bits_as_one(parts);
}

// The impulsive flow of a velocity jump (Coupler::impulse_flow): in fluid at rest, the populations
// near a sphere whose velocity jumped by dV are given the rigid jump inside the body (radius +
// shell) and the potential dipole outside. The fluid's momentum grows by the body's volume times
// dV (the dipole carries none over a sphere around the centre), the markers find almost no slip,
// and the sphere is not charged for turning the fluid around, as it is with ImpulseFlow::Forced.
TEST(Coupler, ImpulseFlowLeavesTheMarkersLittleSlipAndTheSphereLittleLoad)
{
  const int global[3] = {40, 40, 40};
  const double dv = 0.02;
  const std::vector<Sphere> before = {{1, {20.3, 20.1, 19.8}, {0, 0, 0}, {0, 0, 0}, 6.0}};
  std::vector<Sphere> after = before;
  after[0].v[2] = dv;
  const std::vector<double> jumps = {0, 0, dv, 0, 0, 0};
  double slip[3], load[3], momentum[3];
  const ImpulseFlow flows[3] = {ImpulseFlow::Forced, ImpulseFlow::Rigid, ImpulseFlow::Potential};
  for (int f = 0; f < 3; f++) {
    CouplingOptions options;
    options.impulse_flow = flows[f];
    auto blocks = make_block(global, options);
    const double zero[3] = {0, 0, 0};
    for (int k = 0; k < global[2]; k++)
      for (int j = 0; j < global[1]; j++)
        for (int i = 0; i < global[0]; i++) blocks[0].grid->set_equilibrium(i, j, k, 1.0, zero);
    std::vector<double> force, torque;
    coupled_step(blocks, before, options, force, torque);    // at rest: the inner integrals
    auto total_z = [&]() {
      double m = 0.0, rho, mom[3];
      for (int k = 0; k < global[2]; k++)
        for (int j = 0; j < global[1]; j++)
          for (int i = 0; i < global[0]; i++) {
            blocks[0].grid->incoming_moments(i, j, k, rho, mom);
            m += mom[2];
          }
      return m;
    };
    exchange_grid(blocks);
    const double m0 = total_z();
    blocks[0].coupler->begin(after, *blocks[0].grid, zero);
    blocks[0].coupler->impulse_flow(jumps, *blocks[0].grid);
    momentum[f] = total_z() - m0;
    // the rest of the step as coupled_step does it
    Blocks &b = blocks;
    for (int it = 0; it < options.iterations; it++) {
      exchange_window(b);
      b[0].coupler->iterate(*b[0].grid);
      if (it == 0) slip[f] = b[0].coupler->last_slip();
    }
    b[0].coupler->accumulate();
    b[0].coupler->loads(force, torque);
    load[f] = force[2];
  }
  const double body = 4.0 / 3.0 * kPi * std::pow(6.0 + CouplingOptions().impulse_shell, 3);
  std::printf("  first-pass slip / dV: forced %.3f, rigid %.3f, potential %.3f\n", slip[0] / dv,
              slip[1] / dv, slip[2] / dv);
  std::printf("  load on the sphere / (rho V dV): forced %.3f, rigid %.3f, potential %.3f\n",
              load[0] / (4.0 / 3.0 * kPi * 216 * dv), load[1] / (4.0 / 3.0 * kPi * 216 * dv),
              load[2] / (4.0 / 3.0 * kPi * 216 * dv));
  std::printf("  fluid momentum given / (V_body dV): rigid %.4f, potential %.4f\n",
              momentum[1] / (body * dv), momentum[2] / (body * dv));
  EXPECT_EQ(momentum[0], 0.0);
  EXPECT_NEAR(momentum[1] / (body * dv), 1.0, 0.05);
  EXPECT_NEAR(momentum[2] / (body * dv), 1.0, 0.05);
  EXPECT_GT(slip[0], 0.5 * dv);
  EXPECT_LT(slip[2], 0.2 * slip[0]);
  EXPECT_LT(std::fabs(load[2]), 0.2 * std::fabs(load[0]));
  EXPECT_LT(load[0], 0.0);    // forced: the fluid turned around holds the sphere back
}
