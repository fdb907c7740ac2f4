// Unit tests of the in-place AA grid against the A/B grid: the same populations bitwise after every
// step (both parities), for the three operators, double and single precision, periodic boxes,
// channels with moving walls, a per-node force field, boxes cut into blocks exchanging their halos by
// the protocol of fix lb/ibm (halo_exchange.h) in memory, restart from state(); no LAMMPS.

#include "fluid_grid.h"
#include "fluid_grid_aa.h"
#include "halo_exchange.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace WETLB::LB;

namespace {
const double kZero[3] = {0, 0, 0};
const CollisionOperator kOps[3] = {CollisionOperator::BGK, CollisionOperator::TRT,
                                   CollisionOperator::Regularized};

// Boundaries of a box: periodic dimensions, or walls at both ends moving with
// u_wall[dim][side < 0 ? 0 : 1].
struct Box {
  bool periodic[3] = {true, true, true};
  double u_wall[3][2][3] = {};
};

// the exchange of fix lb/ibm (exchange_halos) on a box of one block
void fill_halos(FluidBlock &g, const Box &box)
{
  const int one[3] = {1, 1, 1};
  LocalTransport transport(one, box.periodic);
  std::vector<std::unique_ptr<HaloFaces>> faces;
  faces.push_back(std::make_unique<PopulationHalo>(g, box.u_wall));
  std::vector<HaloBuffers> buffers(1);
  transport.exchange(faces, buffers, 0);
}

bool step(FluidBlock &g, const Box &box, const CollisionParameters &p, const double force[3],
          double usq_limit = INFINITY)
{
  if (g.exchange_before_step()) fill_halos(g, box);
  const bool ok = g.stream_collide(p, force, usq_limit);
  if (g.exchange_after_step()) fill_halos(g, box);
  return ok;
}

// populations near equilibrium with random density, velocity and non-equilibrium parts, the same
// post-collision values in both grids (values representable in Real)
template <typename Real> void random_state(FluidGridT<Real> &ab, FluidGridAA<Real> &aa, int seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<> noise(-0.02, 0.02);
  for (int k = 0; k < ab.size(2); k++)
    for (int j = 0; j < ab.size(1); j++)
      for (int i = 0; i < ab.size(0); i++) {
        const double u[3] = {noise(gen), noise(gen), noise(gen)};
        const double rho = 1.0 + noise(gen);
        const std::size_t n = ab.index(i, j, k);
        for (int q = 0; q < D3Q19::Q; q++) {
          ab.set_f(q, n, equilibrium(q, rho, u) * (1.0 + noise(gen)));
          aa.set_post_collision(q, i, j, k, ab.f(q, n));
        }
      }
}

// largest |difference| of the post-collision populations and of node_moments over the interior
// (0 when bitwise equal)
template <typename Real>
double difference(const FluidGridT<Real> &ab, const FluidGridAA<Real> &aa, const double force[3])
{
  double worst = 0.0;
  for (int k = 0; k < ab.size(2); k++)
    for (int j = 0; j < ab.size(1); j++)
      for (int i = 0; i < ab.size(0); i++) {
        for (int q = 0; q < D3Q19::Q; q++) {
          const double d = std::fabs(ab.f(q, ab.index(i, j, k)) - aa.post_collision(q, i, j, k));
          worst = std::max(worst, std::isnan(d) ? INFINITY : d);
        }
        double r1, r2, u1[3], u2[3];
        ab.node_moments(i, j, k, force, r1, u1);
        aa.node_moments(i, j, k, force, r2, u2);
        worst = std::max(worst, std::fabs(r1 - r2));
        worst = std::max(worst, std::fabs(ab.node_density(i, j, k) - aa.node_density(i, j, k)));
        for (int d = 0; d < 3; d++) worst = std::max(worst, std::fabs(u1[d] - u2[d]));
      }
  return worst;
}

template <typename Real>
void expect_same_runs(const Box &box, int nx, int ny, int nz, int steps, bool field,
                      const std::string &what)
{
  const double force[3] = {2e-5, -1e-5, 3e-5};
  for (CollisionOperator op : kOps) {
    const auto p = CollisionParameters::make(op, 0.62);
    FluidGridT<Real> ab(nx, ny, nz);
    FluidGridAA<Real> aa(nx, ny, nz);
    random_state(ab, aa, 11);
    if (field) {
      // a force density on every other row (the rest takes the uniform-force kernel)
      std::mt19937 gen(5);
      std::uniform_real_distribution<> g(-1e-4, 1e-4);
      for (FluidBlock *b : {static_cast<FluidBlock *>(&ab), static_cast<FluidBlock *>(&aa)})
        b->enable_force_field();
      for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++) {
          if ((j + k) % 2) continue;
          ab.forced_rows()[j + ny * k] = aa.forced_rows()[j + ny * k] = 1;
          for (int i = 0; i < nx; i++)
            for (int c = 0; c < 3; c++)
              ab.force_field(c)[ab.index(i, j, k)] = aa.force_field(c)[aa.index(i, j, k)] = g(gen);
        }
    }
    for (int s = 0; s < steps; s++) {
      // the streamed populations the next collision sees, once the halos of the step are filled
      if (ab.exchange_before_step()) fill_halos(ab, box);
      if (aa.exchange_before_step()) fill_halos(aa, box);
      for (int k = 0; k < nz; k += 2)
        for (int j = 0; j < ny; j += 2)
          for (int i = 0; i < nx; i++) {
            double r1, r2, m1[3], m2[3];
            ab.incoming_moments(i, j, k, r1, m1);
            aa.incoming_moments(i, j, k, r2, m2);
            ASSERT_EQ(r1, r2) << what << " " << operator_name(op) << " step " << s;
            for (int d = 0; d < 3; d++) ASSERT_EQ(m1[d], m2[d]);
          }
      // the row version (the immersed boundary's) gives the same sums as node by node
      for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++) {
          std::vector<double> r1(nx), r2(nx), m1(3 * nx), m2(3 * nx);
          ab.incoming_moments_span(0, nx, j, k, r1.data(), m1.data());
          aa.incoming_moments_span(0, nx, j, k, r2.data(), m2.data());
          for (int i = 0; i < nx; i++) {
            double r, m[3];
            aa.incoming_moments(i, j, k, r, m);
            ASSERT_NEAR(r1[i], r, 1e-15) << what << " step " << s;
            ASSERT_EQ(r1[i], r2[i]) << what << " step " << s;
            for (int d = 0; d < 3; d++) {
              ASSERT_NEAR(m1[3 * i + d], m[d], 1e-15);
              ASSERT_EQ(m1[3 * i + d], m2[3 * i + d]);
            }
          }
        }
      ab.stream_collide(p, force);
      aa.stream_collide(p, force);
      if (aa.exchange_after_step()) fill_halos(aa, box);
      const double d = difference(ab, aa, force);
      ASSERT_EQ(d, 0.0) << what << " " << operator_name(op) << " step " << s << " parity "
                        << aa.parity();
    }
  }
}
}    // namespace

