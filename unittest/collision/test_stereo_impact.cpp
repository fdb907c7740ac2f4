// Unit tests of the stereomechanical impact law (seed paper Sec. 2.2, Eqs. 5-58), no LAMMPS.
// Conventions: n points from body 1 to body 2; P acts on body 2, -P on body 1.

#include "stereo_impact.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace WETLB::Collision;

namespace {

struct Pair {
  Body b1, b2;
  Contact contact;
  Vec3 x1, x2;    // centres, x2 = x1 + (R1 + R2) n
};

class Random {
 public:
  explicit Random(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(gen_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  Vec3 vector(double scale) { return scale * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)); }
  Vec3 unit()
  {
    Vec3 v;
    do v = vector(1.0);
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }
  Eigen::Matrix3d rotation()
  {
    return Eigen::Quaterniond(
               Eigen::Vector4d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1))
                   .normalized())
        .toRotationMatrix();
  }

 private:
  std::mt19937 gen_;
};

// a random approaching pair; mass ratio m1/m2 = mass_ratio
Pair random_pair(Random &rng, double mass_ratio = -1.0, double e_dry = -1.0, double friction = -1.0)
{
  Pair p;
  const Vec3 n = rng.unit();
  const double r1 = rng.uniform(0.2, 2.0), r2 = rng.uniform(0.2, 2.0);
  const double m2 = rng.uniform(0.5, 3.0);
  const double m1 = mass_ratio > 0 ? mass_ratio * m2 : rng.uniform(0.5, 3.0);
  p.b1 = Body::sphere(rng.vector(1.0), rng.vector(2.0), m1, r1);
  p.b2 = Body::sphere(rng.vector(1.0), rng.vector(2.0), m2, r2);
  // make sure they approach
  const double c0 = contact_velocity(p.b1, p.b2, n).dot(n);
  if (c0 < 0.05) p.b1.v += (0.05 - c0 + rng.uniform(0.0, 1.0)) * n;
  p.contact.normal = n;
  p.contact.reduced_radius = reduced(r1, r2);
  p.contact.e_dry = e_dry >= 0 ? e_dry : rng.uniform(0.0, 1.0);
  p.contact.friction = friction >= 0 ? friction : rng.uniform(0.0, 0.8);
  p.x1 = rng.vector(3.0);
  p.x2 = p.x1 + (r1 + r2) * n;
  return p;
}

double mass(const Body &b)
{
  return 1.0 / b.inv_mass;
}
double inertia(const Body &b)
{
  return kSphereInertiaFactor * mass(b) * b.radius * b.radius;
}

Vec3 angular_momentum_about(const Vec3 &point, const Body &b, const Vec3 &x)
{
  return mass(b) * (x - point).cross(b.v) + inertia(b) * b.omega;
}

const RestitutionLaw kDry = RestitutionLaw::dry();
constexpr double kMu = 1.0;

Impact collide(Pair &p, const RestitutionLaw &law = kDry, double mu = kMu)
{
  const Impact imp = stereomechanical_impact(p.b1, p.b2, p.contact, law, mu);
  apply_impulse(p.b1, p.b2, p.contact.normal, imp.impulse);
  return imp;
}

