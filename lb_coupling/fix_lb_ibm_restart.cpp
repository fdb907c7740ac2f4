/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: the restart companion file (write_restart, read_fluid)
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// The companion file FILE.lb.ID of write_restart FILE holds the fluid in global node order, so that
// any number of ranks on any processor grid reads it back:
//   header   kHeader int64 values (below);
//   slots    D3Q19::Q arrays of N = nx ny nz values (float or double, as the grid stores them:
//            f - w_s in single precision), slot s of global node (i, j, k) at
//            s N + (k ny + j) nx + i; what a slot holds is the grid's (the AA layout at the
//            recorded parity);
//   field    with the field flag, 3 arrays of N doubles: the immersed boundary's force density
//            of the last lattice step, which the diagnostics of the next output read.
// The spheres' coupling state is per atom (FixLbIbm::state_), in LAMMPS's own restart file.
// Native byte order. The ranks write and read their blocks with collective MPI-IO (BlockArray).
// The halo needs no saving: both grids refill it (the
// exchange before a step that streams from it) before they read it.
//
// Safety: the file is written as FILE.lb.ID.part, synced, and renamed when complete, so that a run
// killed while writing leaves the previous companion intact; it records the step it was written at,
// and read_fluid refuses a file whose step is not the step read_restart set.
namespace {
constexpr std::int64_t kMagic = 0x46424c57;    // "WLBF"
// 3: one file in global node order (2: one file per rank, FILE.lb.ID.RANK, read on the same grid)
constexpr std::int64_t kVersion = 3;
enum Header {
  H_MAGIC,
  H_VERSION,
  H_NX,
  H_NY,
  H_NZ,
  H_BYTES,        // bytes per population value: 8 (double) or 4 (single)
  H_STREAMING,    // 1: aa, 0: ab
  H_PARITY,       // where the AA layout is in its cycle
  H_FIELD,        // 1: the force field follows the slots
  H_UNUSED,
  H_TIMESTEP,         // update->ntimestep when written
  H_LATTICE_STEPS,    // lattice steps taken since the fluid was made
  H_MASS0,            // the initial fluid mass, the bits of a double
  kHeader = 16
};
constexpr MPI_Offset kHeaderBytes = kHeader * sizeof(std::int64_t);

std::string triple(const std::int64_t *h)
{
  return fmt::format("{} x {} x {}", h[0], h[1], h[2]);
}

std::string mpi_message(int code)
{
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  return std::string(text, length);
}

// The lowest rank's complaint ("" for none) stops the run on every rank, with that rank's message.
void stop_on_first(LAMMPS *lmp, const std::string &mine, MPI_File *fh)
{
  const int me = lmp->comm->me;
  int bad = mine.empty() ? lmp->comm->nprocs : me, first = 0;
  MPI_Allreduce(&bad, &first, 1, MPI_INT, MPI_MIN, lmp->world);
  if (first == lmp->comm->nprocs) return;
  if (fh && *fh != MPI_FILE_NULL) MPI_File_close(fh);
  int length = me == first ? static_cast<int>(mine.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first, lmp->world);
  std::string message = me == first ? mine : std::string(length, ' ');
  MPI_Bcast(&message[0], length, MPI_CHAR, first, lmp->world);
  lmp->error->all(FLERR, "{}: {}", kStyle, message);
}

// One array of the block (a population slot or a force-field component, halo included, x
// fastest) to and from its place in a global array of the file, through a file view of the block
// (a subarray of the global lattice). The interior rows go in chunks of at most kChunkBytes through
// a contiguous buffer, one collective call per chunk (every rank makes as many calls as the rank
// with the most chunks, the extra ones empty). On this machine a read through an MPI datatype of
// the interior instead ran at a tenth of the disk's speed (Open MPI 4.1), and one buffer of the
// whole block at a third: the kernel's copy into a buffer that no longer fits in the cache.
class BlockArray {
 public:
  static constexpr std::size_t kChunkBytes = 4 << 20;

  BlockArray(MPI_Comm world, const int global[3], const int offset[3], const int local[3],
             MPI_Datatype value, int bytes) :
      value_(value),
      bytes_(bytes)
  {
    const int whole[3] = {global[2], global[1], global[0]};
    const int part[3] = {local[2], local[1], local[0]};
    const int start[3] = {offset[2], offset[1], offset[0]};
    MPI_Type_create_subarray(3, whole, part, start, MPI_ORDER_C, value, &view_);
    MPI_Type_commit(&view_);
    for (int d = 0; d < 3; d++) n_[d] = local[d];
    rows_ = n_[1] * n_[2];
    chunk_rows_ = static_cast<int>(std::max<std::size_t>(1, kChunkBytes / row_bytes()));
    int mine = (rows_ + chunk_rows_ - 1) / chunk_rows_;
    MPI_Allreduce(&mine, &chunks_, 1, MPI_INT, MPI_MAX, world);
    buffer_.resize(std::min(rows_, chunk_rows_) * row_bytes());
  }
  ~BlockArray() { MPI_Type_free(&view_); }
  BlockArray(const BlockArray &) = delete;
  BlockArray &operator=(const BlockArray &) = delete;

