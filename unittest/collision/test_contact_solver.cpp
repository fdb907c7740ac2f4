// Unit tests of the repeated resolution of simultaneous contacts (seed paper Sec. 2.3), no LAMMPS.

#include "contact_coloring.h"
#include "contact_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using namespace WETLB::Collision;

namespace {

ImpactModel dry_model(double gap_threshold = 0.0)
{
  ImpactModel m;
  m.law = RestitutionLaw::dry();
  m.gap_threshold = gap_threshold;
  return m;
}

SolverContact pair_contact(int i, int j, const Vec3 &xi, const Vec3 &xj, double ri, double rj,
                           double e_dry, double f, const ImpactModel &model)
{
  SolverContact c;
  c.body1 = i;
  c.body2 = j;
  const Vec3 d = xj - xi;
  c.contact = Contact{d.normalized(), reduced(ri, rj), e_dry, f};
  c.gap = d.norm() - ri - rj;
  c.model = model;
  return c;
}

// sphere i and a wall at rest; normal from the sphere to the wall
SolverContact wall_contact(int i, const Vec3 &normal, double gap, double ri, double e_dry, double f,
                           const ImpactModel &model)
{
  SolverContact c;
  c.body1 = i;
  c.body2 = -1;
  c.wall = Body::wall();
  c.contact = Contact{normal, ri, e_dry, f};
  c.gap = gap;
  c.model = model;
  return c;
}

SolverContact floor_contact(int i, const Vec3 &xi, double ri, double e_dry, double f,
                            const ImpactModel &model)
{
  return wall_contact(i, Vec3(0, 0, -1), xi.z() - ri, ri, e_dry, f, model);
}

}    // namespace

TEST(DetectionCriterion, FollowsSection2_3)
{
  const double dt = 0.1;
  EXPECT_TRUE(needs_correction(0.05, 1.0, dt, 0.0)) << "predicted gap 0.05 - 0.1 < 0";
  EXPECT_FALSE(needs_correction(0.15, 1.0, dt, 0.0)) << "predicted gap stays positive";
  EXPECT_TRUE(needs_correction(0.15, 1.0, dt, 0.2)) << "within the detection gap, approaching";
  EXPECT_FALSE(needs_correction(0.15, -1.0, dt, 0.2)) << "separating pairs are left alone";
  EXPECT_FALSE(needs_correction(-0.01, -1.0, dt, 0.0)) << "an overlapping pair that separates";
  EXPECT_FALSE(needs_correction(0.0, 0.0, dt, 0.0)) << "resting contact";
}