// The closed forms of the paper, Eqs. 27 and 32-58, in the paper's local frame (z = n, x along the
// tangential velocity of particle 1, y = z cross x). Returns the post-impact bodies.
std::pair<Body, Body> paper_closed_form(const Body &b1, const Body &b2, const Contact &c, double e)
{
  const Vec3 z = c.normal;
  Vec3 t = b1.v - b1.v.dot(z) * z;
  if (t.norm() < 1e-12 * b1.v.norm()) t = z.unitOrthogonal();
  const Vec3 x = t.normalized();
  const Vec3 y = z.cross(x);
  auto local = [&](const Vec3 &w) {
    return Vec3(w.dot(x), w.dot(y), w.dot(z));
  };
  auto global = [&](const Vec3 &w) {
    return Vec3(w[0] * x + w[1] * y + w[2] * z);
  };
  const Vec3 u1 = local(b1.v), u2 = local(b2.v), w1 = local(b1.omega), w2 = local(b2.omega);
  const double r1 = b1.radius, r2 = b2.radius;
  // Eq. 17
  const double sx = u1[0] - u2[0] + r2 * w2[1] + r1 * w1[1];
  const double sy = u1[1] - u2[1] - r2 * w2[0] - r1 * w1[0];
  const double c0 = u1[2] - u2[2];
  const double s0 = std::hypot(sx, sy);
  const double theta0 = std::atan2(sy, sx);
  const double M = b2.is_wall() ? 0.0 : mass(b1) / mass(b2);
  const double tan_gamma = 2.0 * s0 / (7.0 * c0 * (1.0 + e));    // Eq. 27
  Vec3 U1 = u1, U2 = u2, W1 = w1, W2 = w2;
  if (c.friction >= tan_gamma) {    // Eqs. 32-43
    U1[0] -= 2.0 / (7.0 * (1 + M)) * s0 * std::cos(theta0);
    U1[1] -= 2.0 / (7.0 * (1 + M)) * s0 * std::sin(theta0);
    U1[2] -= (1 + e) / (1 + M) * c0;
    W1[0] += 5.0 / (7.0 * r1 * (1 + M)) * s0 * std::sin(theta0);
    W1[1] -= 5.0 / (7.0 * r1 * (1 + M)) * s0 * std::cos(theta0);
    if (!b2.is_wall()) {
      U2[0] += 2.0 * M / (7.0 * (1 + M)) * s0 * std::cos(theta0);
      U2[1] += 2.0 * M / (7.0 * (1 + M)) * s0 * std::sin(theta0);
      U2[2] += M * (1 + e) / (1 + M) * c0;
      W2[0] += 5.0 * M / (7.0 * r2 * (1 + M)) * s0 * std::sin(theta0);
      W2[1] -= 5.0 * M / (7.0 * r2 * (1 + M)) * s0 * std::cos(theta0);
    }
  } else {    // Eqs. 47-58
    const double f = c.friction;
    U1[0] -= f * std::cos(theta0) * (1 + e) / (1 + M) * c0;
    U1[1] -= f * std::sin(theta0) * (1 + e) / (1 + M) * c0;
    U1[2] -= (1 + e) / (1 + M) * c0;
    W1[0] += f * std::sin(theta0) * 5.0 * (1 + e) / (2.0 * r1 * (1 + M)) * c0;
    W1[1] -= f * std::cos(theta0) * 5.0 * (1 + e) / (2.0 * r1 * (1 + M)) * c0;
    if (!b2.is_wall()) {
      U2[0] += f * std::cos(theta0) * M * (1 + e) / (1 + M) * c0;
      U2[1] += f * std::sin(theta0) * M * (1 + e) / (1 + M) * c0;
      U2[2] += M * (1 + e) / (1 + M) * c0;
      W2[0] += f * std::sin(theta0) * 5.0 * M * (1 + e) / (2.0 * r2 * (1 + M)) * c0;
      W2[1] -= f * std::cos(theta0) * 5.0 * M * (1 + e) / (2.0 * r2 * (1 + M)) * c0;
    }
  }
  Body a = b1, b = b2;
  a.v = global(U1);
  a.omega = global(W1);
  b.v = global(U2);
  b.omega = global(W2);
  return {a, b};
}

double velocity_scale(const Pair &p)
{
  return p.b1.v.norm() + p.b2.v.norm() + p.b1.radius * p.b1.omega.norm() +
      p.b2.radius * p.b2.omega.norm();
}

}    // namespace

TEST(StereoImpact, MatchesPaperClosedForms)
{
  Random rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    Pair p = random_pair(rng);
    const auto expected = paper_closed_form(p.b1, p.b2, p.contact, p.contact.e_dry);
    const double scale = velocity_scale(p);
    collide(p);
    const double dev =
        std::max({(p.b1.v - expected.first.v).norm(), (p.b2.v - expected.second.v).norm(),
                  p.b1.radius * (p.b1.omega - expected.first.omega).norm(),
                  p.b2.radius * (p.b2.omega - expected.second.omega).norm()}) /
        scale;
    worst = std::max(worst, dev);
  }
  EXPECT_LT(worst, 1e-13) << "largest relative deviation from Eqs. 32-58";
  RecordProperty("max_relative_deviation_from_closed_forms", std::to_string(worst));
}

