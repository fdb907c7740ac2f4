/* ----------------------------------------------------------------------
   WETLB - a colouring of the contact network from the contacts' keys
------------------------------------------------------------------------- */

#include "contact_coloring.h"

#include <algorithm>
#include <numeric>

namespace WETLB {
namespace Collision {

  namespace {
    // splitmix64's finaliser (Steele, Lea & Flood 2014, OOPSLA)
    std::uint64_t mix(std::uint64_t z)
    {
      z += 0x9e3779b97f4a7c15ULL;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }

    // the smallest colour not in used (which it sorts)
    int smallest_free(std::vector<int> &used)
    {
      std::sort(used.begin(), used.end());
      int color = 0;
      for (int u : used) {
        if (u == color)
          color++;
        else if (u > color)
          break;
      }
      return color;
    }
  }    // namespace

  std::uint64_t contact_priority(const ContactKey &key)
  {
    return mix(mix(static_cast<std::uint64_t>(key.tag1)) ^ static_cast<std::uint64_t>(key.key2));
  }

  bool colored_before(const ContactKey &a, const ContactKey &b)
  {
    const std::uint64_t pa = contact_priority(a), pb = contact_priority(b);
    if (pa != pb) return pa > pb;
    if (a.tag1 != b.tag1) return a.tag1 < b.tag1;
    return a.key2 < b.key2;
  }

  std::vector<int> color_contacts(const std::vector<ContactKey> &keys,
                                  const std::vector<std::array<int, 2>> &bodies, int nbodies)
  {
    const int n = static_cast<int>(keys.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return colored_before(keys[a], keys[b]); });
    std::vector<std::vector<int>> colors_of_body(nbodies);
    std::vector<int> color(n, -1), used;
    for (int k : order) {
      used.clear();
      for (int b : bodies[k])
        if (b >= 0) used.insert(used.end(), colors_of_body[b].begin(), colors_of_body[b].end());
      color[k] = smallest_free(used);
      for (int b : bodies[k])
        if (b >= 0) colors_of_body[b].push_back(color[k]);
    }
    return color;
  }

  int jones_plassmann_color(const ContactKey &self, const std::vector<ColoringState> &adjacent)
  {
    std::vector<int> used;
    for (const ColoringState &s : adjacent) {
      if (s.key == self || !colored_before(s.key, self)) continue;
      if (s.color < 0) return -1;
      used.push_back(s.color);
    }
    return smallest_free(used);
  }

  std::vector<int> colored_order(const std::vector<int> &colors,
                                 const std::vector<ContactKey> &keys)
  {
    std::vector<int> order(colors.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      if (colors[a] != colors[b]) return colors[a] < colors[b];
      return colored_before(keys[a], keys[b]);
    });
    return order;
  }

}    // namespace Collision
}    // namespace WETLB
