// Unit tests of the colouring of the contact network (contact_coloring.h), no LAMMPS: a proper
// colouring whose colours follow from the contacts' keys alone, and the rounds of Jones-Plassmann
// on distributed contacts give the same colours.

#include "contact_coloring.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace WETLB::Collision;

namespace {

// A contact network by atom IDs: pairs (lower ID first) and wall contacts (key2 < 0).
struct Network {
  std::vector<std::int64_t> tags;    // the bodies' atom IDs
  std::vector<ContactKey> keys;
  std::vector<std::array<int, 2>> bodies;    // indices into tags; -1: a wall
};

// spheres of diameter 1 at the given centres touching within `reach`, and a floor at z = 0
Network touching(const std::vector<std::array<double, 3>> &x, double reach)
{
  Network net;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; i++) net.tags.push_back(i + 1);
  for (int i = 0; i < n; i++) {
    if (x[i][2] < 0.5 + reach) {
      net.keys.push_back({net.tags[i], -1});
      net.bodies.push_back({i, -1});
    }
    for (int j = i + 1; j < n; j++) {
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      if (std::sqrt(dx * dx + dy * dy + dz * dz) < 1.0 + reach) {
        net.keys.push_back({net.tags[i], net.tags[j]});
        net.bodies.push_back({i, j});
      }
    }
  }
  return net;
}

// the staggered bed of unittest/lammps/inputs/in.bed64 scaled to d = 1: layers of nx x nx
// spheres, odd layers shifted by half a diameter into the hollows of the one below
std::vector<std::array<double, 3>> staggered_bed(int nx, int layers)
{
  std::vector<std::array<double, 3>> x;
  for (int k = 0; k < layers; k++)
    for (int j = 0; j < nx; j++)
      for (int i = 0; i < nx; i++)
        x.push_back({0.5 + i + 0.5 * (k % 2), 0.5 + j + 0.5 * (k % 2), 0.5 + k / std::sqrt(2.0)});
  return x;
}

// random spheres in a box, kept apart by at least 0.9 d: a jammed-looking network with
// neighbours at irregular distances
std::vector<std::array<double, 3>> random_packing(int n, double side, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.5, side - 0.5);
  std::vector<std::array<double, 3>> x;
  for (int tries = 0; static_cast<int>(x.size()) < n && tries < 200000; tries++) {
    const std::array<double, 3> p = {u(rng), u(rng), u(rng)};
    bool ok = true;
    for (const auto &q : x) {
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      ok = ok && dx * dx + dy * dy + dz * dz > 0.81;
    }
    if (ok) x.push_back(p);
  }
  return x;
}

// contacts sharing a body with contact k (walls excluded)
std::vector<int> adjacent(const Network &net, int k)
{
  std::vector<int> out;
  for (int l = 0; l < static_cast<int>(net.keys.size()); l++) {
    if (l == k) continue;
    bool shares = false;
    for (int a : net.bodies[k])
      for (int b : net.bodies[l]) shares = shares || (a >= 0 && a == b);
    if (shares) out.push_back(l);
  }
  return out;
}

void expect_proper(const Network &net, const std::vector<int> &color, const char *what)
{
  const int n = static_cast<int>(net.keys.size());
  std::map<int, int> degree;
  int line_degree = 0;
  for (int k = 0; k < n; k++) {
    for (int l : adjacent(net, k))
      EXPECT_NE(color[k], color[l]) << what << ": contacts " << k << " and " << l;
    line_degree = std::max(line_degree, static_cast<int>(adjacent(net, k).size()));
    for (int b : net.bodies[k])
      if (b >= 0) degree[b]++;
  }
  int body_degree = 0;
  for (const auto &d : degree) body_degree = std::max(body_degree, d.second);
  const int ncolors = 1 + *std::max_element(color.begin(), color.end());
  // a body with m contacts needs m colours; greedy needs at most one more than a contact's
  // neighbours
  EXPECT_GE(ncolors, body_degree) << what;
  EXPECT_LE(ncolors, line_degree + 1) << what;
}

}    // namespace

TEST(ContactColoring, ContactsOfOneColourShareNoBody)
{
  const Network bed = touching(staggered_bed(4, 4), 1e-6);
  ASSERT_GT(bed.keys.size(), 150u);
  expect_proper(bed, color_contacts(bed.keys, bed.bodies, static_cast<int>(bed.tags.size())),
                "staggered bed");
  for (unsigned seed : {1u, 2u, 3u}) {
    const Network net = touching(random_packing(300, 7.0, seed), 0.15);
    ASSERT_GT(net.keys.size(), 300u);
    expect_proper(net, color_contacts(net.keys, net.bodies, static_cast<int>(net.tags.size())),
                  "random packing");
  }
}