TEST(StereoImpact, ConservesLinearMomentum)
{
  Random rng(1);
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng);
    const Vec3 before = mass(p.b1) * p.b1.v + mass(p.b2) * p.b2.v;
    const double scale = mass(p.b1) * p.b1.v.norm() + mass(p.b2) * p.b2.v.norm();
    collide(p);
    const Vec3 after = mass(p.b1) * p.b1.v + mass(p.b2) * p.b2.v;
    ASSERT_LT((after - before).norm(), 1e-14 * scale) << "trial " << trial;
  }
}

TEST(StereoImpact, ConservesAngularMomentumAboutContactPoint)
{
  Random rng(2);
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng);
    const Vec3 xc = p.x1 + p.b1.radius * p.contact.normal;
    auto total = [&] {
      return Vec3(angular_momentum_about(xc, p.b1, p.x1) + angular_momentum_about(xc, p.b2, p.x2));
    };
    const Vec3 before = total();
    const double scale = (mass(p.b1) + mass(p.b2)) * velocity_scale(p) * 4.0;
    collide(p);
    ASSERT_LT((total() - before).norm(), 1e-14 * scale) << "trial " << trial;
    // and each body's angular momentum about the contact point, since its impulse acts there
    // (Eqs. 8-10 and 14-16 hold separately)
  }
}

TEST(StereoImpact, EachBodyConservesAngularMomentumAboutContactPoint)
{
  Random rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    Pair p = random_pair(rng);
    const Vec3 xc = p.x1 + p.b1.radius * p.contact.normal;
    const Vec3 l1 = angular_momentum_about(xc, p.b1, p.x1);
    const Vec3 l2 = angular_momentum_about(xc, p.b2, p.x2);
    const double scale = (mass(p.b1) + mass(p.b2)) * velocity_scale(p) * 4.0;
    collide(p);
    ASSERT_LT((angular_momentum_about(xc, p.b1, p.x1) - l1).norm(), 1e-14 * scale);
    ASSERT_LT((angular_momentum_about(xc, p.b2, p.x2) - l2).norm(), 1e-14 * scale);
  }
}

TEST(StereoImpact, KineticEnergyNeverIncreases)
{
  Random rng(4);
  for (int trial = 0; trial < 5000; ++trial) {
    // include the elastic, frictionless extreme and large friction
    const double e = trial % 5 == 0 ? 1.0 : -1.0;
    const double f = trial % 7 == 0 ? 0.0 : (trial % 11 == 0 ? 1e3 : -1.0);
    Pair p = random_pair(rng, -1.0, e, f);
    const double before = p.b1.kinetic_energy() + p.b2.kinetic_energy();
    collide(p);
    const double after = p.b1.kinetic_energy() + p.b2.kinetic_energy();
    ASSERT_LE(after, before * (1.0 + 1e-14)) << "trial " << trial;
  }
}

TEST(StereoImpact, ElasticFrictionlessImpactConservesEnergy)
{
  Random rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Pair p = random_pair(rng, -1.0, 1.0, 0.0);
    const double before = p.b1.kinetic_energy() + p.b2.kinetic_energy();
    collide(p);
    EXPECT_NEAR(p.b1.kinetic_energy() + p.b2.kinetic_energy(), before, 1e-13 * before);
  }
}

TEST(StereoImpact, NormalRestitutionIsExactlyE)
{
  Random rng(6);
  const auto law = RestitutionLaw::linear(10.0);
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng);
    const double mu = rng.log_uniform(1e-4, 1.0);
    const Vec3 &n = p.contact.normal;
    const double c0 = contact_velocity(p.b1, p.b2, n).dot(n);
    const Impact imp = collide(p, law, mu);
    const double expected_st =
        stokes_number(reduced(mass(p.b1), mass(p.b2)), c0, p.contact.reduced_radius, mu);
    ASSERT_NEAR(imp.stokes, expected_st, 1e-14 * expected_st);
    ASSERT_EQ(imp.restitution, law(p.contact.e_dry, expected_st));
    const double c1 = contact_velocity(p.b1, p.b2, n).dot(n);
    ASSERT_NEAR(c1, -imp.restitution * c0, 1e-14 * velocity_scale(p)) << "Eq. 1";
  }
}