  // the array (nodes in WETLB::LB::node_index layout) at byte offset disp of the file
  int write(MPI_File fh, MPI_Offset disp, const void *array)
  {
    return transfer(fh, disp, const_cast<void *>(array), true);
  }
  int read(MPI_File fh, MPI_Offset disp, void *array) { return transfer(fh, disp, array, false); }

 private:
  MPI_Datatype value_, view_ = MPI_DATATYPE_NULL;
  int bytes_, n_[3], rows_, chunk_rows_, chunks_ = 0;
  std::vector<char> buffer_;
  std::size_t row_bytes() const { return static_cast<std::size_t>(n_[0]) * bytes_; }
  // the first interior node of row r = j + ny k
  char *row(void *array, int r) const
  {
    return static_cast<char *>(array) + WETLB::LB::node_index(n_, 0, r % n_[1], r / n_[1]) * bytes_;
  }
  int transfer(MPI_File fh, MPI_Offset disp, void *array, bool out)
  {
    int code = MPI_File_set_view(fh, disp, value_, view_, "native", MPI_INFO_NULL);
    MPI_Status status;
    for (int c = 0; c < chunks_; c++) {
      const int first = std::min(rows_, c * chunk_rows_);
      const int last = std::min(rows_, first + chunk_rows_);
      const int count = static_cast<int>((last - first) * row_bytes() / bytes_);
      if (out)
        for (int r = first; r < last; r++)
          std::memcpy(&buffer_[(r - first) * row_bytes()], row(array, r), row_bytes());
      const int done = out ? MPI_File_write_all(fh, buffer_.data(), count, value_, &status)
                           : MPI_File_read_all(fh, buffer_.data(), count, value_, &status);
      if (code == MPI_SUCCESS) code = done;
      if (!out && done == MPI_SUCCESS)
        for (int r = first; r < last; r++)
          std::memcpy(row(array, r), &buffer_[(r - first) * row_bytes()], row_bytes());
    }
    return code;
  }
};

// the sections' sizes in bytes
struct Sections {
  MPI_Offset slots, field;
  explicit Sections(const std::int64_t *h)
  {
    const MPI_Offset nodes = static_cast<MPI_Offset>(h[H_NX]) * h[H_NY] * h[H_NZ];
    slots = D3Q19::Q * nodes * h[H_BYTES];
    field = h[H_FIELD] ? 3 * nodes * static_cast<MPI_Offset>(sizeof(double)) : 0;
  }
  MPI_Offset total() const { return kHeaderBytes + slots + field; }
};
}    // namespace

std::string FixLbIbm::fluid_file(const char *restart) const
{
  return fmt::format("{}.lb.{}", restart, id);
}

