/* ----------------------------------------------------------------------
   WETLB - internal fix WET_STEREO_COLLIDE: the contact solve distributed over the ranks
------------------------------------------------------------------------- */

// Each contact is solved by the rank that found it: the owner of its body 1 (the lower atom ID
// of a pair; the atom of a wall contact). Its body 2 may be a ghost. The serial solve's order is
// kept exactly: the contacts are coloured from their keys (Jones-Plassmann rounds, the colouring
// of contact_coloring.h's color_contacts), and each rank takes its contacts colour by colour;
// after each colour the changed velocities go from the ghosts to their owners (replacing the
// owner's: in one colour a body is changed by one contact, on one rank) and from the owners to
// every ghost copy (WETLB::Collision::Exchange). The messages are LAMMPS's forward and reverse
// communication of the fix, of variable length (only what changed); the collective traffic is
// a few scalars a pass. The impacts each body took and the energy the impulses removed are
// summed where values from several ranks meet: counts as integers, energy exactly
// (WETLB::Collision::LongSum), so that the output has the same bits on any number of ranks.

#include "fix_wet_stereo_collide.h"
#include "fix_wet_stereo_collide_detail.h"

#include "contact_coloring.h"
#include "long_sum.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::wet_stereo_detail;
using WETLB::Collision::Body;
using WETLB::Collision::ColoringState;
using WETLB::Collision::ContactKey;
using WETLB::Collision::SolverContact;
using WETLB::Collision::Vec3;

namespace LAMMPS_NS {

// The solver's exchange: bodies[b] is atom atom_of[b] (its owned copy where this rank owns it)
class RankExchange : public WETLB::Collision::Exchange {
 public:
  RankExchange(FixWetStereoCollide *fix, const std::vector<int> &atom_of,
               const std::vector<int> &slot_of, const std::vector<SolverContact> &contacts) :
      fix_(fix), atom_of_(atom_of), slot_of_(slot_of), contacts_(contacts)
  {
  }

  void colour_done(std::vector<Body> &bodies, const std::vector<int> &order, int begin,
                   int end) override
  {
    double **v = fix_->vdrift_, **w = fix_->wdrift_;
    auto changed = [&](int b) {
      const int a = atom_of_[b];
      const Body &body = bodies[b];
      bool differs = false;    // bitwise: a zero that changed its sign is a change
      for (int d = 0; d < 3; d++)
        differs = differs || std::memcmp(&body.v[d], &v[a][d], sizeof(double)) != 0 ||
            std::memcmp(&body.omega[d], &w[a][d], sizeof(double)) != 0;
      if (!differs) return;
      for (int d = 0; d < 3; d++) {
        v[a][d] = body.v[d];
        w[a][d] = body.omega[d];
      }
      fix_->touch(a);
    };
    for (int p = begin; p < end; p++) {
      const SolverContact &c = contacts_[order[p]];
      changed(c.body1);
      if (c.body2 >= 0) changed(c.body2);
    }
    fix_->exchange(FixWetStereoCollide::CommMode::Sync, true);
    fix_->exchange(FixWetStereoCollide::CommMode::Sync, false);
    for (int a : fix_->touched_list_) {
      fix_->touched_[a] = 0;
      const int b = slot_of_[a];
      if (b < 0) continue;
      for (int d = 0; d < 3; d++) {
        bodies[b].v[d] = v[a][d];
        bodies[b].omega[d] = w[a][d];
      }
    }
    fix_->touched_list_.clear();
  }

  double max(double value) override
  {
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, fix_->world);
    return out;
  }

  long sum(long value) override
  {
    long out = value;
    MPI_Allreduce(&value, &out, 1, MPI_LONG, MPI_SUM, fix_->world);
    return out;
  }

 private:
  FixWetStereoCollide *fix_;
  const std::vector<int> &atom_of_, &slot_of_;
  const std::vector<SolverContact> &contacts_;
};

}    // namespace LAMMPS_NS