TEST(FluidGridAA, EqualsABBitwiseInAPeriodicBox)
{
  Box box;
  expect_same_runs<double>(box, 7, 5, 4, 40, false, "periodic double");
  expect_same_runs<float>(box, 7, 5, 4, 40, false, "periodic single");
  // one node thick in y and z: the block is its own neighbour through both faces
  expect_same_runs<double>(box, 9, 1, 1, 20, false, "periodic 9x1x1");
}

TEST(FluidGridAA, EqualsABBitwiseInAChannelWithMovingWalls)
{
  Box box;
  box.periodic[2] = false;    // walls on z, the upper one moving in x and y
  box.u_wall[2][1][0] = 0.03;
  box.u_wall[2][1][1] = -0.01;
  expect_same_runs<double>(box, 6, 5, 7, 40, false, "z walls double");
  expect_same_runs<float>(box, 6, 5, 7, 40, false, "z walls single");
  // walls on y and z, meeting at edges, the lower y wall moving too (as the lb_ranks case)
  box.periodic[1] = false;
  box.u_wall[1][0][0] = 0.02;
  box.u_wall[1][0][2] = -0.01;
  expect_same_runs<double>(box, 5, 6, 4, 40, false, "y and z walls double");
  expect_same_runs<float>(box, 5, 6, 4, 40, false, "y and z walls single");
  // a closed box
  box.periodic[0] = false;
  box.u_wall[0][1][1] = 0.01;
  expect_same_runs<double>(box, 4, 3, 5, 30, false, "closed box double");
}

TEST(FluidGridAA, EqualsABBitwiseWithAForceFieldOnSomeRows)
{
  Box box;
  expect_same_runs<double>(box, 8, 4, 3, 30, true, "field double");
  expect_same_runs<float>(box, 8, 4, 3, 30, true, "field single");
  box.periodic[2] = false;
  box.u_wall[2][1][0] = 0.02;
  expect_same_runs<double>(box, 8, 4, 5, 30, true, "field channel double");
}