// Called by write_restart (and restart) on every rank, after LAMMPS's own file is written.
void FixLbIbm::write_restart_file(const char *file)
{
  const double start = MPI_Wtime();
  const std::string name = fluid_file(file), part = name + ".part";
  std::int64_t header[kHeader] = {0};
  header[H_MAGIC] = kMagic;
  header[H_VERSION] = kVersion;
  for (int d = 0; d < 3; d++) header[H_NX + d] = global_n_[d];
  header[H_BYTES] = static_cast<std::int64_t>(grid_->bytes_per_value());
  header[H_STREAMING] = streaming_aa_ ? 1 : 0;
  header[H_PARITY] = grid_->parity();
  header[H_FIELD] = grid_->has_force_field() ? 1 : 0;
  header[H_TIMESTEP] = update->ntimestep;
  header[H_LATTICE_STEPS] = lattice_steps_;
  std::memcpy(&header[H_MASS0], &mass0_, sizeof(double));
  const Sections size(header);

  MPI_File fh = MPI_FILE_NULL;
  std::string fault;
  auto check = [&](int code, const char *what) {
    if (fault.empty() && code != MPI_SUCCESS)
      fault = fmt::format("writing {} failed in {}: {}", part, what, mpi_message(code));
  };
  check(MPI_File_open(world, part.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &fh),
        "opening it");
  stop_on_first(lmp, fault, &fh);
  // empty: a .part left by a killed write may be longer
  check(MPI_File_set_size(fh, 0), "emptying it");
  MPI_Status status;
  if (comm->me == 0)
    check(MPI_File_write_at(fh, 0, header, kHeader, MPI_INT64_T, &status), "the header");
  const MPI_Datatype value = header[H_BYTES] == 4 ? MPI_FLOAT : MPI_DOUBLE;
  const MPI_Offset nodes = size.slots / (D3Q19::Q * header[H_BYTES]);
  {
    const int vbytes = static_cast<int>(header[H_BYTES]);
    BlockArray slot(world, global_n_, offset_, local_n_, value, vbytes);
    const auto *state = static_cast<const char *>(grid_->state());
    for (int s = 0; s < D3Q19::Q; s++)
      check(slot.write(fh, kHeaderBytes + s * nodes * vbytes, state + s * grid_->nodes() * vbytes),
            "the populations");
  }
  if (header[H_FIELD]) {
    BlockArray component(world, global_n_, offset_, local_n_, MPI_DOUBLE, sizeof(double));
    for (int c = 0; c < 3; c++)
      check(component.write(fh, kHeaderBytes + size.slots + c * nodes * 8, grid_->force_field(c)),
            "the force field");
  }
  // on the disk before it takes the name: a crash after the rename finds it complete
  check(MPI_File_sync(fh), "syncing it");
  stop_on_first(lmp, fault, &fh);
  MPI_File_close(&fh);
  if (comm->me == 0 && std::rename(part.c_str(), name.c_str()) != 0)
    fault = fmt::format("cannot rename {} to {}: {}", part, name, utils::getsyserror());
  stop_on_first(lmp, fault, nullptr);
  write_time_ = MPI_Wtime() - start;
  if (comm->me == 0)
    utils::logmesg(lmp, "{}: fluid state written to {} ({} bytes, {:.3g} s)\n", kStyle, name,
                   static_cast<bigint>(size.total()), write_time_);
}