TEST(ContactSolver, NewtonsCradleTransfersMomentumDownTheRow)
{
  // A ball hits a touching row of four equal balls head-on: e = 1, f = 0; the last ball leaves with
  // the impact velocity and all others come to rest (sequential impacts, Sec. 2.3 sub-stepping).
  const double r = 0.5, v0 = 1.0, dt = 0.01;
  std::vector<Body> bodies;
  std::vector<Vec3> x;
  for (int i = 0; i < 5; ++i) {
    x.emplace_back(i * 2 * r + (i > 0 ? 0.001 : 0.0), 0, 0);
    bodies.push_back(Body::sphere(Vec3(i == 0 ? v0 : 0.0, 0, 0), Vec3::Zero(), 1.0, r));
  }
  std::vector<SolverContact> contacts;
  for (int i = 0; i + 1 < 5; ++i)
    contacts.push_back(pair_contact(i, i + 1, x[i], x[i + 1], r, r, 1.0, 0.0, dry_model()));
  const SolveResult res = resolve_contacts(bodies, contacts, dt, 100);
  EXPECT_TRUE(res.converged());
  EXPECT_EQ(res.impacts.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(bodies[i].v.norm(), 0.0, 1e-15) << "ball " << i;
  EXPECT_NEAR(bodies[4].v.x(), v0, 1e-15);
  EXPECT_NEAR(res.energy_dissipated, 0.0, 1e-15);
}

TEST(ContactSolver, ReversedOrderGivesTheSameCradle)
{
  const double r = 0.5, dt = 0.01;
  std::vector<Body> bodies;
  std::vector<Vec3> x;
  for (int i = 0; i < 4; ++i) {
    x.emplace_back(i * 2 * r, 0, 0);
    bodies.push_back(Body::sphere(Vec3(i == 0 ? 1.0 : 0.0, 0, 0), Vec3::Zero(), 1.0, r));
  }
  std::vector<SolverContact> contacts;
  for (int i = 2; i >= 0; --i)
    contacts.push_back(pair_contact(i, i + 1, x[i], x[i + 1], r, r, 1.0, 0.0, dry_model()));
  const SolveResult res = resolve_contacts(bodies, contacts, dt, 100);
  EXPECT_TRUE(res.converged());
  EXPECT_EQ(res.sweeps, 4) << "three sweeps with one impact each and a final clean one";
  EXPECT_NEAR(bodies[3].v.x(), 1.0, 1e-15);
}

TEST(ContactSolver, SphereOnWallUnderTwoOthersEndsWithNoApproachingContact)
{
  // one sphere on a frictionless floor, two falling on it from either side, all inelastic, with
  // friction between the spheres; after the resolution no contact approaches, and momentum along x is
  // conserved since the frictionless floor only pushes along z
  const double r = 0.5, dt = 1e-3;
  const Vec3 x0(0, 0, r), x1(-0.6, 0, r + 0.8), x2(0.6, 0, r + 0.8);
  const double s = 1.0 / (x1 - x0).norm();
  const Vec3 x1c = x0 + (x1 - x0) * s, x2c = x0 + (x2 - x0) * s;    // exactly touching
  std::vector<Body> bodies = {Body::sphere(Vec3(0, 0, -0.5), Vec3::Zero(), 1.0, r),
                              Body::sphere(Vec3(0.1, 0, -2.0), Vec3::Zero(), 1.0, r),
                              Body::sphere(Vec3(-0.1, 0, -2.0), Vec3::Zero(), 1.0, r)};
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;    // St << St_c: every impact is perfectly inelastic
  std::vector<SolverContact> contacts = {floor_contact(0, x0, r, 0.9, 0.0, wet),
                                         pair_contact(0, 1, x0, x1c, r, r, 0.9, 0.3, wet),
                                         pair_contact(0, 2, x0, x2c, r, r, 0.9, 0.3, wet)};
  const SolveResult res = resolve_contacts(bodies, contacts, dt, 1000);
  ASSERT_TRUE(res.converged()) << "sweeps " << res.sweeps;
  for (const SolverContact &c : contacts) {
    const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
    const double c0 = contact_velocity(bodies[c.body1], b2, c.contact.normal).dot(c.contact.normal);
    EXPECT_LE(c0, 1e-9) << "contact " << c.body1 << "-" << c.body2 << " still approaches";
  }
  EXPECT_NEAR(bodies[0].v.x() + bodies[1].v.x() + bodies[2].v.x(), 0.0, 1e-14);
  EXPECT_GT(res.energy_dissipated, 0.0);
}

TEST(ContactSolver, SweepCapIsReportedNotSilent)
{
  // a cradle of 6 with the contacts listed from the far end needs 6 sweeps; allow 2
  const double r = 0.5;
  std::vector<Body> bodies;
  std::vector<Vec3> x;
  for (int i = 0; i < 6; ++i) {
    x.emplace_back(i * 2 * r, 0, 0);
    bodies.push_back(Body::sphere(Vec3(i == 0 ? 1.0 : 0.0, 0, 0), Vec3::Zero(), 1.0, r));
  }
  std::vector<SolverContact> contacts;
  for (int i = 4; i >= 0; --i)
    contacts.push_back(pair_contact(i, i + 1, x[i], x[i + 1], r, r, 1.0, 0.0, dry_model()));
  const SolveResult res = resolve_contacts(bodies, contacts, 0.01, 2);
  EXPECT_EQ(res.sweeps, 2);
  EXPECT_FALSE(res.converged());
  EXPECT_EQ(res.unresolved, 1);
}

TEST(ContactSolver, DistantPairOutsideTheGapIsLeftAlone)
{
  const double r = 0.5, dt = 0.01;
  std::vector<Body> bodies = {Body::sphere(Vec3(1, 0, 0), Vec3::Zero(), 1.0, r),
                              Body::sphere(Vec3::Zero(), Vec3::Zero(), 1.0, r)};
  // gap 0.02 > C0 dt = 0.01 and above the threshold 0.015: no correction yet
  std::vector<SolverContact> contacts = {
      pair_contact(0, 1, Vec3::Zero(), Vec3(1.02, 0, 0), r, r, 1.0, 0.0, dry_model(0.015))};
  SolveResult res = resolve_contacts(bodies, contacts, dt, 10);
  EXPECT_TRUE(res.impacts.empty());
  contacts[0].model.gap_threshold = 0.025;    // now inside the detection gap
  res = resolve_contacts(bodies, contacts, dt, 10);
  EXPECT_EQ(res.impacts.size(), 1u);
  EXPECT_NEAR(bodies[0].v.x(), 0.0, 1e-15);
}

TEST(ContactSolver, RestingColumnUnderGravityDoesNotSink)
{
  // a column of spheres on a floor, each step accelerated by gravity and then corrected: the
  // first-order prediction keeps every gap non-negative, but for the resting tolerance: a contact is
  // left alone once it approaches slower than kRestingVelocityTolerance times the largest speed
  // (here g dt), so its gap may shrink by at most that times dt per step
  const int n = 5;
  const double r = 0.5, g = 9.81, dt = 1e-3;
  std::vector<Vec3> x;
  std::vector<Body> bodies;
  for (int i = 0; i < n; ++i) {
    x.emplace_back(0, 0, r + i * 2 * r);
    bodies.push_back(Body::sphere(Vec3::Zero(), Vec3::Zero(), 1.0, r));
  }
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  double min_gap = 0.0;
  for (int step = 0; step < 2000; ++step) {
    for (Body &b : bodies) b.v.z() -= g * dt;
    std::vector<SolverContact> contacts = {floor_contact(0, x[0], r, 0.9, 0.3, wet)};
    for (int i = 0; i + 1 < n; ++i)
      contacts.push_back(pair_contact(i, i + 1, x[i], x[i + 1], r, r, 0.9, 0.3, wet));
    const SolveResult res = resolve_contacts(bodies, contacts, dt, 1000);
    ASSERT_TRUE(res.converged()) << "step " << step;
    for (int i = 0; i < n; ++i) x[i] += dt * bodies[i].v;
    min_gap = std::min(min_gap, x[0].z() - r);
    for (int i = 0; i + 1 < n; ++i) min_gap = std::min(min_gap, (x[i + 1] - x[i]).norm() - 2 * r);
  }
  const double bound = 2000 * kRestingVelocityTolerance * (g * dt) * dt;
  EXPECT_GE(min_gap, -bound) << "bound " << bound;
  EXPECT_LT(-min_gap, 1e-11 * r);
}

TEST(ContactSolver, ShockPropagationHoldsAPyramidUnderGravity)
{
  // a square pyramid of 5 spheres on a floor (4 touching at the base, 1 in their hollow), inelastic
  // with friction, every sphere falling at g dt: after one solve no contact may approach, whatever
  // the number of Gauss-Seidel passes allowed
  const double r = 0.5, g = 9.81, dt = 1e-3;
  std::vector<Vec3> x = {Vec3(0, 0, r), Vec3(2 * r, 0, r), Vec3(0, 2 * r, r), Vec3(2 * r, 2 * r, r),
                         Vec3(r, r, r + std::sqrt(2.0) * r)};
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  for (int passes : {1, 3, 50}) {
    std::vector<Body> bodies(5, Body::sphere(Vec3(0, 0, -g * dt), Vec3::Zero(), 1.0, r));
    std::vector<SolverContact> contacts;
    std::vector<double> heights;
    for (int i = 0; i < 5; i++) {
      heights.push_back(x[i].z());
      if (i < 4) contacts.push_back(floor_contact(i, x[i], r, 0.9, 0.3, wet));
      for (int j = i + 1; j < 5; j++)
        if ((x[j] - x[i]).norm() < 2 * r * (1 + 1e-9))
          contacts.push_back(pair_contact(i, j, x[i], x[j], r, r, 0.9, 0.3, wet));
    }
    SolverOptions options;
    options.dt = dt;
    options.max_sweeps = passes;
    options.heights = &heights;
    options.resting_velocity = 4 * g * dt;
    const SolveResult res = resolve_contacts(bodies, contacts, options);
    EXPECT_TRUE(res.converged()) << passes << " passes";
    EXPECT_TRUE(res.shock_propagation);
    for (const SolverContact &c : contacts) {
      const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
      const double c0 =
          contact_velocity(bodies[c.body1], b2, c.contact.normal).dot(c.contact.normal);
      EXPECT_LE(c0, kRestingVelocityTolerance * g * dt)
          << "contact " << c.body1 << "-" << c.body2 << " after " << passes << " passes";
    }
    EXPECT_GE(res.energy_dissipated, 0.0);
  }
}

TEST(ContactSolver, ShockPropagationTakesALevelAfterTheLevelItRestsOn)
{
  // Sphere 0 on the floor carries sphere 1; from sphere 1 a chain of near-horizontal contacts
  // (|n . up| < 0.5: one level) runs down to a small sphere 4 on the floor, lower than sphere 0.
  // The chain's level rests on sphere 0's, so it must be resolved after it although its lowest
  // body is lower: resolved first and held fixed, its sphere 1 (still falling: sphere 0 is not
  // its support in that level) would press sphere 0 into the floor, which no velocity of sphere 0
  // meets (the cubic array of bench/bed_profile.py, where this left contacts approaching for
  // all 50 rounds of a step). Every sphere falling at g dt: after one solve no contact may
  // approach.
  const double g = 9.81, dt = 1e-3;
  const std::vector<double> r = {0.5, 0.5, 0.5, 0.5, 0.25};
  std::vector<Vec3> x(5);
  x[0] = Vec3(0, 0, 0.5);
  x[1] = Vec3(0, 0, 1.5);
  // each link of the chain dropping by less than half its length
  auto link = [&](int from, int to, double drop) {
    const double length = r[from] + r[to];
    x[to] = x[from] + Vec3(std::sqrt(length * length - drop * drop), 0, -drop);
  };
  link(1, 2, 0.45);
  link(2, 3, 0.49);
  link(3, 4, x[3].z() - r[4]);    // down to the floor
  ASSERT_LT(std::fabs(x[4].z() - x[3].z()) / (r[3] + r[4]), 0.5);
  ASSERT_GT(x[3].z() - r[3], 0.0);    // sphere 3 clear of the floor
  ASSERT_LT(x[4].z(), x[0].z());
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  for (double f : {0.0, 0.3}) {
    std::vector<Body> bodies;
    std::vector<double> heights;
    for (int i = 0; i < 5; i++) {
      bodies.push_back(Body::sphere(Vec3(0, 0, -g * dt), Vec3::Zero(), 1.0, r[i]));
      heights.push_back(x[i].z());
    }
    std::vector<SolverContact> contacts = {
        floor_contact(0, x[0], r[0], 0.9, f, wet),
        pair_contact(0, 1, x[0], x[1], r[0], r[1], 0.9, f, wet),
        pair_contact(1, 2, x[1], x[2], r[1], r[2], 0.9, f, wet),
        pair_contact(2, 3, x[2], x[3], r[2], r[3], 0.9, f, wet),
        pair_contact(3, 4, x[3], x[4], r[3], r[4], 0.9, f, wet),
        floor_contact(4, x[4], r[4], 0.9, f, wet)};
    for (const SolverContact &c : contacts) ASSERT_NEAR(c.gap, 0.0, 1e-12);
    SolverOptions options;
    options.dt = dt;
    options.max_sweeps = 50;
    options.heights = &heights;
    options.resting_velocity = 4 * g * dt;
    const SolveResult res = resolve_contacts(bodies, contacts, options);
    EXPECT_TRUE(res.converged()) << "f = " << f;
    for (const SolverContact &c : contacts) {
      const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
      const double c0 =
          contact_velocity(bodies[c.body1], b2, c.contact.normal).dot(c.contact.normal);
      EXPECT_LE(c0, kRestingVelocityTolerance * g * dt)
          << "contact " << c.body1 << "-" << c.body2 << ", f = " << f;
    }
    EXPECT_GE(res.energy_dissipated, 0.0);
  }
}

TEST(ContactSolver, RestingPyramidInABoxDoesNotSpin)
{
  // a square pyramid of 5 spheres in a box that fits the base (4 spheres touching each other, the
  // floor and two walls each, 1 in their hollow), with friction, stepped under gravity (drift,
  // contacts from the new positions, resolution): the normal impulses alone hold it (the box keeps
  // the base from spreading), so at rest no sphere moves or spins. The resting impulses are the
  // bed's every step; if their friction acts before the normal impulses of the other contacts of a
  // sphere have stopped it (sequential impacts), it leaves the top sphere and the base a spin of
  // order g dt / R each step that no contact takes back (a spin about a resting sphere's contact
  // normals costs no slip), and in a fluid the spinning surfaces drive a steady flow. Bounds: surface speed omega R and speed below 1e-4 of g dt over the last half (ten
  // times the resting solve's convergence, 1e-5 of its first pass's change; impacts applied in
  // turn gave 0.07 g dt for both), no sphere displaced by more than 1e-9 R; each step's solve starts
  // from the last step's impulses (warm start, as fix wet/stereo does).
  const double r = 0.5, g = 9.81, dt = 1e-3;
  const std::vector<Vec3> x0 = {Vec3(r, r, r), Vec3(3 * r, r, r), Vec3(r, 3 * r, r),
                                Vec3(3 * r, 3 * r, r), Vec3(2 * r, 2 * r, r + std::sqrt(2.0) * r)};
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  for (double f : {0.1, 0.3, 1.0}) {
    std::vector<Vec3> x = x0;
    std::vector<Body> bodies(5, Body::sphere(Vec3::Zero(), Vec3::Zero(), 1.0, r));
    auto wall = [&](int i, const Vec3 &normal, double gap) {
      return wall_contact(i, normal, gap, r, 0.9, f, wet);
    };
    double spin = 0.0, speed = 0.0, moved = 0.0;
    int most_sweeps = 0;
    std::vector<Vec3> warm;    // the last step's resting impulses, as fix wet/stereo keeps them
    const int steps = 400;
    for (int step = 0; step < steps; step++) {
      for (Body &b : bodies) b.v.z() -= g * dt;
      std::vector<double> heights;
      std::vector<SolverContact> contacts;
      for (int i = 0; i < 5; i++) {
        heights.push_back(x[i].z());
        if (i < 4) {
          contacts.push_back(wall(i, Vec3(0, 0, -1), x[i].z() - r));
          contacts.push_back(x[i].x() < 2 * r ? wall(i, Vec3(-1, 0, 0), x[i].x() - r)
                                              : wall(i, Vec3(1, 0, 0), 4 * r - r - x[i].x()));
          contacts.push_back(x[i].y() < 2 * r ? wall(i, Vec3(0, -1, 0), x[i].y() - r)
                                              : wall(i, Vec3(0, 1, 0), 4 * r - r - x[i].y()));
        }
        for (int j = i + 1; j < 5; j++)
          if ((x[j] - x[i]).norm() < 2 * r * 1.01)
            contacts.push_back(pair_contact(i, j, x[i], x[j], r, r, 0.9, f, wet));
      }
      SolverOptions options;
      options.dt = dt;
      options.max_sweeps = 50;
      options.heights = &heights;
      options.resting_velocity = 4 * g * dt;
      if (warm.size() == contacts.size())
        for (std::size_t k = 0; k < contacts.size(); k++) contacts[k].warm_impulse = warm[k];
      const SolveResult res = resolve_contacts(bodies, contacts, options);
      ASSERT_TRUE(res.converged()) << "f " << f << " step " << step;
      warm = res.resting_impulse;
      if (step >= steps / 2) most_sweeps = std::max(most_sweeps, res.resting_sweeps);
      for (int i = 0; i < 5; i++) {
        x[i] += dt * bodies[i].v;
        moved = std::max(moved, (x[i] - x0[i]).norm());
        if (step >= steps / 2) {
          spin = std::max(spin, r * bodies[i].omega.norm());
          speed = std::max(speed, bodies[i].v.norm());
        }
      }
    }
    EXPECT_LT(spin, 1e-4 * g * dt) << "f " << f;
    EXPECT_LT(speed, 1e-4 * g * dt) << "f " << f;
    EXPECT_LT(moved, 1e-9 * r) << "f " << f;
    // started from the last step's impulses, the solve of a bed at rest needs a pass or two
    EXPECT_LE(most_sweeps, 3) << "f " << f;
  }
}

TEST(ContactSolver, ARowTheShockPassTakesComesToRestWithoutSpinOrHanging)
{
  // the third layer of bench/bed64_fluid.py in one row: four touching spheres along x between a
  // wall (x = 0) and nothing, each over a heavy sphere of the layer below; the last one sits off
  // centre in its hollow (contact normal 30 degrees from the vertical) within the detection gap,
  // the others 1.05 detection gaps above theirs. Stepped under gravity with warm starts, the
  // resting solve leaves the row approaching and the shock-propagation pass takes it. When it
  // moved the row as one body (the frictionless plastic limit of a rigid row) and kept the spins
  // the resting solve's friction had given against the relative fall that the common velocity
  // took away: R |omega| 0.28 g dt (f 0.1) and 0.67 g dt (f 0.3 and 1) in every step of the last
  // 200, for ever (in the bed the fluid's torque balanced it at 1.2e-4 m/s: the fluid never came to
  // rest); with the spins set to 0, the row hung on its one tilted support for 170-210 steps, the
  // others 1.05 gaps above theirs, although statics let friction hold them only from f = 0.58 on
  // (the support presses the row against the wall with about 0.87 of a weight; the two spheres
  // between neighbours need 2 f N above their weight). The pass now projects each body's own
  // velocity (the exact frictionless projection of the level, from the common velocity): the row
  // comes down onto its supports within 100 steps at f 0.1 and 0.3 (every sphere within the
  // detection gap of its support; expected within 150) and stays 1.02 gaps up at f 1, held by
  // friction. Expected: over the last 200 of 1000 steps no spin (below 1e-9 g dt) and no motion
  // (1e-9 R), no overlap.
  const double r = 0.5, g = 9.81, dt = 1e-3, threshold = 0.1;
  const int n = 4, steps = 1000;
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  wet.gap_threshold = threshold;
  for (double f : {0.1, 0.3, 1.0}) {
    std::vector<Vec3> x;
    for (int i = 0; i < n; i++) x.emplace_back(r + 2 * r * i, 0, 2.0);
    const double tilt = M_PI / 6;
    for (int i = 0; i < n; i++) {
      const Vec3 normal = i == n - 1 ? Vec3(-std::sin(tilt), 0, std::cos(tilt)) : Vec3::UnitZ();
      const double gap = i == n - 1 ? 0.5 * threshold : 1.05 * threshold;
      x.push_back(x[i] - (2 * r + gap) * normal);
    }
    std::vector<Body> bodies;
    for (int i = 0; i < 2 * n; i++)
      bodies.push_back(Body::sphere(Vec3::Zero(), Vec3::Zero(), i < n ? 1.0 : 1e15, r));
    std::vector<Vec3> warm, x_late;
    double spin = 0.0, moved = 0.0, lowest = INFINITY;
    int projections = 0, landed = -1;    // the first step with every sphere on its support
    for (int step = 0; step < steps; step++) {
      for (int i = 0; i < n; i++) bodies[i].v.z() -= g * dt;
      for (int i = n; i < 2 * n; i++) bodies[i] = Body::sphere(Vec3::Zero(), Vec3::Zero(), 1e15, r);
      std::vector<double> heights;
      for (const Vec3 &p : x) heights.push_back(p.z());
      std::vector<SolverContact> contacts = {
          wall_contact(0, Vec3(-1, 0, 0), x[0].x() - r, r, 0.9, f, wet)};
      for (int i = 0; i < 2 * n; i++)
        for (int j = i + 1; j < 2 * n; j++)
          if ((x[j] - x[i]).norm() < 2 * r + 2 * threshold)
            contacts.push_back(pair_contact(i, j, x[i], x[j], r, r, 0.9, f, wet));
      if (warm.size() == contacts.size())
        for (std::size_t k = 0; k < contacts.size(); k++) contacts[k].warm_impulse = warm[k];
      SolverOptions options;
      options.dt = dt;
      options.heights = &heights;
      options.resting_velocity = 4 * g * dt;
      const SolveResult res = resolve_contacts(bodies, contacts, options);
      ASSERT_TRUE(res.converged()) << "f " << f << " step " << step;
      warm = res.resting_impulse;
      if (step < 100) projections += res.projections;
      for (int i = 0; i < n; i++) x[i] += dt * bodies[i].v;
      if (step == steps - 200) x_late = x;
      if (step > steps - 200)
        for (int i = 0; i < n; i++) {
          spin = std::max(spin, r * bodies[i].omega.norm());
          moved = std::max(moved, (x[i] - x_late[i]).norm());
        }
      double highest = 0.0;
      for (int i = 0; i < n; i++) {
        lowest = std::min(lowest, (x[i] - x[n + i]).norm() - 2 * r);
        highest = std::max(highest, (x[i] - x[n + i]).norm() - 2 * r);
      }
      if (landed < 0 && highest < threshold) landed = step;
    }
    EXPECT_GT(projections, 0) << "f " << f << ": the case must take the pass's projection";
    if (f < 0.5) {
      EXPECT_GE(landed, 0) << "f " << f << ": a sphere hangs above its support";
      EXPECT_LE(landed, 150) << "f " << f << ": a sphere hung above its support";
    }
    EXPECT_GE(lowest, 0.0) << "f " << f;
    EXPECT_LT(spin, 1e-9 * g * dt) << "f " << f;
    EXPECT_LT(moved, 1e-9 * r) << "f " << f;
  }
}

TEST(ContactSolver, NearlyTouchingContactsOfARestingPileAreHeldClosed)
{
  // A pile in a box, stepped under gravity with warm starts as fix wet/stereo does: a base of
  // 3 x 3 spheres on the floor, 2 x 2 in its hollows, 1 on top, each sphere started a small
  // pseudo-random gap (up to 1e-9 R) above where it touches. Such nearly touching contacts let
  // the resting solve's approach up to gap / dt, targets of order 1e-9 to 1e-6 of g dt that no
  // rigid motion of the bodies meets; with closed_gap (what gravity adds in 4 steps, times dt,
  // as the fix sets it) they are held at 0 and, from the second step on, the solve started
  // from the last step's impulses confirms them in one pass or two. Expected over the last
  // half of 400 steps: at most 2 resting sweeps a step, no sphere moving faster than 1e-6 g dt
  // or spinning (R |omega| below 1e-6 g dt), none moved by more than 2e-9 R, no overlap beyond
  // round-off (1e-12 R). Measured: 1 sweep, 2e-16 g dt, 2e-16 g dt, 4e-10 R, 4e-16 R; with
  // closed_gap 0: 4 sweeps, speed 7.6e-6 g dt and spin 8.0e-5 g dt (creeping and spinning).
  const double r = 0.5, g = 9.81, dt = 1e-3, f = 0.3;
  std::vector<Vec3> x;
  unsigned seed = 12345;
  auto jitter = [&]() {
    seed = seed * 1103515245u + 12345u;
    return 1e-9 * r * ((seed >> 8) % 1000) / 1000.0;
  };
  const double lift = std::sqrt(2.0) * r;    // a layer in the hollows of the one below
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) x.emplace_back(r + 2 * r * i, r + 2 * r * j, r + jitter());
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      x.emplace_back(2 * r + 2 * r * i, 2 * r + 2 * r * j, r + lift + 1e-9 * r + jitter());
  x.emplace_back(3 * r, 3 * r, r + 2 * lift + 2e-9 * r + jitter());
  const std::vector<Vec3> x0 = x;
  const int n = static_cast<int>(x.size());
  const double side = 6 * r;
  ImpactModel wet;
  wet.law = RestitutionLaw::linear(10.0);
  wet.mu = 1.0;
  std::vector<Body> bodies(n, Body::sphere(Vec3::Zero(), Vec3::Zero(), 1.0, r));
  std::vector<Vec3> warm;
  double speed = 0.0, spin = 0.0, moved = 0.0, overlap = 0.0;
  int most_sweeps = 0;
  const int steps = 400;
  for (int step = 0; step < steps; step++) {
    for (Body &b : bodies) b.v.z() -= g * dt;
    std::vector<double> heights;
    std::vector<SolverContact> contacts;
    for (int i = 0; i < n; i++) {
      heights.push_back(x[i].z());
      const double margin = 1e-3 * r;
      if (x[i].z() - r < margin) contacts.push_back(wall_contact(i, Vec3(0, 0, -1), x[i].z() - r, r, 0.9, f, wet));
      if (x[i].x() - r < margin) contacts.push_back(wall_contact(i, Vec3(-1, 0, 0), x[i].x() - r, r, 0.9, f, wet));
      if (side - r - x[i].x() < margin) contacts.push_back(wall_contact(i, Vec3(1, 0, 0), side - r - x[i].x(), r, 0.9, f, wet));
      if (x[i].y() - r < margin) contacts.push_back(wall_contact(i, Vec3(0, -1, 0), x[i].y() - r, r, 0.9, f, wet));
      if (side - r - x[i].y() < margin) contacts.push_back(wall_contact(i, Vec3(0, 1, 0), side - r - x[i].y(), r, 0.9, f, wet));
      for (int j = i + 1; j < n; j++)
        if ((x[j] - x[i]).norm() < 2 * r + margin)
          contacts.push_back(pair_contact(i, j, x[i], x[j], r, r, 0.9, f, wet));
    }
    for (const SolverContact &c : contacts) overlap = std::max(overlap, -c.gap / r);
    SolverOptions options;
    options.dt = dt;
    options.heights = &heights;
    options.resting_velocity = 4 * g * dt;
    options.closed_gap = options.resting_velocity * dt;
    if (warm.size() == contacts.size())
      for (std::size_t k = 0; k < contacts.size(); k++) contacts[k].warm_impulse = warm[k];
    const SolveResult res = resolve_contacts(bodies, contacts, options);
    ASSERT_TRUE(res.converged()) << "step " << step;
    warm = res.resting_impulse;
    for (int i = 0; i < n; i++) x[i] += dt * bodies[i].v;
    if (step >= steps / 2) {
      most_sweeps = std::max(most_sweeps, res.resting_sweeps);
      for (int i = 0; i < n; i++) {
        speed = std::max(speed, bodies[i].v.norm());
        spin = std::max(spin, r * bodies[i].omega.norm());
        moved = std::max(moved, (x[i] - x0[i]).norm());
      }
    }
  }
  std::printf("closed gap: most sweeps %d, speed %.3g g dt, spin %.3g g dt, moved %.3g R, "
              "overlap %.3g R\n", most_sweeps, speed / (g * dt), spin / (g * dt), moved / r, overlap);
  EXPECT_LE(most_sweeps, 2);
  EXPECT_LT(speed, 1e-6 * g * dt);
  EXPECT_LT(spin, 1e-6 * g * dt);
  EXPECT_LT(moved, 2e-9 * r);
  EXPECT_LT(overlap, 1e-12);
}