void FixWetStereoCollide::touch(int i)
{
  if (touched_[i]) return;
  touched_[i] = 1;
  touched_list_.push_back(i);
}

// The exact sum over the ranks of the energies in sum, and of count (in place): the energy the
// impulses removed, from the kinetic energy of each body before and after, added at its owner,
// so that its bits do not depend on the ranks nor on the path of the solve
double FixWetStereoCollide::reduce_energy(WETLB::Collision::LongSum &sum, std::int64_t &count)
{
  constexpr int kBins = WETLB::Collision::LongSum::kBins;
  std::int64_t mine[kBins + 1], all[kBins + 1];
  std::copy(sum.bins.begin(), sum.bins.end(), mine);
  mine[kBins] = count;
  MPI_Allreduce(mine, all, kBins + 1, MPI_INT64_T, MPI_SUM, world);
  std::copy(all, all + kBins, sum.bins.begin());
  count = all[kBins];
  return sum.value();
}

// an ERROR on every rank if some rank's message of the distributed solve did not fit
void FixWetStereoCollide::check_overflow()
{
  int mine = comm_overflow_ ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  comm_overflow_ = false;
  if (any)
    host::all(error, FLERR,
              "Wet stereomechanical collisions: the contacts of the spheres near a processor's "
              "face do not fit the fix's messages ({} values a sphere on average); set "
              "WETLB_GATHERED=1 to solve gathered",
              kCommValues);
}

void FixWetStereoCollide::exchange(CommMode mode, bool reverse)
{
  comm_mode_ = mode;
  if (reverse)
    host::reverse_comm(lmp, this);
  else
    host::forward_comm(lmp, this);
  comm_mode_ = CommMode::Drift;
}

namespace {
ContactKey key_of(const double *r)
{
  return {static_cast<std::int64_t>(r[C_TAG1]), static_cast<std::int64_t>(r[C_KEY2])};
}

ColoringState *find_state(std::vector<ColoringState> &list, const ContactKey &key)
{
  for (ColoringState &s : list)
    if (s.key == key) return &s;
  return nullptr;
}

// an atom's contact states after its position k in the message, if they fit its capacity
bool pack_states(const std::vector<ColoringState> &list, int k, double *buf, int &m, int capacity)
{
  if (m + 2 + 3 * static_cast<int>(list.size()) > capacity) return false;
  buf[m++] = k;
  buf[m++] = static_cast<double>(list.size());
  for (const ColoringState &s : list) {
    buf[m++] = static_cast<double>(s.key.tag1);
    buf[m++] = static_cast<double>(s.key.key2);
    buf[m++] = s.color;
  }
  return true;
}

// the states pack_states wrote (after the position), each given to take
template <class Take> void unpack_states(const double *buf, int &m, Take &&take)
{
  const int size = static_cast<int>(buf[m++]);
  for (int s = 0; s < size; s++, m += 3)
    take(ColoringState{
        {static_cast<std::int64_t>(buf[m]), static_cast<std::int64_t>(buf[m + 1])},
        static_cast<int>(buf[m + 2])});
}
}    // namespace