// read_fluid FILE, at the first init after read_restart FILE: the companion FILE.lb.ID on any
// number of ranks and processor grid. Every fault (missing, truncated, longer, of another layout,
// written at another step or for another lattice, precision or streaming) stops the run with an
// ERROR that names the file and what differs, before the fluid is changed.
void FixLbIbm::read_fluid_state()
{
  const double start = MPI_Wtime();
  const std::string name = fluid_file(read_fluid_.c_str());
  MPI_File fh = MPI_FILE_NULL;
  std::string fault;
  // rank 0 looks first, for the system's reason
  if (comm->me == 0) {
    if (FILE *fp = fopen(name.c_str(), "rb")) {
      fclose(fp);
    } else {
      fault = fmt::format("cannot open the fluid state {}: {} (write_restart {} writes it for fix "
                          "ID {})",
                          name, utils::getsyserror(), read_fluid_, id);
      const std::string legacy = name + ".0";
      if (FILE *old = fopen(legacy.c_str(), "rb")) {
        fclose(old);
        fault += fmt::format("; {} is a fluid state in the layout of older versions (one file "
                             "per rank): write it again with this build",
                             legacy);
      }
    }
  }
  stop_on_first(lmp, fault, &fh);
  const int opened = MPI_File_open(world, name.c_str(), MPI_MODE_RDONLY, MPI_INFO_NULL, &fh);
  if (opened != MPI_SUCCESS)
    fault = fmt::format("cannot open the fluid state {}: {}", name, mpi_message(opened));
  stop_on_first(lmp, fault, &fh);
  MPI_Offset bytes = 0;
  MPI_File_get_size(fh, &bytes);
  MPI_Status status;
  std::int64_t header[kHeader] = {0};
  if (bytes < kHeaderBytes)
    fault = fmt::format("the fluid state {} is truncated: it ends in its header ({} bytes)", name,
                        static_cast<bigint>(bytes));
  else if (MPI_File_read_at_all(fh, 0, header, kHeader, MPI_INT64_T, &status) != MPI_SUCCESS)
    fault = fmt::format("cannot read the header of the fluid state {}", name);
  else if (header[H_MAGIC] != kMagic)
    fault = fmt::format("{} is not a fluid state of fix lb/ibm (or one written before its layout "
                        "version {})",
                        name, kVersion);
  else if (header[H_VERSION] != kVersion)
    fault = fmt::format("the fluid state {} has layout version {}, this build reads version {}: "
                        "write it again with this build",
                        name, header[H_VERSION], kVersion);
  stop_on_first(lmp, fault, &fh);

  // the run that reads it must be the one that wrote it, continued
  const std::int64_t run_n[3] = {global_n_[0], global_n_[1], global_n_[2]};
  const std::int64_t bytes_per_value = static_cast<std::int64_t>(grid_->bytes_per_value());
  const std::int64_t aa = streaming_aa_ ? 1 : 0;
  std::vector<std::string> what;
  if (!std::equal(run_n, run_n + 3, header + H_NX))
    what.push_back(
        fmt::format("holds a lattice of {} (this run: {})", triple(header + H_NX), triple(run_n)));
  auto precision = [](std::int64_t b) {
    return b == 4 ? "single" : (b == 8 ? "double" : "unknown");
  };
  if (header[H_BYTES] != bytes_per_value)
    what.push_back(fmt::format("has precision {} (this run: precision {})",
                               precision(header[H_BYTES]), precision(bytes_per_value)));
  if (header[H_STREAMING] != aa)
    what.push_back(fmt::format("has streaming {} (this run: streaming {})",
                               header[H_STREAMING] ? "aa" : "ab", aa ? "aa" : "ab"));
  if (!what.empty()) {
    fault = fmt::format("the fluid state {} ", name);
    for (std::size_t k = 0; k < what.size(); k++)
      fault += (k == 0 ? "" : (k + 1 == what.size() ? " and " : ", ")) + what[k];
    fault += "; read it with the lattice, precision and streaming of the run that wrote it";
  } else if (header[H_TIMESTEP] != update->ntimestep) {
    fault =
        fmt::format("the fluid state {} was written at step {}, but this run starts at step {}: "
                    "it belongs to another restart file (read_fluid takes the FILE of the "
                    "read_restart before it)",
                    name, header[H_TIMESTEP], update->ntimestep);
  } else if (header[H_FIELD] < 0 || header[H_FIELD] > 1) {
    fault = fmt::format("{} is not a fluid state of fix lb/ibm (its header is damaged)", name);
  } else {
    const Sections size(header);
    const MPI_Offset ends[2] = {kHeaderBytes + size.slots, size.total()};
    const char *parts[2] = {"the populations", "the force field"};
    for (int p = 0; p < 2 && fault.empty(); p++)
      if (bytes < ends[p])
        fault = fmt::format("the fluid state {} is truncated: it ends in {} ({} bytes)", name,
                            parts[p], static_cast<bigint>(bytes));
    if (fault.empty() && bytes > size.total())
      fault =
          fmt::format("the fluid state {} has {} bytes after its content ({} bytes): not a "
                      "file of this layout",
                      name, static_cast<bigint>(bytes - size.total()), static_cast<bigint>(bytes));
  }
  stop_on_first(lmp, fault, &fh);

  const Sections size(header);
  const MPI_Datatype value = header[H_BYTES] == 4 ? MPI_FLOAT : MPI_DOUBLE;
  const MPI_Offset nodes = size.slots / (D3Q19::Q * header[H_BYTES]);
  auto check = [&](int code, const char *what) {
    if (fault.empty() && code != MPI_SUCCESS)
      fault =
          fmt::format("reading {} of the fluid state {} failed: {}", what, name, mpi_message(code));
  };
  {
    const int vbytes = static_cast<int>(header[H_BYTES]);
    BlockArray slot(world, global_n_, offset_, local_n_, value, vbytes);
    auto *state = static_cast<char *>(grid_->state());
    for (int s = 0; s < D3Q19::Q; s++)
      check(slot.read(fh, kHeaderBytes + s * nodes * vbytes, state + s * grid_->nodes() * vbytes),
            "the populations");
  }
  if (header[H_FIELD]) {
    grid_->enable_force_field();
    BlockArray component(world, global_n_, offset_, local_n_, MPI_DOUBLE, sizeof(double));
    for (int c = 0; c < 3; c++)
      check(component.read(fh, kHeaderBytes + size.slots + c * nodes * 8, grid_->force_field(c)),
            "the force field");
  }
  stop_on_first(lmp, fault, &fh);
  MPI_File_close(&fh);

  grid_->set_parity(static_cast<int>(header[H_PARITY]));    // AA: where the layout is in its cycle
  lattice_steps_ = header[H_LATTICE_STEPS];
  std::memcpy(&mass0_, &header[H_MASS0], sizeof(double));
  if (comm->me == 0)
    utils::logmesg(lmp, "{}: fluid state read from {} ({} bytes, {:.3g} s)\n", kStyle, name,
                   static_cast<bigint>(bytes), MPI_Wtime() - start);
}