TEST(ContactSolver, FastImpactsAreNotLeftToShockPropagation)
{
  // a cradle at speed 1 with resting speed 1e-3: every impact is resolved by Gauss-Seidel passes with
  // the restitution law (e = 1 here), so momentum goes down the row exactly
  const double r = 0.5;
  std::vector<Body> bodies;
  std::vector<Vec3> x;
  std::vector<double> heights;
  for (int i = 0; i < 6; i++) {
    x.emplace_back(i * 2 * r, 0, 0);
    heights.push_back(0.0);
    bodies.push_back(Body::sphere(Vec3(i == 0 ? 1.0 : 0.0, 0, 0), Vec3::Zero(), 1.0, r));
  }
  std::vector<SolverContact> contacts;
  for (int i = 4; i >= 0; --i)
    contacts.push_back(pair_contact(i, i + 1, x[i], x[i + 1], r, r, 1.0, 0.0, dry_model()));
  SolverOptions options;
  options.dt = 0.01;
  options.heights = &heights;
  options.resting_velocity = 1e-3;
  const SolveResult res = resolve_contacts(bodies, contacts, options);
  EXPECT_FALSE(res.shock_propagation);
  EXPECT_NEAR(bodies[5].v.x(), 1.0, 1e-15);
  for (int i = 0; i < 5; i++) EXPECT_NEAR(bodies[i].v.norm(), 0.0, 1e-15);
}