TEST(FluidGridAA, UsqLimitFlagsTheStepInBothParities)
{
  for (int parity = 0; parity < 2; parity++) {
    FluidGridAA<double> aa(6, 4, 3);
    aa.set_equilibrium(1.0, kZero);
    Box box;
    const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.8);
    if (parity) {
      EXPECT_TRUE(step(aa, box, p, kZero, 0.01));
    }
    const double fast[3] = {0.2, 0.0, 0.0};
    // one fast node in the state the next step reads: its post-collision populations
    if (parity == 0) {
      aa.set_equilibrium(1.0, fast);    // the next step pulls from the neighbours
      fill_halos(aa, box);
    } else {
      // at parity 1 the next step reads slot q of the node itself: put the streamed values there
      for (int q = 0; q < D3Q19::Q; q++)
        aa.set_slot(q, aa.index(2, 1, 1), equilibrium(q, 1.0, fast));
    }
    EXPECT_EQ(aa.parity(), parity);
    EXPECT_FALSE(aa.stream_collide(p, kZero, 0.01)) << "parity " << parity;
    EXPECT_TRUE(aa.stream_collide(p, kZero, INFINITY));
    aa.set_slot(5, aa.index(1, 1, 1), NAN);
    if (aa.exchange_after_step()) fill_halos(aa, box);
    if (aa.exchange_before_step()) fill_halos(aa, box);
    EXPECT_FALSE(aa.stream_collide(p, kZero, INFINITY)) << "NaN, parity " << (parity ^ 1);
  }
}

// set_equilibrium and node_moments agree at both parities (the post-collision state sits in the node
// at parity 0 and in its neighbours at parity 1)
TEST(FluidGridAA, SetEquilibriumIsReadBackAtBothParities)
{
  for (int parity = 0; parity < 2; parity++) {
    FluidGridAA<double> aa(4, 3, 3);
    aa.set_parity(parity);
    const double u[3] = {0.01, -0.02, 0.005}, force[3] = {0, 0, 0};
    aa.set_equilibrium(1, 2, 1, 1.02, u);
    double rho, v[3];
    aa.node_moments(1, 2, 1, force, rho, v);
    EXPECT_NEAR(rho, 1.02, 1e-15);
    for (int d = 0; d < 3; d++) EXPECT_NEAR(v[d], u[d], 1e-15);
    EXPECT_NEAR(aa.node_density(1, 2, 1), 1.02, 1e-15);
  }
}

namespace {
// A box of n[] nodes cut into parts[0] x parts[1] x parts[2] blocks (uneven where n does not
// divide), their halos exchanged as fix lb/ibm exchanges them (exchange_halos), in memory.
template <typename Grid> struct Blocks {
  std::vector<std::unique_ptr<Grid>> block;
  std::vector<int> cut[3];    // block p along d owns the nodes cut[d][p] .. cut[d][p + 1] - 1
  Box box;
  LocalTransport transport;
  std::vector<HaloBuffers> buffers;
  Blocks(const int n[3], const int parts[3], const Box &b) :
      box(b), transport(parts, b.periodic), buffers(transport.blocks())
  {
    for (int d = 0; d < 3; d++)
      for (int p = 0; p <= parts[d]; p++) cut[d].push_back(n[d] * p / parts[d]);
    for (int id = 0; id < transport.blocks(); id++) {
      int p[3], m[3];
      transport.position(id, p);
      for (int d = 0; d < 3; d++) m[d] = cut[d][p[d] + 1] - cut[d][p[d]];
      block.push_back(std::make_unique<Grid>(m[0], m[1], m[2]));
    }
  }
  void halos()
  {
    std::vector<std::unique_ptr<HaloFaces>> faces;
    for (auto &g : block) faces.push_back(std::make_unique<PopulationHalo>(*g, box.u_wall));
    transport.exchange(faces, buffers, 0);
  }
  void step(const CollisionParameters &p, const double force[3])
  {
    if (block[0]->exchange_before_step()) halos();
    for (auto &g : block) g->stream_collide(p, force);
    if (block[0]->exchange_after_step()) halos();
  }
  // the block of global node x[], and x[] made local to it
  Grid &owner(int x[3])
  {
    int p[3];
    for (int d = 0; d < 3; d++) {
      p[d] = 0;
      while (x[d] >= cut[d][p[d] + 1]) p[d]++;
      x[d] -= cut[d][p[d]];
    }
    return *block[transport.block(p)];
  }
};

template <typename Real> void expect_blocks_equal_one_block(const int parts[3], const Box &box)
{
  int n[3] = {7, 6, 5};
  const double force[3] = {1e-5, 2e-5, -1e-5};
  const std::string cut = std::to_string(parts[0]) + " x " + std::to_string(parts[1]) + " x " +
      std::to_string(parts[2]);
  for (CollisionOperator op : kOps) {
    const auto p = CollisionParameters::make(op, 0.7);
    FluidGridT<Real> ab(n[0], n[1], n[2]);
    FluidGridAA<Real> whole(n[0], n[1], n[2]);
    random_state(ab, whole, 23);
    Blocks<FluidGridAA<Real>> split(n, parts, box);
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++)
        for (int i = 0; i < n[0]; i++) {
          int x[3] = {i, j, k};
          auto &g = split.owner(x);
          for (int q = 0; q < D3Q19::Q; q++)
            g.set_post_collision(q, x[0], x[1], x[2], ab.f(q, ab.index(i, j, k)));
        }
    for (int s = 0; s < 25; s++) {
      step(ab, box, p, force);
      step(whole, box, p, force);
      split.step(p, force);
      double worst = 0.0;
      for (int k = 0; k < n[2]; k++)
        for (int j = 0; j < n[1]; j++)
          for (int i = 0; i < n[0]; i++) {
            int x[3] = {i, j, k};
            auto &g = split.owner(x);
            for (int q = 0; q < D3Q19::Q; q++) {
              const double v = g.post_collision(q, x[0], x[1], x[2]);
              worst = std::max(worst, std::fabs(v - whole.post_collision(q, i, j, k)));
              worst = std::max(worst, std::fabs(v - ab.f(q, ab.index(i, j, k))));
              if (std::isnan(v)) worst = INFINITY;
            }
          }
      ASSERT_EQ(worst, 0.0) << operator_name(op) << " cut " << cut << " step " << s;
    }
  }
}