int FixWetStereoCollide::color_distributed(const std::vector<ContactKey> &keys,
                                           const std::vector<int> &atom1,
                                           const std::vector<int> &atom2,
                                           std::vector<int> &colors)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ncontacts = static_cast<int>(atom1.size());
  incident_.resize(nall);
  fresh_.resize(nall);
  for (int a = 0; a < nall; a++) {
    incident_[a].clear();
    fresh_[a].clear();
  }
  // the contacts on each atom: those of this rank, then through the ghosts those of the others
  // to the owners, and the owners' complete lists to every ghost copy
  for (int c = 0; c < ncontacts; c++) {
    incident_[atom1[c]].push_back({keys[c], -1});
    if (atom2[c] >= 0) incident_[atom2[c]].push_back({keys[c], -1});
  }
  comm_overflow_ = false;
  exchange(CommMode::Incident, true);
  for (int a = atom->nlocal; a < nall; a++) incident_[a].clear();
  exchange(CommMode::Incident, false);

  colors.assign(ncontacts, -1);
  std::vector<ColoringState> adjacent;
  long left = ncontacts;
  for (;;) {
    long mine[2] = {left, comm_overflow_ ? 1 : 0}, all[2] = {0, 0};
    MPI_Allreduce(mine, all, 2, MPI_LONG, MPI_SUM, world);
    if (all[1] > 0) check_overflow();
    if (all[0] == 0) break;
    for (int c = 0; c < ncontacts; c++) {
      if (colors[c] >= 0) continue;
      const ContactKey &key = keys[c];
      adjacent.assign(incident_[atom1[c]].begin(), incident_[atom1[c]].end());
      if (atom2[c] >= 0)
        adjacent.insert(adjacent.end(), incident_[atom2[c]].begin(), incident_[atom2[c]].end());
      const int color = WETLB::Collision::jones_plassmann_color(key, adjacent);
      if (color < 0) continue;
      colors[c] = color;
      left--;
      for (int a : {atom1[c], atom2[c]}) {
        if (a < 0) continue;
        find_state(incident_[a], key)->color = color;
        fresh_[a].push_back({key, color});
      }
    }
    exchange(CommMode::Colours, true);
    exchange(CommMode::Colours, false);
    for (int a = 0; a < nall; a++) fresh_[a].clear();
  }
  int ncolors = 0;
  for (int c : colors) ncolors = std::max(ncolors, c + 1);
  int ncolors_all = 0;
  MPI_Allreduce(&ncolors, &ncolors_all, 1, MPI_INT, MPI_MAX, world);
  return ncolors_all;
}

