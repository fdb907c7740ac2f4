// How many colours the contact network of a packing needs (contact_coloring.h), and how many rounds
// of Jones-Plassmann compute them: the exchanges per Gauss-Seidel pass and per solve of a
// distributed contact solver. Reads the spheres of a LAMMPS text dump (columns id x y z, and radius
// if present) and counts as a contact every pair, and every sphere and box face, closer than
// --margin diameters (the near margin the collision fix resolves together); the box faces are
// walls, except those named by --open (e.g. --open zhi for a box open at the top).
//
//   contact_colors DUMP [--diameter D] [--margin 1e-3] [--open zhi]
//
// Prints the spheres, contacts, the largest number of contacts of a sphere (a lower bound of the
// colours), the largest number of contacts sharing a body with one contact (the colours are at
// most one more), the colours and their sizes, and the rounds.

#include "contact_coloring.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace WETLB::Collision;

int main(int argc, char **argv)
{
  if (argc < 2) {
    std::fprintf(stderr, "usage: contact_colors DUMP [--diameter D] [--margin M] [--open FACE]\n");
    return 2;
  }
  double diameter = -1.0, margin = 1e-3;
  std::vector<std::string> open;
  for (int a = 2; a + 1 < argc; a += 2) {
    const std::string key = argv[a];
    if (key == "--diameter")
      diameter = std::atof(argv[a + 1]);
    else if (key == "--margin")
      margin = std::atof(argv[a + 1]);
    else if (key == "--open")
      open.push_back(argv[a + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::ifstream in(argv[1]);
  std::string line;
  double box[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  std::vector<std::int64_t> tags;
  std::vector<std::array<double, 4>> spheres;    // x, y, z, radius
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (auto &b : box) {
        std::getline(in, line);
        std::istringstream(line) >> b[0] >> b[1];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream header(line.substr(11));
      std::map<std::string, int> column;
      std::string name;
      for (int c = 0; header >> name; c++) column[name] = c;
      for (const char *need : {"id", "x", "y", "z"})
        if (!column.count(need)) {
          std::fprintf(stderr, "the dump has no column %s\n", need);
          return 2;
        }
      if (!column.count("radius") && !(diameter > 0.0)) {
        std::fprintf(stderr, "no radius column: give --diameter\n");
        return 2;
      }
      while (std::getline(in, line) && line.rfind("ITEM:", 0) != 0) {
        std::istringstream row(line);
        std::vector<double> v;
        double value;
        while (row >> value) v.push_back(value);
        tags.push_back(static_cast<std::int64_t>(v[column["id"]]));
        spheres.push_back({v[column["x"]], v[column["y"]], v[column["z"]],
                           column.count("radius") ? v[column["radius"]] : 0.5 * diameter});
      }
      break;
    }
  }
  const int n = static_cast<int>(spheres.size());
  if (n == 0) {
    std::fprintf(stderr, "no atoms in %s\n", argv[1]);
    return 2;
  }
  std::vector<ContactKey> keys;
  std::vector<std::array<int, 2>> bodies;
  const char *faces[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
  for (int i = 0; i < n; i++) {
    const double r = spheres[i][3];
    for (int d = 0; d < 3; d++)
      for (int s = 0; s < 2; s++) {
        if (std::find(open.begin(), open.end(), faces[d][s]) != open.end()) continue;
        const double gap = std::fabs(spheres[i][d] - box[d][s]) - r;
        if (gap < margin * 2.0 * r) {
          keys.push_back({tags[i], -(1 + 2 * d + s)});
          bodies.push_back({i, -1});
        }
      }
    for (int j = 0; j < n; j++) {
      if (tags[j] <= tags[i]) continue;
      double dist2 = 0.0;
      for (int d = 0; d < 3; d++) dist2 += (spheres[j][d] - spheres[i][d]) * (spheres[j][d] - spheres[i][d]);
      const double gap = std::sqrt(dist2) - r - spheres[j][3];
      if (gap < margin * (r + spheres[j][3])) {
        keys.push_back({tags[i], tags[j]});
        bodies.push_back({i, j});
      }
    }
  }
  const int m = static_cast<int>(keys.size());
  std::vector<std::vector<int>> of_body(n);
  for (int k = 0; k < m; k++)
    for (int b : bodies[k])
      if (b >= 0) of_body[b].push_back(k);
  std::size_t body_degree = 0, line_degree = 0;
  for (const auto &list : of_body) body_degree = std::max(body_degree, list.size());
  std::vector<std::vector<int>> adjacent(m);
  for (int k = 0; k < m; k++) {
    for (int b : bodies[k])
      if (b >= 0)
        for (int l : of_body[b])
          if (l != k) adjacent[k].push_back(l);
    line_degree = std::max(line_degree, adjacent[k].size());
  }
  const std::vector<int> color = color_contacts(keys, bodies, n);
  const int ncolors = m > 0 ? 1 + *std::max_element(color.begin(), color.end()) : 0;
  std::vector<int> size(ncolors, 0);
  for (int c : color) size[c]++;

  // Jones-Plassmann rounds, synchronous (the colours of the last round known to all)
  std::vector<int> jp(m, -1);
  int rounds = 0, left = m;
  while (left > 0) {
    rounds++;
    const std::vector<int> known = jp;
    for (int k = 0; k < m; k++) {
      if (jp[k] >= 0) continue;
      std::vector<ColoringState> around;
      for (int l : adjacent[k]) around.push_back({keys[l], known[l]});
      jp[k] = jones_plassmann_color(keys[k], around);
      left -= jp[k] >= 0;
    }
  }
  const bool same = jp == color;

  std::printf("contact_colors %s: %d spheres, %d contacts within %g d (%.2f per sphere)\n", argv[1],
              n, m, margin, 2.0 * m / n);
  std::printf("  contacts of one sphere at most %zu; contacts sharing a body with one contact at "
              "most %zu\n",
              body_degree, line_degree);
  std::printf("  colours %d (bounds %zu..%zu); Jones-Plassmann rounds %d (%s the greedy "
              "colouring)\n",
              ncolors, body_degree, line_degree + 1, rounds, same ? "equal to" : "DIFFERENT from");
  std::printf("  contacts per colour:");
  for (int c = 0; c < ncolors; c++) std::printf(" %d", size[c]);
  std::printf("\n");
  return same ? 0 : 1;
}