// two blocks along dim
template <typename Real> void expect_split_equals_one_block(int dim, const Box &box)
{
  int parts[3] = {1, 1, 1};
  parts[dim] = 2;
  expect_blocks_equal_one_block<Real>(parts, box);
}
}    // namespace

TEST(FluidGridAA, TwoBlocksEqualOneBlockBitwise)
{
  Box periodic;
  for (int dim : {0, 1}) {
    expect_split_equals_one_block<double>(dim, periodic);
    expect_split_equals_one_block<float>(dim, periodic);
  }
  // walls on z (both moving): split along x, y, and z (each block has one wall)
  Box channel;
  channel.periodic[2] = false;
  channel.u_wall[2][1][0] = 0.02;
  channel.u_wall[2][0][1] = 0.01;
  for (int dim : {0, 1, 2}) {
    expect_split_equals_one_block<double>(dim, channel);
    expect_split_equals_one_block<float>(dim, channel);
  }
  // walls on y and z meeting at edges
  channel.periodic[1] = false;
  channel.u_wall[1][1][2] = -0.01;
  for (int dim : {0, 1, 2}) expect_split_equals_one_block<double>(dim, channel);
}

// Three blocks along a periodic dimension (the neighbours below and above are different blocks),
// and boxes cut along two dimensions, where a face spans the halos of the other cut and edges reach
// the diagonal neighbour through two exchanges: periodic, and between walls on y and z.
TEST(FluidGridAA, ThreeBlocksAndBlocksCutAlongTwoDimensionsEqualOneBlockBitwise)
{
  const int three[3] = {3, 1, 1}, xy[3] = {2, 2, 1}, yz[3] = {1, 2, 2}, mixed[3] = {3, 2, 1};
  Box periodic;
  for (const int *parts : {three, xy, yz, mixed}) {
    expect_blocks_equal_one_block<double>(parts, periodic);
    expect_blocks_equal_one_block<float>(parts, periodic);
  }
  Box channel;
  channel.periodic[1] = channel.periodic[2] = false;
  channel.u_wall[2][1][0] = 0.02;
  channel.u_wall[2][0][1] = 0.01;
  channel.u_wall[1][1][2] = -0.01;
  const int walls_three[3] = {1, 1, 3};
  for (const int *parts : {three, xy, yz, mixed, walls_three})
    expect_blocks_equal_one_block<double>(parts, channel);
}