bool FixWetStereoCollide::distributed_round(const std::vector<double> &records,
                                            const std::vector<int> &partners, int round,
                                            const std::unordered_map<tagint, int> &owned,
                                            bool &more)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  tagint *tag = atom->tag;
  const int ncontacts = static_cast<int>(partners.size());

  // the bodies: each atom once, by its owned copy where this rank owns it
  std::vector<int> slot_of(nall, -1), atom_of;
  std::vector<Body> bodies;
  std::unordered_map<tagint, int> slot_of_tag;
  auto body_of = [&](int i) {
    Body b;
    b.v = Vec3(vdrift_[i][0], vdrift_[i][1], vdrift_[i][2]);
    b.omega = Vec3(wdrift_[i][0], wdrift_[i][1], wdrift_[i][2]);
    b.inv_mass = 1.0 / atom->rmass[i];
    b.radius = atom->radius[i];
    return b;
  };
  auto slot = [&](int i) {
    const auto own = owned.find(tag[i]);
    const int a = own != owned.end() ? own->second : i;
    const auto found = slot_of_tag.find(tag[a]);
    if (found != slot_of_tag.end()) return found->second;
    const int s = static_cast<int>(bodies.size());
    slot_of_tag.emplace(tag[a], s);
    slot_of[a] = s;
    atom_of.push_back(a);
    bodies.push_back(body_of(a));
    return s;
  };
  // the contacts in the order of their keys, as the gathered solve lists them (and its output)
  std::vector<int> by_key(ncontacts);
  std::iota(by_key.begin(), by_key.end(), 0);
  auto key_less = [](const ContactKey &a, const ContactKey &b) {
    return a.tag1 != b.tag1 ? a.tag1 < b.tag1 : a.key2 < b.key2;
  };
  std::sort(by_key.begin(), by_key.end(), [&](int a, int b) {
    return key_less(key_of(&records[a * C_SIZE]), key_of(&records[b * C_SIZE]));
  });
  std::vector<const double *> rec(ncontacts);
  std::vector<SolverContact> contacts(ncontacts);
  std::vector<int> atom1(ncontacts), atom2(ncontacts);
  std::vector<ContactKey> keys(ncontacts);
  bool duplicate = false;
  for (int c = 0; c < ncontacts; c++) {
    const double *r = rec[c] = &records[by_key[c] * C_SIZE];
    const int i = owned.at(static_cast<tagint>(r[C_TAG1]));
    const int j = partners[by_key[c]];
    const int b1 = slot(i), b2 = j >= 0 ? slot(j) : -1;
    contacts[c] = solver_contact(r, b1, b2, models_, round == 1);
    atom1[c] = atom_of[b1];
    atom2[c] = b2 >= 0 ? atom_of[b2] : -1;
    keys[c] = key_of(r);
    duplicate = duplicate || (c > 0 && keys[c] == keys[c - 1]);
  }

  // the colours: those of the last colouring if no rank's contacts changed since (a resting bed),
  // else new ones. A pair found through two periodic images of one atom (a box shorter than the
  // neighbor cutoff) is two contacts of one key, which the colouring by keys cannot tell apart:
  // such a round is solved gathered.
  bool same = static_cast<int>(colored_keys_.size()) == ncontacts;
  for (int k = 0; same && k < ncontacts; k++) same = keys[k] == colored_keys_[k];
  int flags[2] = {same ? 0 : 1, duplicate ? 1 : 0}, flags_all[2] = {0, 0};
  MPI_Allreduce(flags, flags_all, 2, MPI_INT, MPI_MAX, world);
  if (flags_all[1]) return false;
  std::vector<int> colors(ncontacts);
  int ncolors = ncolors_;
  if (flags_all[0]) {
    ncolors = color_distributed(keys, atom1, atom2, colors);
    colored_keys_ = keys;
    colored_colors_ = colors;
    ncolors_ = ncolors;
  } else {
    colors = colored_colors_;
  }
  // the owned atoms' velocities before the round, for the energy the impulses remove
  std::vector<Body> before(nlocal);
  for (int i = 0; i < nlocal; i++) before[i] = body_of(i);
  const std::vector<int> order = WETLB::Collision::colored_order(colors, keys);
  std::vector<int> colour_ends(ncolors, 0);
  for (int c : colors) colour_ends[c]++;
  std::partial_sum(colour_ends.begin(), colour_ends.end(), colour_ends.begin());

  touched_.assign(nall, 0);
  touched_list_.clear();
  RankExchange rank_exchange(this, atom_of, slot_of, contacts);
  const std::vector<double> heights(bodies.size(), 0.0);    // shock propagation is not run
  WETLB::Collision::SolverOptions options = solver_options(order, heights);
  options.colour_ends = &colour_ends;
  options.exchange = &rank_exchange;
  const auto result = WETLB::Collision::resolve_contacts(bodies, contacts, options);
  if (result.shock_needed) return false;

  // the impacts and the energy they removed, summed over the ranks (the energy of the atoms
  // this rank owns, exactly); the impacts of each atom at its owner
  WETLB::Collision::LongSum energy;
  for (int i = 0; i < nlocal; i++) {
    const Body after = body_of(i);
    if (after.v == before[i].v && after.omega == before[i].omega) continue;
    energy.add(before[i].kinetic_energy() - after.kinetic_energy());
    if (record_jumps_) {
      const double change[6] = {after.v[0] - before[i].v[0],         after.v[1] - before[i].v[1],
                                after.v[2] - before[i].v[2],         after.omega[0] - before[i].omega[0],
                                after.omega[1] - before[i].omega[1], after.omega[2] - before[i].omega[2]};
      record_jump(tag[i], change);
    }
  }
  std::int64_t nimpacts = static_cast<std::int64_t>(result.impacts.size());
  step_[ENERGY_STEP] += reduce_energy(energy, nimpacts) * force->mvv2e;
  step_[IMPACTS_STEP] += static_cast<double>(nimpacts);
  step_[SWEEPS_STEP] += result.sweeps + result.resting_sweeps;
  more = nimpacts > 0;

  // the resting impulses of this step, summed over its rounds, kept with atom 1
  for (std::size_t c = 0; c < result.resting_impulse.size(); c++) {
    const Vec3 &p = result.resting_impulse[c];
    if (p.isZero(0.0)) continue;
    const double *r = rec[c];
    History *h = owned_history(owned, r[C_TAG1], r[C_KEY2], true);
    if (!h->has_warm) h->warm = {0.0, 0.0, 0.0};
    h->has_warm = true;
    for (int d = 0; d < 3; d++) h->warm[d] += p[d];
  }
  open_rebound_windows(
      result.impacts, owned, [&](int c) { return rec[c]; },
      [&](double t) { return bodies[slot_of_tag.at(static_cast<tagint>(t))].radius; });
  counts_.assign(nall, 0.0);
  for (const auto &impact : result.impacts) {
    const double *r = rec[impact.contact];
    // a pair that had its impact approaches anew from the velocity it has then
    if (History *h = owned_history(owned, r[C_TAG1], r[C_KEY2], false)) h->has_approach = false;
    counts_[atom1[impact.contact]] += 1.0;
    if (atom2[impact.contact] >= 0) counts_[atom2[impact.contact]] += 1.0;
    const int i = atom1[impact.contact];
    const auto &imp = impact.impact;
    rows_.push_back(ImpactRow{
        r[C_TAG1], r[C_KEY2] > 0.0 ? r[C_KEY2] : 0.0, imp.stokes, imp.restitution,
        static_cast<double>(imp.regime), imp.normal_impulse, imp.tangential_impulse,
        imp.reference_velocity > 0.0 ? imp.reference_velocity : imp.normal_approach_velocity,
        atom->mask[i]});
  }
  exchange(CommMode::Counts, true);
  for (int i = 0; i < nlocal; i++) sphere_impacts_[i] += static_cast<int>(counts_[i]);
  return true;
}

