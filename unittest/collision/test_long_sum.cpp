// The exact sum of the distributed solve's energy: its value must not depend on the order of
// the terms nor on how they are split over ranks, and must be the exact sum where doubles are
// not.

#include "long_sum.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using WETLB::Collision::LongSum;

namespace {
double exact_of(const std::vector<double> &terms)
{
  LongSum s;
  for (double x : terms) s.add(x);
  return s.value();
}
}    // namespace

TEST(LongSum, CancellationLeavesTheSmallTermExactly)
{
  // in doubles, 1e16 + 1 - 1e16 is 0 (1 is below half an ulp of 1e16)
  EXPECT_EQ(exact_of({1e16, 1.0, -1e16}), 1.0);
  EXPECT_EQ(exact_of({1e300, 3e-300, -1e300}), 3e-300);
  EXPECT_EQ(exact_of({4.9e-324, 4.9e-324}), 2 * 4.9e-324);    // subnormals
  EXPECT_EQ(exact_of({0.1, 0.2, -0.1, -0.2}), 0.0);
  EXPECT_EQ(exact_of({-2.5, 1.0}), -1.5);
}

TEST(LongSum, TheSumDoesNotDependOnOrderOrSplit)
{
  std::mt19937_64 rng(28);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  std::vector<double> terms(5000);
  for (double &x : terms) x = std::ldexp(mantissa(rng), exponent(rng));
  const double reference = exact_of(terms);
  double naive_first = 0.0;
  for (double x : terms) naive_first += x;
  bool naive_differs = false;
  for (int trial = 0; trial < 5; trial++) {
    std::shuffle(terms.begin(), terms.end(), rng);
    double naive = 0.0;
    for (double x : terms) naive += x;
    naive_differs = naive_differs || naive != naive_first;
    // split over three "ranks", merged as MPI_SUM of the bins merges them
    LongSum part[3];
    for (std::size_t k = 0; k < terms.size(); k++) part[k % 3].add(terms[k]);
    part[0].add(part[1]);
    part[0].add(part[2]);
    EXPECT_EQ(part[0].value(), reference);
    EXPECT_EQ(exact_of(terms), reference);
  }
  EXPECT_TRUE(naive_differs);    // the test would be empty if doubles summed exactly here
  // and it is the sum: within an ulp of a long-double sum of the sorted terms
  std::sort(terms.begin(), terms.end(), [](double a, double b) { return std::fabs(a) < std::fabs(b); });
  long double sum = 0.0L;
  for (double x : terms) sum += x;
  EXPECT_NEAR(reference, static_cast<double>(sum), 2e-16 * std::fabs(reference) + 1e-300);
}