// The rebound window's impulse undoes the normal part of the fluid's relative acceleration and
// nothing else: the pair's momentum, the tangential relative velocity and, for a wall, the sphere's
// tangential velocity are those the fluid gave.
TEST(ReboundImpulse, UndoesTheNormalRelativeChangeAndConservesThePairsMomentum)
{
  const double m1 = 2.0, m2 = 0.5, dt = 0.1;
  const Vec3 n = Vec3(1.0, 2.0, -2.0).normalized();
  const Vec3 a1(0.3, -0.7, 0.2), a2(-1.1, 0.4, 0.9);
  const Vec3 v1(0.2, 0.1, 0.0), v2(0.5, -0.3, 0.4);
  // the fluid's change over the step, then the impulse
  const Vec3 u1 = v1 + dt * a1, u2 = v2 + dt * a2;
  const double p = rebound_impulse(1.0 / m1, 1.0 / m2, n, a1, a2, dt);
  const Vec3 w1 = u1 - p / m1 * n, w2 = u2 + p / m2 * n;
  EXPECT_NEAR((w2 - w1).dot(n), (v2 - v1).dot(n), 1e-15);
  const Vec3 t_before = (u2 - u1) - (u2 - u1).dot(n) * n,
             t_after = (w2 - w1) - (w2 - w1).dot(n) * n;
  EXPECT_NEAR((t_after - t_before).norm(), 0.0, 1e-15);
  EXPECT_NEAR((m1 * w1 + m2 * w2 - m1 * u1 - m2 * u2).norm(), 0.0, 1e-15);
  // a wall (body 2, infinite mass, no acceleration): the sphere's normal velocity is restored
  const double q = rebound_impulse(1.0 / m1, 0.0, n, a1, Vec3::Zero(), dt);
  const Vec3 s = u1 - q / m1 * n;
  EXPECT_NEAR(s.dot(n), v1.dot(n), 1e-15);
  EXPECT_NEAR((s - s.dot(n) * n - (u1 - u1.dot(n) * n)).norm(), 0.0, 1e-15);
  EXPECT_EQ(rebound_impulse(0.0, 0.0, n, a1, a2, dt), 0.0);
}