TEST(ContactColoring, ColoursFollowFromTheKeysAlone)
{
  // the contacts listed in another order, the bodies numbered otherwise: every contact keeps its
  // colour (what a rank that holds another part of the network computes for the same contact)
  const Network net = touching(random_packing(300, 7.0, 4), 0.15);
  const int nbodies = static_cast<int>(net.tags.size());
  const std::vector<int> color = color_contacts(net.keys, net.bodies, nbodies);
  std::map<std::pair<std::int64_t, std::int64_t>, int> by_key;
  for (std::size_t k = 0; k < net.keys.size(); k++)
    by_key[{net.keys[k].tag1, net.keys[k].key2}] = color[k];
  std::mt19937_64 rng(5);
  std::vector<int> renumber(nbodies);
  for (int b = 0; b < nbodies; b++) renumber[b] = b;
  std::shuffle(renumber.begin(), renumber.end(), rng);
  std::vector<int> order(net.keys.size());
  for (std::size_t k = 0; k < order.size(); k++) order[k] = static_cast<int>(k);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<ContactKey> keys;
  std::vector<std::array<int, 2>> bodies;
  for (int k : order) {
    keys.push_back(net.keys[k]);
    bodies.push_back({renumber[net.bodies[k][0]],
                      net.bodies[k][1] >= 0 ? renumber[net.bodies[k][1]] : -1});
  }
  const std::vector<int> shuffled = color_contacts(keys, bodies, nbodies);
  for (std::size_t k = 0; k < keys.size(); k++)
    EXPECT_EQ(shuffled[k], (by_key[{keys[k].tag1, keys[k].key2}])) << "contact " << k;
}

TEST(ContactColoring, JonesPlassmannOnDistributedContactsGivesTheSameColours)
{
  // The bodies split among P ranks by slabs of x (and, for P = 4, at random); each contact is held
  // by the rank of its body 1. In each round a rank knows, of every contact on a body of its
  // contacts, the colour it had at the end of the round before (the exchange of the contacts'
  // colours on the bodies near its faces), and colours what it can. The result must be the
  // greedy colouring's, whatever the split; the rounds are few (the longest chain of contacts
  // in colored_before order).
  const std::vector<std::array<double, 3>> x = random_packing(400, 8.0, 6);
  const Network net = touching(x, 0.15);
  const int n = static_cast<int>(net.keys.size());
  const std::vector<int> greedy =
      color_contacts(net.keys, net.bodies, static_cast<int>(net.tags.size()));
  std::vector<std::vector<int>> neighbours(n);
  for (int k = 0; k < n; k++) neighbours[k] = adjacent(net, k);
  std::mt19937_64 rng(7);
  for (int nranks : {1, 2, 3, 4, 7}) {
    for (bool random_split : {false, true}) {
      std::vector<int> rank_of_body(x.size());
      for (std::size_t b = 0; b < x.size(); b++)
        rank_of_body[b] = random_split ? static_cast<int>(rng() % nranks)
                                       : std::min(nranks - 1, static_cast<int>(x[b][0] / 8.0 * nranks));
      std::vector<int> color(n, -1);
      int rounds = 0, left = n;
      while (left > 0 && rounds < n) {
        rounds++;
        const std::vector<int> known = color;    // the exchange at the end of the last round
        for (int r = 0; r < nranks; r++)
          for (int k = 0; k < n; k++) {
            if (rank_of_body[net.bodies[k][0]] != r || color[k] >= 0) continue;
            std::vector<ColoringState> around;
            for (int l : neighbours[k]) around.push_back({net.keys[l], known[l]});
            color[k] = jones_plassmann_color(net.keys[k], around);
            left -= color[k] >= 0;
          }
      }
      ASSERT_EQ(left, 0) << nranks << " ranks";
      for (int k = 0; k < n; k++) EXPECT_EQ(color[k], greedy[k]) << "contact " << k;
      EXPECT_LE(rounds, 20) << nranks << " ranks";
    }
  }
}

TEST(ContactColoring, APassTakesTheColoursInTurn)
{
  const Network net = touching(staggered_bed(4, 4), 1e-6);
  const std::vector<int> color =
      color_contacts(net.keys, net.bodies, static_cast<int>(net.tags.size()));
  const std::vector<int> order = colored_order(color, net.keys);
  ASSERT_EQ(order.size(), net.keys.size());
  std::set<int> seen(order.begin(), order.end());
  EXPECT_EQ(seen.size(), order.size());
  for (std::size_t k = 1; k < order.size(); k++) {
    EXPECT_LE(color[order[k - 1]], color[order[k]]);
    if (color[order[k - 1]] == color[order[k]]) {
      EXPECT_TRUE(colored_before(net.keys[order[k - 1]], net.keys[order[k]]));
    }
  }
}