TEST(StereoImpact, NoReboundBelowCriticalStokes)
{
  Random rng(7);
  Pair p = random_pair(rng);
  const Vec3 &n = p.contact.normal;
  const Impact imp = collide(p, RestitutionLaw::linear(1e30));
  EXPECT_EQ(imp.restitution, 0.0);
  EXPECT_NEAR(contact_velocity(p.b1, p.b2, n).dot(n), 0.0, 1e-15 * velocity_scale(p));
}

TEST(StereoImpact, StickingLeavesZeroSlip)
{
  Random rng(8);
  int sticking = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng, -1.0, -1.0, rng.uniform(0.5, 5.0));
    const Impact imp = collide(p);
    if (imp.regime != Regime::Sticking) continue;
    ++sticking;
    const Vec3 &n = p.contact.normal;
    const Vec3 g = contact_velocity(p.b1, p.b2, n);
    ASSERT_LT((g - g.dot(n) * n).norm(), 1e-14 * velocity_scale(p)) << "trial " << trial;
  }
  EXPECT_GT(sticking, 100) << "too few sticking impacts sampled";
}

TEST(StereoImpact, SlidingKeepsSlipDirectionAndReducesIt)
{
  Random rng(9);
  int sliding = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng, -1.0, -1.0, rng.uniform(0.0, 0.2));
    const Vec3 &n = p.contact.normal;
    const Vec3 g0 = contact_velocity(p.b1, p.b2, n);
    const Vec3 s0 = g0 - g0.dot(n) * n;
    const Impact imp = collide(p);
    if (imp.regime != Regime::Sliding) continue;
    ++sliding;
    const Vec3 g1 = contact_velocity(p.b1, p.b2, n);
    const Vec3 s1 = g1 - g1.dot(n) * n;
    // theta_s = theta_0 (Sec. 2.2, sliding case): s1 parallel to s0 and not reversed
    ASSERT_LT(s1.cross(s0).norm(), 1e-12 * s0.squaredNorm() + 1e-14);
    ASSERT_GE(s1.dot(s0), -1e-14 * s0.squaredNorm());
    ASSERT_NEAR(imp.tangential_impulse, p.contact.friction * imp.normal_impulse,
                1e-14 * imp.normal_impulse);
  }
  EXPECT_GT(sliding, 100);
}

TEST(StereoImpact, ContinuousAtCriticalAngle)
{
  Random rng(10);
  for (int trial = 0; trial < 200; ++trial) {
    Pair p = random_pair(rng);
    const Vec3 &n = p.contact.normal;
    const Vec3 g = contact_velocity(p.b1, p.b2, n);
    const double c0 = g.dot(n), s0 = (g - c0 * n).norm();
    const double tan_gamma = 2.0 * s0 / (7.0 * c0 * (1.0 + p.contact.e_dry));    // Eq. 27
    Pair below = p, above = p;
    below.contact.friction = tan_gamma * (1.0 - 1e-9);
    above.contact.friction = tan_gamma * (1.0 + 1e-9);
    const Impact a = collide(below), b = collide(above);
    EXPECT_EQ(a.regime, Regime::Sliding);
    EXPECT_EQ(b.regime, Regime::Sticking);
    EXPECT_LT((a.impulse - b.impulse).norm(), 1e-8 * b.impulse.norm());
    EXPECT_LT((below.b1.v - above.b1.v).norm(), 1e-8 * velocity_scale(p));
  }
}

