/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_CONTACT_COLORING_H
#define WETLB_COLLISION_CONTACT_COLORING_H

#include <array>
#include <cstdint>
#include <vector>

namespace WETLB {
namespace Collision {

  // A colouring of the contact network for Gauss-Seidel passes that give the same bits on any
  // number of ranks. Contacts of one colour share no body, so the impacts of a colour do not
  // depend on the order in which they are applied (each uses only its own two bodies), and a
  // pass is the colours in turn: a rank applies its contacts of the colour, then the ranks
  // exchange the velocities of the bodies near their faces. What fixes the result is the
  // colour of each contact, which must not depend on how the bodies are distributed: it comes
  // from the contacts' keys alone.

  // The key of a contact, as in the contact records: the atom ID of body 1 (the lower ID of a
  // pair) and the key of body 2 (its atom ID, or a negative wall key).
  struct ContactKey {
    std::int64_t tag1 = 0;
    std::int64_t key2 = 0;
    bool operator==(const ContactKey &o) const { return tag1 == o.tag1 && key2 == o.key2; }
  };

  // A pseudo-random priority from the key (splitmix64 of both parts): a priority that does not
  // follow the atom IDs keeps the chains of decreasing priority short, and with them the rounds
  // of jones_plassmann_color (IDs numbered along a lattice would make chains as long as it).
  std::uint64_t contact_priority(const ContactKey &key);

  // The order in which contacts are coloured: higher priority first, equal priorities by key.
  bool colored_before(const ContactKey &a, const ContactKey &b);

  // Greedy colouring in colored_before order: each contact gets the smallest colour that no
  // contact before it sharing a body with it has. bodies[k] are contact k's two body indices
  // into [0, nbodies); a negative index is a wall, which no two contacts share (a wall does not
  // move). Contacts of one colour share no body; a body with m contacts needs at least m colours,
  // and no contact needs more than one plus the number of contacts it shares a body with.
  std::vector<int> color_contacts(const std::vector<ContactKey> &keys,
                                  const std::vector<std::array<int, 2>> &bodies, int nbodies);

  // The same colouring as color_contacts computed in rounds by the ranks that hold the contacts
  // (Jones & Plassmann 1993, SIAM J. Sci. Comput. 14, 654): a contact takes its colour as soon as
  // every contact sharing a body with it that comes before it (colored_before) is coloured, the
  // smallest colour none of them has. adjacent: what the contact's rank knows, from the last
  // exchange, of the other contacts on its two bodies (colour < 0: not coloured yet). Returns the
  // colour, or -1 while a contact before it is uncoloured. Since those contacts are exactly the
  // ones color_contacts looks at, the result is the same for any distribution of the contacts,
  // and the number of rounds is the longest chain of contacts each before the next that share
  // bodies in turn.
  struct ColoringState {
    ContactKey key;
    int color = -1;
  };
  int jones_plassmann_color(const ContactKey &self, const std::vector<ColoringState> &adjacent);

  // The order of a Gauss-Seidel pass: by colour, within a colour in colored_before order.
  std::vector<int> colored_order(const std::vector<int> &colors,
                                 const std::vector<ContactKey> &keys);

}    // namespace Collision
}    // namespace WETLB

#endif