// The messages of the distributed solve: for the atoms of a message that have something to send,
// their position in it and their values, after the count of such atoms.

// a changed drift velocity for atom i (replacing its own), to be sent on
void FixWetStereoCollide::take_velocity(int i, const double *buf, int &m)
{
  for (int d = 0; d < 3; d++) vdrift_[i][d] = buf[m++];
  for (int d = 0; d < 3; d++) wdrift_[i][d] = buf[m++];
  touch(i);
}

// a contact state for atom i: in Incident mode one of its contacts, in Colours mode a colour
// newly known, to be sent on unless it was known here already
void FixWetStereoCollide::take_state(int i, const ColoringState &state)
{
  if (comm_mode_ == CommMode::Incident) {
    incident_[i].push_back(state);
  } else if (ColoringState *own = find_state(incident_[i], state.key)) {
    if (own->color >= 0) return;
    own->color = state.color;
    fresh_[i].push_back(state);
  }
}

int FixWetStereoCollide::pack_reverse_comm(int n, int first, double *buf)
{
  if (n == 0) return 0;
  int m = 1, count = 0;
  const int capacity = comm_reverse * n;
  for (int k = 0; k < n; k++) {
    const int i = first + k;
    const int start = m;
    switch (comm_mode_) {
      case CommMode::Sync:
        if (!touched_[i]) continue;
        buf[m++] = k;
        for (int d = 0; d < 3; d++) buf[m++] = vdrift_[i][d];
        for (int d = 0; d < 3; d++) buf[m++] = wdrift_[i][d];
        break;
      case CommMode::Incident:
      case CommMode::Colours: {
        const auto &list = comm_mode_ == CommMode::Incident ? incident_[i] : fresh_[i];
        if (list.empty()) continue;
        if (!pack_states(list, k, buf, m, capacity)) comm_overflow_ = true;
        break;
      }
      case CommMode::Counts:
        if (counts_[i] == 0.0) continue;
        buf[m++] = k;
        buf[m++] = counts_[i];
        break;
      case CommMode::Kicks:
        if (kicks_[i].empty()) continue;
        if (m + 2 + 5 * static_cast<int>(kicks_[i].size()) > capacity) {
          comm_overflow_ = true;
          continue;
        }
        buf[m++] = k;
        buf[m++] = static_cast<double>(kicks_[i].size());
        for (const Kick &kick : kicks_[i])
          for (double value : kick) buf[m++] = value;
        break;
      case CommMode::Drift:
        continue;
    }
    if (m > start) count++;
  }
  buf[0] = count;
  return m;
}