TEST(StereoImpact, InvariantUnderRotation)
{
  Random rng(12);
  for (int trial = 0; trial < 500; ++trial) {
    Pair p = random_pair(rng);
    const Eigen::Matrix3d rot = rng.rotation();
    Pair q = p;
    for (Body *b : {&q.b1, &q.b2}) {
      b->v = rot * b->v;
      b->omega = rot * b->omega;
    }
    q.contact.normal = rot * p.contact.normal;
    collide(p);
    collide(q);
    const double scale = velocity_scale(p);
    ASSERT_LT((rot * p.b1.v - q.b1.v).norm(), 1e-13 * scale);
    ASSERT_LT((rot * p.b2.v - q.b2.v).norm(), 1e-13 * scale);
    ASSERT_LT(p.b1.radius * (rot * p.b1.omega - q.b1.omega).norm(), 1e-13 * scale);
    ASSERT_LT(p.b2.radius * (rot * p.b2.omega - q.b2.omega).norm(), 1e-13 * scale);
  }
}

TEST(StereoImpact, InvariantUnderSwappingBodies)
{
  Random rng(13);
  const auto law = RestitutionLaw::linear(3.0);
  for (int trial = 0; trial < 500; ++trial) {
    Pair p = random_pair(rng);
    Pair q;
    q.b1 = p.b2;
    q.b2 = p.b1;
    q.contact = p.contact;
    q.contact.normal = -p.contact.normal;
    const Impact a = collide(p, law, 0.1), b = collide(q, law, 0.1);
    const double scale = velocity_scale(p);
    ASSERT_NEAR(a.stokes, b.stokes, 1e-13 * a.stokes);
    ASSERT_EQ(a.regime, b.regime);
    ASSERT_LT((a.impulse + b.impulse).norm(), 1e-13 * a.impulse.norm());
    ASSERT_LT((p.b1.v - q.b2.v).norm(), 1e-13 * scale);
    ASSERT_LT((p.b2.v - q.b1.v).norm(), 1e-13 * scale);
    ASSERT_LT(p.b1.radius * (p.b1.omega - q.b2.omega).norm(), 1e-13 * scale);
    ASSERT_LT(p.b2.radius * (p.b2.omega - q.b1.omega).norm(), 1e-13 * scale);
  }
}

TEST(StereoImpact, WallIsTheMassiveLimitOfThePairLaw)
{
  Random rng(14);
  const auto law = RestitutionLaw::linear(5.0);
  for (int trial = 0; trial < 500; ++trial) {
    Pair p = random_pair(rng);
    const double big = 1e12;
    Pair heavy = p;    // body 2: a sphere of huge mass and radius, at rest, not spinning
    heavy.b2 = Body::sphere(Vec3::Zero(), Vec3::Zero(), big * mass(p.b1), big * p.b1.radius);
    heavy.contact.reduced_radius = reduced(p.b1.radius, heavy.b2.radius);
    Pair wall = p;
    wall.b2 = Body::wall();
    wall.contact.reduced_radius = reduced(p.b1.radius, INFINITY);
    const Impact a = collide(heavy, law, 0.05), b = collide(wall, law, 0.05);
    ASSERT_NEAR(a.stokes, b.stokes, 1e-10 * b.stokes);
    ASSERT_EQ(a.regime, b.regime);
    const double scale = p.b1.v.norm() + p.b1.radius * p.b1.omega.norm();
    ASSERT_LT((heavy.b1.v - wall.b1.v).norm(), 1e-10 * scale);
    ASSERT_LT(p.b1.radius * (heavy.b1.omega - wall.b1.omega).norm(), 1e-10 * scale);
    ASSERT_EQ(wall.b2.v, Vec3::Zero());
  }
}

TEST(StereoImpact, WallImpactMatchesPaperWithMEqualsZero)
{
  Random rng(15);
  for (int trial = 0; trial < 500; ++trial) {
    Pair p = random_pair(rng);
    p.b2 = Body::wall();
    p.contact.reduced_radius = p.b1.radius;
    if (contact_velocity(p.b1, p.b2, p.contact.normal).dot(p.contact.normal) <= 0)
      p.b1.v += 2.0 * p.contact.normal;
    const auto expected = paper_closed_form(p.b1, p.b2, p.contact, p.contact.e_dry);
    const double scale = p.b1.v.norm() + p.b1.radius * p.b1.omega.norm();
    collide(p);
    ASSERT_LT((p.b1.v - expected.first.v).norm(), 1e-13 * scale);
    ASSERT_LT(p.b1.radius * (p.b1.omega - expected.first.omega).norm(), 1e-13 * scale);
  }
}

