/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: the restart companion files (write_restart, read_fluid)
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "comm.h"
#include "error.h"
#include "utils.h"

#include <algorithm>
#include <cstdio>
#include <mpi.h>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// Restart: every rank writes its populations to FILE.lb.ID.RANK next to the restart file; fix
// lb/ibm ... read_fluid FILE reads them back (same number of ranks and processor grid).
void FixLbIbm::write_restart_file(const char *file)
{
  const std::string name = fmt::format("{}.lb.{}.{}", file, id, comm->me);
  FILE *fp = fopen(name.c_str(), "wb");
  if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, name);
  // the lattice, the bytes per value, the streaming (1 for AA) and the parity of the AA layout
  const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
  const int header[10] = {comm->nprocs, global_n_[0], global_n_[1], global_n_[2], local_n_[0],
                          local_n_[1],  local_n_[2],  bytes,        aa,           grid_->parity()};
  fwrite(header, sizeof(int), 10, fp);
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

void FixLbIbm::read_fluid_state()
{
  const std::string name = fmt::format("{}.lb.{}.{}", read_fluid_, id, comm->me);
  FILE *fp = fopen(name.c_str(), "rb");
  int ok = fp ? 1 : 0, all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, world);
  if (!all_ok) {
    if (fp) fclose(fp);
    error->all(FLERR,
               "{}: cannot read the fluid state {}.lb.{}.<rank> (written by write_restart "
               "with the same fix ID and number of ranks)",
               kStyle, read_fluid_, id);
  }
  int header[10];
  utils::sfread(FLERR, header, sizeof(int), 10, fp, name.c_str(), error);
  const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
  const int expected[9] = {comm->nprocs, global_n_[0], global_n_[1],
                           global_n_[2], local_n_[0],  local_n_[1],
                           local_n_[2],  bytes,        aa};
  int match = std::equal(header, header + 9, expected) ? 1 : 0, all_match = 0;
  MPI_Allreduce(&match, &all_match, 1, MPI_INT, MPI_MIN, world);
  if (!all_match) {
    fclose(fp);
    error->all(FLERR,
               "{}: the fluid state in {} was written for another lattice or processor "
               "grid, precision or streaming",
               kStyle, name);
  }
  bigint steps;
  double mass0;
  utils::sfread(FLERR, &steps, sizeof(bigint), 1, fp, name.c_str(), error);
  utils::sfread(FLERR, &mass0, sizeof(double), 1, fp, name.c_str(), error);
  utils::sfread(FLERR, grid_->state(), grid_->bytes_per_value(), D3Q19::Q * grid_->nodes(), fp,
                name.c_str(), error);
  int has_field = 0, nspheres = 0;
  utils::sfread(FLERR, &has_field, sizeof(int), 1, fp, name.c_str(), error);
  if (has_field) {
    grid_->enable_force_field();
    for (int c = 0; c < 3; c++)
      utils::sfread(FLERR, grid_->force_field(c), sizeof(double), grid_->nodes(), fp, name.c_str(),
                    error);
  }
  utils::sfread(FLERR, &nspheres, sizeof(int), 1, fp, name.c_str(), error);
  std::vector<double> spheres(kRestartValues * static_cast<std::size_t>(nspheres));
  utils::sfread(FLERR, spheres.data(), sizeof(double), spheres.size(), fp, name.c_str(), error);
  fclose(fp);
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
  grid_->set_parity(header[9]);    // AA: where the layout is in its cycle
  lattice_steps_ = steps;
  mass0_ = mass0;
}