namespace {

// A jittered cubic cluster of spheres (d = 1) with gaps of 0 to 0.02 d on a floor, random
// velocities of size `speed` (and spins of speed / R), e_dry 0.8, f 0.3: the contacts a sweep
// meets in a dense collision-rich box or, at small speeds, in a bed.
struct Cluster {
  std::vector<Body> bodies;
  std::vector<double> heights;
  std::vector<SolverContact> contacts;
  std::vector<ContactKey> keys;
};

Cluster cluster(int side, double speed, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), gap(0.0, 0.02);
  const double r = 0.5;
  Cluster c;
  std::vector<Vec3> x;
  for (int k = 0; k < side; k++)
    for (int j = 0; j < side; j++)
      for (int i = 0; i < side; i++) {
        const double pitch = 1.0 + gap(rng);
        x.emplace_back(i * pitch + 0.003 * u(rng), j * pitch + 0.003 * u(rng),
                       r + gap(rng) + k * pitch);
        const Vec3 v(speed * u(rng), speed * u(rng), speed * u(rng) - 0.5 * speed);
        const Vec3 w(speed * u(rng) / r, speed * u(rng) / r, speed * u(rng) / r);
        c.bodies.push_back(Body::sphere(v, w, 1.0 + 0.2 * u(rng), r));
        c.heights.push_back(x.back().z());
      }
  const ImpactModel model = dry_model(0.01);
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; i++) {
    if (x[i].z() - r < 0.03) {
      c.contacts.push_back(floor_contact(i, x[i], r, 0.8, 0.3, model));
      c.keys.push_back({i + 1, -1});
    }
    for (int j = i + 1; j < n; j++)
      if ((x[j] - x[i]).norm() < 2 * r + 0.03) {
        c.contacts.push_back(pair_contact(i, j, x[i], x[j], r, r, 0.8, 0.3, model));
        c.keys.push_back({i + 1, j + 1});
      }
  }
  return c;
}

