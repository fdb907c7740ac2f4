/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: the restart companion files (write_restart, read_fluid)
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <algorithm>
#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

namespace {
// first values of a companion file: "WLBF" and the layout's version (2: processor grid, place and
// offset of the rank's block in the header; version 1 files, without them, are refused)
constexpr int kMagic = 0x46424c57;
constexpr int kVersion = 2;
// magic, version, ranks, processor grid (3), this rank's place in it (3), lattice (3), offset (3)
// and size (3) of its block, bytes per value, streaming (1: aa), parity of the AA layout
constexpr int kHeader = 20;

// the header of this rank's file in this run, but for the parity (header[19])
void layout(const Comm *comm, const int global_n[3], const int offset[3], const int local_n[3],
            int bytes, int aa, int header[kHeader])
{
  header[0] = kMagic;
  header[1] = kVersion;
  header[2] = comm->nprocs;
  for (int d = 0; d < 3; d++) {
    header[3 + d] = comm->procgrid[d];
    header[6 + d] = comm->myloc[d];
    header[9 + d] = global_n[d];
    header[12 + d] = offset[d];
    header[15 + d] = local_n[d];
  }
  header[18] = 16 * bytes + aa;
  header[19] = 0;
}

// header[first .. first + 3) as "a x b x c"
std::string triple(const int *h, int first)
{
  return fmt::format("{} x {} x {}", h[first], h[first + 1], h[first + 2]);
}

// The lowest rank's complaint about its companion file ("" for none) stops the run on every rank,
// with that rank's message.
void stop_on_first(LAMMPS *lmp, const std::string &mine, FILE *fp)
{
  const int me = lmp->comm->me;
  int bad = mine.empty() ? lmp->comm->nprocs : me, first = 0;
  MPI_Allreduce(&bad, &first, 1, MPI_INT, MPI_MIN, lmp->world);
  if (first == lmp->comm->nprocs) return;
  if (fp) fclose(fp);
  int length = me == first ? static_cast<int>(mine.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, lmp->world);
  std::string message = me == first ? mine : std::string(length, ' ');
  MPI_Bcast(&message[0], length, MPI_CHAR, first, lmp->world);
  lmp->error->all(FLERR, "{}: {}", kStyle, message);
}
}    // namespace

// Restart: every rank writes its populations to FILE.lb.ID.RANK next to the restart file; fix
// lb/ibm ... read_fluid FILE reads them back (same number of ranks and processor grid).
void FixLbIbm::write_restart_file(const char *file)
{
  const std::string name = fmt::format("{}.lb.{}.{}", file, id, comm->me);
  FILE *fp = fopen(name.c_str(), "wb");
  if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, name);
  // the decomposition, the lattice, the bytes per value, the streaming (1 for AA) and the parity of
  // the AA layout
  const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
  int header[kHeader];
  layout(comm, global_n_, offset_, local_n_, bytes, aa, header);
  header[19] = grid_->parity();
  fwrite(header, sizeof(int), kHeader, fp);
  fwrite(&lattice_steps_, sizeof(bigint), 1, fp);
  fwrite(&mass0_, sizeof(double), 1, fp);
  fwrite(grid_->state(), grid_->bytes_per_value(), D3Q19::Q * grid_->nodes(), fp);
  // the coupling: the force field of the last step (the diagnostics need it) and, per sphere, the
  // inner-fluid integrals and the held loads
  const int has_field = grid_->has_force_field() ? 1 : 0;
  fwrite(&has_field, sizeof(int), 1, fp);
  if (has_field)
    for (int c = 0; c < 3; c++) fwrite(grid_->force_field(c), sizeof(double), grid_->nodes(), fp);
  std::vector<double> spheres;
  if (coupler_)
    for (const auto &entry : coupler_->previous_inner()) {
      spheres.push_back(static_cast<double>(entry.first));
      for (double v : entry.second) spheres.push_back(v);
      auto held = loads_.find(entry.first);
      for (int d = 0; d < 12; d++) spheres.push_back(held == loads_.end() ? 0.0 : held->second[d]);
      auto a = acceleration_.find(entry.first);
      for (int d = 0; d < 6; d++) spheres.push_back(a == acceleration_.end() ? 0.0 : a->second[d]);
      // impulses not yet seen by a lattice step
      const std::array<double, 6> none{};
      const std::array<double, 6> *jump = &none;
      if (auto *collision_source = collision_jumps()) {
        auto &source = *collision_source;
        auto found = source.find(entry.first);
        if (found != source.end()) jump = &found->second;
      }
      for (int d = 0; d < 6; d++) spheres.push_back((*jump)[d]);
    }
  const int nspheres = static_cast<int>(spheres.size() / kRestartValues);
  fwrite(&nspheres, sizeof(int), 1, fp);
  fwrite(spheres.data(), sizeof(double), spheres.size(), fp);
  fclose(fp);
}