TEST(StereoImpact, AccurateForExtremeMassRatios)
{
  Random rng(16);
  for (double ratio : {1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4, 1e6}) {
    for (int trial = 0; trial < 200; ++trial) {
      Pair p = random_pair(rng, ratio);
      const Vec3 &n = p.contact.normal;
      const double c0 = contact_velocity(p.b1, p.b2, n).dot(n);
      const Vec3 mom = mass(p.b1) * p.b1.v + mass(p.b2) * p.b2.v;
      const double mom_scale = mass(p.b1) * p.b1.v.norm() + mass(p.b2) * p.b2.v.norm();
      const auto expected = paper_closed_form(p.b1, p.b2, p.contact, p.contact.e_dry);
      const Impact imp = collide(p);
      const double scale = velocity_scale(p);
      ASSERT_LT((mass(p.b1) * p.b1.v + mass(p.b2) * p.b2.v - mom).norm(), 1e-14 * mom_scale)
          << "m1/m2 = " << ratio;
      ASSERT_NEAR(contact_velocity(p.b1, p.b2, n).dot(n), -imp.restitution * c0, 1e-14 * scale)
          << "m1/m2 = " << ratio;
      ASSERT_LT((p.b1.v - expected.first.v).norm(), 1e-13 * scale) << "m1/m2 = " << ratio;
      ASSERT_LT((p.b2.v - expected.second.v).norm(), 1e-13 * scale) << "m1/m2 = " << ratio;
    }
  }
}

TEST(StereoImpact, HeadOnImpactHasNoTangentialImpulse)
{
  const Vec3 n(0, 0, 1);
  Body b1 = Body::sphere(Vec3(0, 0, 2.0), Vec3::Zero(), 1.0, 0.5);
  Body b2 = Body::sphere(Vec3(0, 0, -1.0), Vec3::Zero(), 3.0, 1.5);
  const Contact c{n, reduced(0.5, 1.5), 0.9, 0.3};
  const Impact imp = stereomechanical_impact(b1, b2, c, kDry, kMu);
  EXPECT_EQ(imp.regime, Regime::Sticking);
  EXPECT_EQ(imp.tangential_impulse, 0.0);
  apply_impulse(b1, b2, n, imp.impulse);
  // 1D closed form: v1' = v1 - (1+e) m2/(m1+m2) C0
  EXPECT_NEAR(b1.v.z(), 2.0 - 1.9 * 0.75 * 3.0, 1e-14);
  EXPECT_NEAR(b2.v.z(), -1.0 + 1.9 * 0.25 * 3.0, 1e-14);
  EXPECT_EQ(b1.omega, Vec3::Zero());
  EXPECT_EQ(b2.omega, Vec3::Zero());
}

TEST(StereoImpact, GrazingImpactIsFiniteAndVanishes)
{
  const Vec3 n(0, 0, 1);
  for (double c0 : {1e-3, 1e-8, 1e-14, 1e-300}) {
    for (const auto &law : {RestitutionLaw::linear(10.0), kDry}) {
      Body b1 = Body::sphere(Vec3(1.0, 0.0, c0), Vec3(0, 0.3, 0), 1.0, 1.0);
      Body b2 = Body::sphere(Vec3::Zero(), Vec3::Zero(), 1.0, 1.0);
      const Contact c{n, 0.5, 0.9, 0.25};
      const Impact imp = stereomechanical_impact(b1, b2, c, law, 0.01);
      ASSERT_TRUE(std::isfinite(imp.impulse.norm()));
      EXPECT_EQ(imp.regime, Regime::Sliding) << "C0 = " << c0;
      EXPECT_LE(imp.impulse.norm(), 2.0 * std::sqrt(1.0 + 0.25 * 0.25) * 0.5 * c0 * 1.0000001);
    }
  }
}

TEST(StereoImpact, SeparatingPairIsUntouched)
{
  Random rng(17);
  for (int trial = 0; trial < 100; ++trial) {
    Pair p = random_pair(rng);
    const Vec3 &n = p.contact.normal;
    const double c0 = contact_velocity(p.b1, p.b2, n).dot(n);
    p.b1.v -= (c0 + rng.uniform(0.0, 1.0)) * n;    // now separating (or exactly resting)
    const Pair before = p;
    const Impact imp = collide(p);
    EXPECT_EQ(imp.regime, Regime::Separating);
    EXPECT_EQ(p.b1.v, before.b1.v);
    EXPECT_EQ(p.b2.omega, before.b2.omega);
  }
}