void FixWetStereoCollide::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (n == 0) return;
  const int count = static_cast<int>(buf[0]);
  int m = 1;
  for (int e = 0; e < count; e++) {
    const int i = list[static_cast<int>(buf[m++])];
    switch (comm_mode_) {
      case CommMode::Sync:
        take_velocity(i, buf, m);
        break;
      case CommMode::Incident:
      case CommMode::Colours:
        unpack_states(buf, m, [&](const ColoringState &state) { take_state(i, state); });
        break;
      case CommMode::Counts:
        counts_[i] += buf[m++];
        break;
      case CommMode::Kicks: {
        const int size = static_cast<int>(buf[m++]);
        for (int q = 0; q < size; q++, m += 5)
          kicks_[i].push_back({buf[m], buf[m + 1], buf[m + 2], buf[m + 3], buf[m + 4]});
        break;
      }
      case CommMode::Drift:
        break;
    }
  }
}

int FixWetStereoCollide::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                           int * /*pbc*/)
{
  int m = 0;
  if (comm_mode_ == CommMode::Drift) {
    for (int k = 0; k < n; k++) {
      const int j = list[k];
      for (int d = 0; d < 3; d++) buf[m++] = vdrift_[j][d];
      for (int d = 0; d < 3; d++) buf[m++] = wdrift_[j][d];
      for (int d = 0; d < 3; d++) buf[m++] = afluid_[j][d];
    }
    return m;
  }
  if (n == 0) return 0;    // CommTiled sends what pack returns, into a receive of 0 values
  int count = 0;
  m = 1;
  const int capacity = comm_forward * n;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    if (comm_mode_ == CommMode::Sync) {
      if (!touched_[j]) continue;
      buf[m++] = k;
      for (int d = 0; d < 3; d++) buf[m++] = vdrift_[j][d];
      for (int d = 0; d < 3; d++) buf[m++] = wdrift_[j][d];
      count++;
      continue;
    }
    const auto &states = comm_mode_ == CommMode::Incident ? incident_[j] : fresh_[j];
    if (states.empty()) continue;
    if (!pack_states(states, k, buf, m, capacity)) {
      comm_overflow_ = true;
      continue;
    }
    count++;
  }
  buf[0] = count;
  return m;
}

void FixWetStereoCollide::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_mode_ == CommMode::Drift) {
    for (int i = first; i < first + n; i++) {
      for (int d = 0; d < 3; d++) vdrift_[i][d] = buf[m++];
      for (int d = 0; d < 3; d++) wdrift_[i][d] = buf[m++];
      for (int d = 0; d < 3; d++) afluid_[i][d] = buf[m++];
    }
    return;
  }
  if (n == 0) return;
  const int count = static_cast<int>(buf[0]);
  m = 1;
  for (int e = 0; e < count; e++) {
    const int i = first + static_cast<int>(buf[m++]);
    if (comm_mode_ == CommMode::Sync) {
      take_velocity(i, buf, m);
      continue;
    }
    if (comm_mode_ == CommMode::Incident) incident_[i].clear();
    unpack_states(buf, m, [&](const ColoringState &state) { take_state(i, state); });
  }
}