std::vector<std::array<int, 2>> ends(const std::vector<SolverContact> &contacts)
{
  std::vector<std::array<int, 2>> out;
  for (const SolverContact &c : contacts) out.push_back({c.body1, c.body2});
  return out;
}

// the pass order with the contacts of each colour in reverse
std::vector<int> reversed_within(const std::vector<int> &order, const std::vector<int> &color)
{
  std::vector<int> out = order;
  for (std::size_t a = 0; a < out.size();) {
    std::size_t b = a;
    while (b < out.size() && color[out[b]] == color[out[a]]) b++;
    std::reverse(out.begin() + a, out.begin() + b);
    a = b;
  }
  return out;
}

bool same_bits(const std::vector<Body> &a, const std::vector<Body> &b)
{
  for (std::size_t k = 0; k < a.size(); k++)
    for (int d = 0; d < 3; d++)
      if (a[k].v[d] != b[k].v[d] || a[k].omega[d] != b[k].omega[d]) return false;
  return true;
}

}    // namespace

// The collision styles pass the contacts in the colour order of their keys (contact_coloring.h).
// Contacts of one colour share no body, so a pass gives the same bits whatever the order within
// each colour: what makes the passes of ranks that each apply their own contacts of a colour the
// serial passes. Checked for the impact passes of a collision-rich cluster and for the resting
// solve (with shock propagation) of a slow one, and for the resting solve alone (every approach
// below the resting velocity: no impact pass applies anything); a "colouring" of one colour fails
// each.
TEST(ContactSolver, APassInColourOrderDoesNotDependOnTheOrderWithinAColour)
{
  for (const int scene : {0, 1, 2}) {
    const double speed = scene == 0 ? 1.0 : 0.01;
    const Cluster c = cluster(5, speed, 7);
    const int n = static_cast<int>(c.bodies.size());
    const std::vector<int> color = color_contacts(c.keys, ends(c.contacts), n);
    ASSERT_GT(*std::max_element(color.begin(), color.end()), 4) << "a network of many colours";
    const std::vector<int> order = colored_order(color, c.keys);
    const std::vector<int> reversed = reversed_within(order, color);
    ASSERT_NE(order, reversed);
    SolverOptions options;
    options.dt = 0.01;
    options.max_sweeps = 50;
    if (scene > 0) {    // a bed: the slow approaches go to the resting solve
      options.heights = &c.heights;
      options.resting_velocity = scene == 1 ? 2 * speed : 1e9;
      options.closed_gap = 1e-4;
    }
    std::vector<Body> a = c.bodies, b = c.bodies;
    options.order = &order;
    const SolveResult ra = resolve_contacts(a, c.contacts, options);
    options.order = &reversed;
    const SolveResult rb = resolve_contacts(b, c.contacts, options);
    ASSERT_GT(ra.impacts.size(), 20u) << "scene " << scene;
    if (scene > 0) {
      EXPECT_GT(ra.resting_sweeps, 1) << "the resting solve ran passes";
    }
    if (scene == 2) {
      for (const ResolvedImpact &r : ra.impacts) ASSERT_TRUE(r.shock) << "no impact-law impact";
    }
    EXPECT_TRUE(same_bits(a, b)) << "scene " << scene;
    EXPECT_EQ(ra.sweeps, rb.sweeps);
    EXPECT_EQ(ra.resting_sweeps, rb.resting_sweeps);
    EXPECT_EQ(ra.impacts.size(), rb.impacts.size());

    // the same reversal of an order that is not a colouring changes the bits
    std::vector<int> one(c.contacts.size(), 0), plain(c.contacts.size());
    for (std::size_t k = 0; k < plain.size(); k++) plain[k] = static_cast<int>(k);
    const std::vector<int> plain_reversed = reversed_within(plain, one);
    std::vector<Body> p = c.bodies, q = c.bodies;
    options.order = &plain;
    resolve_contacts(p, c.contacts, options);
    options.order = &plain_reversed;
    resolve_contacts(q, c.contacts, options);
    EXPECT_FALSE(same_bits(p, q)) << "scene " << scene;
  }
}