TEST(StereoImpact, TangentialRestitutionOfSticking)
{
  // A sphere hitting a wall with slip S0 and no spin, sticking: the contact point stops, so the
  // centre keeps 5/7 of its tangential velocity (the classical rolling result, Eq. 32 with M = 0).
  Body b = Body::sphere(Vec3(2.0, 0.0, -1.0), Vec3::Zero(), 1.0, 0.1);
  Body w = Body::wall();
  const Vec3 n(0, 0, -1);
  const Contact c{n, 0.1, 0.5, 10.0};
  const Impact imp = stereomechanical_impact(b, w, c, kDry, kMu);
  apply_impulse(b, w, n, imp.impulse);
  EXPECT_EQ(imp.regime, Regime::Sticking);
  EXPECT_NEAR(b.v.x(), 2.0 * 5.0 / 7.0, 1e-14);
  EXPECT_NEAR(b.v.z(), 0.5, 1e-14);
  EXPECT_NEAR(b.omega.y() * 0.1, b.v.x(), 1e-14) << "rolling on a floor below: v_x = R omega_y";
}

// The approach velocity before the film (stereomechanical_impact's approach_velocity, used in a
// resolved fluid): St and e come from C_a, and the pair leaves with the normal velocity e C_a
// (e C_a / C0 at most 1); momentum is conserved as in every impact; C_a <= C0 changes nothing.
TEST(StereoImpact, ApproachVelocityGivesTheRestitutionOfTheVelocityBeforeTheFilm)
{
  Random rng(21);
  const auto law = RestitutionLaw::linear(10.0);
  for (int trial = 0; trial < 1000; ++trial) {
    Pair p = random_pair(rng);
    const double mu = rng.log_uniform(1e-4, 1.0);
    const Vec3 &n = p.contact.normal;
    const double c0 = contact_velocity(p.b1, p.b2, n).dot(n);
    const double ca = c0 * rng.uniform(1.0, 1.5);
    const double m = reduced(mass(p.b1), mass(p.b2));
    Pair q = p;
    const Vec3 momentum = (p.b1.is_wall() ? Vec3::Zero() : Vec3(mass(p.b1) * p.b1.v)) +
        (p.b2.is_wall() ? Vec3::Zero() : Vec3(mass(p.b2) * p.b2.v));
    const Impact imp = stereomechanical_impact(p.b1, p.b2, p.contact, law, mu, ca);
    apply_impulse(p.b1, p.b2, n, imp.impulse);
    const double st = stokes_number(m, ca, p.contact.reduced_radius, mu);
    ASSERT_NEAR(imp.stokes, st, 1e-14 * st);
    ASSERT_EQ(imp.restitution, law(p.contact.e_dry, st));
    ASSERT_EQ(imp.reference_velocity, ca);
    const double expected = std::min(1.0, imp.restitution * ca / c0);
    ASSERT_EQ(imp.applied_restitution, expected);
    ASSERT_NEAR(contact_velocity(p.b1, p.b2, n).dot(n), -expected * c0, 1e-13 * velocity_scale(q));
    if (!p.b1.is_wall() && !p.b2.is_wall()) {
      const Vec3 after = mass(p.b1) * p.b1.v + mass(p.b2) * p.b2.v;
      ASSERT_NEAR((after - momentum).norm(), 0.0, 1e-12 * momentum.norm() + 1e-300);
    }
    // a reference no faster than C0: the impact of Sec. 2.3 unchanged, to the bit
    const Impact same = stereomechanical_impact(q.b1, q.b2, q.contact, law, mu, 0.5 * c0);
    const Impact plain = stereomechanical_impact(q.b1, q.b2, q.contact, law, mu);
    ASSERT_EQ(same.impulse, plain.impulse);
    ASSERT_EQ(same.applied_restitution, plain.restitution);
  }
}