// A/B also through the same split driver: the interface drives both schemes
TEST(FluidGridAA, TheSameDriverRunsABInTwoBlocks)
{
  int n[3] = {6, 5, 4};
  Box box;
  const double force[3] = {1e-5, 0, 0};
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.7);
  FluidGrid whole(n[0], n[1], n[2]);
  FluidGridAA<double> dummy(n[0], n[1], n[2]);
  random_state(whole, dummy, 3);
  const int parts[3] = {1, 2, 1};
  Blocks<FluidGrid> split(n, parts, box);
  for (int k = 0; k < n[2]; k++)
    for (int j = 0; j < n[1]; j++)
      for (int i = 0; i < n[0]; i++) {
        int x[3] = {i, j, k};
        FluidGrid &g = split.owner(x);
        for (int q = 0; q < D3Q19::Q; q++)
          g.set_f(q, g.index(x[0], x[1], x[2]), whole.f(q, whole.index(i, j, k)));
      }
  for (int s = 0; s < 10; s++) {
    step(whole, box, p, force);
    split.step(p, force);
  }
  for (int k = 0; k < n[2]; k++)
    for (int j = 0; j < n[1]; j++)
      for (int i = 0; i < n[0]; i++) {
        int x[3] = {i, j, k};
        FluidGrid &g = split.owner(x);
        for (int q = 0; q < D3Q19::Q; q++)
          ASSERT_EQ(g.f(q, g.index(x[0], x[1], x[2])), whole.f(q, whole.index(i, j, k)));
      }
}

// state() and parity() are the whole state: N steps, copy into a new block, N steps equals 2N steps
TEST(FluidGridAA, RestartFromStateIsBitwise)
{
  Box box;
  box.periodic[2] = false;
  box.u_wall[2][1][0] = 0.02;
  const double force[3] = {1e-5, 0, 0};
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.7);
  for (int half : {6, 7}) {
    FluidGridAA<float> straight(5, 4, 6), first(5, 4, 6);
    straight.set_equilibrium(1.0, kZero);
    first.set_equilibrium(1.0, kZero);
    for (int s = 0; s < half; s++) {
      step(straight, box, p, force);
      step(first, box, p, force);
    }
    FluidGridAA<float> second(5, 4, 6);
    second.set_parity(first.parity());
    std::memcpy(second.state(), first.state(), D3Q19::Q * first.nodes() * sizeof(float));
    for (int s = 0; s < half; s++) {
      step(straight, box, p, force);
      step(second, box, p, force);
    }
    EXPECT_EQ(
        std::memcmp(second.state(), straight.state(), D3Q19::Q * first.nodes() * sizeof(float)), 0)
        << "half " << half;
  }
}

TEST(FluidGridAA, HalfTheMemoryOfAB)
{
  FluidGrid ab(10, 8, 6);
  FluidGridAA<double> aa(10, 8, 6);
  EXPECT_EQ(aa.memory_bytes(), 19 * aa.nodes() * 8);
  EXPECT_EQ(ab.memory_bytes(), 2 * aa.memory_bytes());
  EXPECT_STREQ(aa.streaming(), "aa");
  EXPECT_STREQ(ab.streaming(), "ab");
}

// FluidBlock::shift_incoming (the immersed boundary's impulsive flow): the streamed populations of
// a node get exactly the momentum rho du at the same density; AA and A/B stay bitwise equal when
// shifted at either parity, with walls (the shifted values may sit in the wall halo).
TEST(FluidGridAA, ShiftIncomingAddsMomentumAtFixedDensityAndEqualsAB)
{
  Box box;
  box.periodic[2] = false;
  box.u_wall[2][1][0] = 0.02;
  const auto p = CollisionParameters::make(CollisionOperator::TRT, 0.7);
  FluidGridT<double> ab(6, 5, 4);
  FluidGridAA<double> aa(6, 5, 4);
  random_state(ab, aa, 5);
  const double du[3] = {0.013, -0.007, 0.021};
  for (int s = 0; s < 6; s++) {
    if (ab.exchange_before_step()) fill_halos(ab, box);
    if (aa.exchange_before_step()) fill_halos(aa, box);
    // a corner node next to the lower z wall and an interior node
    for (const auto &node : {std::array<int, 3>{0, 0, 0}, std::array<int, 3>{3, 2, 1}}) {
      FluidBlock *grids[2] = {&ab, &aa};
      for (FluidBlock *g : grids) {
        double rho0, m0[3], rho1, m1[3];
        g->incoming_moments(node[0], node[1], node[2], rho0, m0);
        g->shift_incoming(node[0], node[1], node[2], du);
        g->incoming_moments(node[0], node[1], node[2], rho1, m1);
        EXPECT_NEAR(rho1, rho0, 1e-15) << "step " << s;
        for (int d = 0; d < 3; d++) EXPECT_NEAR(m1[d] - m0[d], rho0 * du[d], 1e-15);
      }
    }
    ab.stream_collide(p, kZero);
    aa.stream_collide(p, kZero);
    if (ab.exchange_after_step()) fill_halos(ab, box);
    if (aa.exchange_after_step()) fill_halos(aa, box);
    ASSERT_EQ(difference(ab, aa, kZero), 0.0) << "after step " << s << " (AA parity "
                                               << aa.parity() << ")";
  }
}