// Every fault of a companion file (missing, truncated, longer, of an older version, or written for
// another processor grid, lattice, precision or streaming) stops the run with an ERROR that names
// the file and what differs.
void FixLbIbm::read_fluid_state()
{
  const std::string name = fmt::format("{}.lb.{}.{}", read_fluid_, id, comm->me);
  FILE *fp = fopen(name.c_str(), "rb");
  std::string fault;
  if (!fp)
    fault = fmt::format("cannot open the fluid state {}: {} (write_restart {} writes {}.lb.{}.RANK "
                        "for fix ID {} on each of the ranks that read it back)",
                        name, utils::getsyserror(), read_fluid_, read_fluid_, id, id);
  long size = 0;
  if (fp) {
    fseek(fp, 0, SEEK_END);
    size = ftell(fp);
    rewind(fp);
  }
  // reads count values unless a fault was found; a short read is a truncated file
  auto read = [&](void *data, std::size_t bytes, std::size_t count, const char *part) {
    if (!fault.empty() || count == 0) return;
    if (fread(data, bytes, count, fp) != count)
      fault = fmt::format("the fluid state {} is truncated: it ends in {} ({} bytes)", name, part,
                          size);
  };
  int header[kHeader] = {0};
  read(header, sizeof(int), kHeader, "its header");
  if (fault.empty() && (header[0] != kMagic || header[1] != kVersion))
    fault = header[0] == kMagic
        ? fmt::format("the fluid state {} has layout version {}, this build reads version {}: "
                      "write it again with this build",
                      name, header[1], kVersion)
        : fmt::format("{} is not a fluid state of fix lb/ibm (or one written before its layout "
                      "version {})",
                      name, kVersion);
  if (fault.empty()) {
    const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
    int run[kHeader];
    layout(comm, global_n_, offset_, local_n_, bytes, aa, run);
    auto differs = [&](int first, int last) {
      return !std::equal(header + first, header + last, run + first);
    };
    auto both = [&](int first, const char *what) {
      return fmt::format("{} {} (this run: {})", what, triple(header, first), triple(run, first));
    };
    std::vector<std::string> what;
    if (differs(2, 3))
      what.push_back(fmt::format("was written on {} rank(s) (this run: {})", header[2], run[2]));
    else if (differs(3, 6))
      what.push_back(both(3, "was written on the processor grid"));
    else if (differs(6, 9))
      what.push_back(both(6, "was written by the rank at place"));
    if (differs(9, 12)) what.push_back(both(9, "holds a lattice of"));
    if (!differs(2, 12) && differs(12, 18))
      what.push_back(fmt::format("holds the block of {} nodes at {} (this run: {} at {}): another "
                                 "decomposition of the box",
                                 triple(header, 15), triple(header, 12), triple(run, 15),
                                 triple(run, 12)));
    auto precision = [](int b) { return b == 4 ? "single" : (b == 8 ? "double" : "unknown"); };
    if (header[18] / 16 != bytes)
      what.push_back(fmt::format("has precision {} (this run: precision {})",
                                 precision(header[18] / 16), precision(bytes)));
    if (header[18] % 16 != aa)
      what.push_back(fmt::format("has streaming {} (this run: streaming {})",
                                 header[18] % 16 ? "aa" : "ab", aa ? "aa" : "ab"));
    if (!what.empty()) {
      fault = fmt::format("the fluid state {} ", name);
      for (std::size_t k = 0; k < what.size(); k++)
        fault += (k == 0 ? "" : (k + 1 == what.size() ? " and " : ", ")) + what[k];
      fault += "; read it with the lattice, ranks, processor grid, precision and streaming of the "
               "run that wrote it";
    }
  }
  bigint steps = 0;
  double mass0 = 0.0;
  int has_field = 0, nspheres = 0;
  std::vector<double> field;
  std::vector<double> spheres;
  read(&steps, sizeof(bigint), 1, "its step count");
  read(&mass0, sizeof(double), 1, "its initial mass");
  // read into a copy: the grid keeps its state until the whole file is read
  std::vector<char> state(fault.empty() ? grid_->bytes_per_value() * D3Q19::Q * grid_->nodes() : 0);
  read(state.data(), 1, state.size(), "the populations");
  read(&has_field, sizeof(int), 1, "the force-field flag");
  if (has_field) field.resize(3 * grid_->nodes());
  read(field.data(), sizeof(double), field.size(), "the force field");
  read(&nspheres, sizeof(int), 1, "the sphere count");
  if (fault.empty() && (nspheres < 0 || (size - ftell(fp)) / (kRestartValues * 8L) < nspheres))
    fault = fmt::format("the fluid state {} is truncated: it ends in the coupling state of its "
                        "{} sphere(s) ({} bytes)",
                        name, nspheres, size);
  if (fault.empty()) spheres.resize(kRestartValues * static_cast<std::size_t>(nspheres));
  read(spheres.data(), sizeof(double), spheres.size(), "the spheres");
  if (fault.empty() && ftell(fp) != size)
    fault = fmt::format("the fluid state {} has {} bytes after its content ({} bytes): not a "
                        "file of this layout",
                        name, size - ftell(fp), size);
  stop_on_first(lmp, fault, fp);
  fclose(fp);
  std::copy(state.begin(), state.end(), static_cast<char *>(grid_->state()));
  if (has_field) {
    grid_->enable_force_field();
    for (int c = 0; c < 3; c++)
      std::copy(field.begin() + c * grid_->nodes(), field.begin() + (c + 1) * grid_->nodes(),
                grid_->force_field(c));
  }
  pending_inner_.clear();
  loads_.clear();
  acceleration_.clear();
  pending_jumps_.clear();
  for (int s = 0; s < nspheres; s++) {
    const double *v = &spheres[kRestartValues * s];
    const tagint tag = static_cast<tagint>(v[0]);
    pending_inner_[tag] = std::vector<double>(v + 1, v + 8);
    std::array<double, 12> &held = loads_[tag];
    for (int d = 0; d < 12; d++) held[d] = v[8 + d];
    std::array<double, 6> &a = acceleration_[tag];
    for (int d = 0; d < 6; d++) a[d] = v[20 + d];
    bool any = false;
    for (int d = 0; d < 6; d++) any |= v[26 + d] != 0.0;
    if (any) {
      std::array<double, 6> &jump = pending_jumps_[tag];
      for (int d = 0; d < 6; d++) jump[d] = v[26 + d];
    }
  }
  grid_->set_parity(header[19]);    // AA: where the layout is in its cycle
  lattice_steps_ = steps;
  mass0_ = mass0;
}
