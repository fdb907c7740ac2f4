/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: diagnostics (the fix's vector, the NaN / Mach check, timings)
   and the VTK output
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// density and velocity of an interior node after the last step, with the force of that step
void FixLbIbm::node_state(int i, int j, int k, double &rho, double u[3]) const
{
  if (!grid_->has_force_field()) {
    grid_->node_moments(i, j, k, force_lb_, rho, u);
    return;
  }
  const std::size_t n = grid_->field_index(i, j, k);
  const double f[3] = {force_lb_[0] + grid_->force_field(0)[n],
                       force_lb_[1] + grid_->force_field(1)[n],
                       force_lb_[2] + grid_->force_field(2)[n]};
  grid_->node_moments(i, j, k, f, rho, u);
}

double FixLbIbm::local_mass() const
{
  double m = 0.0;
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) m += grid_->node_density(i, j, k);
  return m;
}

// NaN or Mach number above the limit: stop with the step and the node
void FixLbIbm::check_state()
{
  struct {
    double value;
    int rank;
  } mine = {0.0, comm->me}, worst;
  int where[3] = {0, 0, 0};
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        double mach = std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / D3Q19::cs2);
        if (!std::isfinite(mach) || !std::isfinite(rho)) mach = INFINITY;
        if (mach > mine.value) {
          mine.value = mach;
          where[0] = i + offset_[0];
          where[1] = j + offset_[1];
          where[2] = k + offset_[2];
        }
      }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (worst.value > kMachLimit) {
    MPI_Bcast(where, 3, MPI_INT, worst.rank, world);
    const double x[3] = {domain->boxlo[0] + (where[0] + 0.5) * dx_,
                         domain->boxlo[1] + (where[1] + 0.5) * dx_,
                         domain->boxlo[2] + (where[2] + 0.5) * dx_};
    error->all(FLERR,
               "{}: {} at step {} in node ({}, {}, {}) at ({}, {}, {}); reduce the "
               "velocities, the time step or the body force",
               kStyle,
               std::isfinite(worst.value)
                   ? fmt::format("lattice Mach number {:.4g} above {}", worst.value, kMachLimit)
                   : std::string("NaN in the fluid"),
               update->ntimestep, where[0], where[1], where[2], x[0], x[1], x[2]);
  }
}

void FixLbIbm::compute_diagnostics()
{
  if (diagnostics_step_ == update->ntimestep) return;
  diagnostics_step_ = update->ntimestep;
  double sums[5] = {0, 0, 0, 0, 0}, umax = 0.0;    // mass, momentum, kinetic energy
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        sums[0] += rho;
        for (int d = 0; d < 3; d++) sums[1 + d] += rho * u[d];
        const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        sums[4] += 0.5 * rho * uu;
        umax = std::max(umax, uu);
      }
  double total[5], umax_all;
  MPI_Allreduce(sums, total, 5, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&umax, &umax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  // lattice density 1 is rho_f; a node is a cell of volume dx^3
  const double cell_mass = rho_f_ * dx_ * dx_ * dx_;
  diagnostics_[0] = total[0] / mass0_ - 1.0;
  for (int d = 0; d < 3; d++) diagnostics_[1 + d] = cell_mass * total[1 + d] * velocity_scale_;
  diagnostics_[4] = cell_mass * total[4] * velocity_scale_ * velocity_scale_ * force->mvv2e;
  diagnostics_[5] = std::sqrt(umax_all) * velocity_scale_;
  diagnostics_[6] = std::sqrt(umax_all / D3Q19::cs2);
}

double FixLbIbm::compute_vector(int n)
{
  compute_diagnostics();
  return diagnostics_[n];
}

// time spent in the fluid and in the coupling during the run, on rank 0
void FixLbIbm::post_run()
{
  if (comm->me == 0 && lattice_time_ > 0.0)
    utils::logmesg(lmp,
                   "{}: {:.4g} s in lattice steps, of which {:.4g} s in the immersed-boundary "
                   "coupling ({} lattice steps, rank 0)\n",
                   kStyle, lattice_time_, coupling_time_, coupling_steps_);
  if (comm->me == 0 && marker_passes_ > 0)
    utils::logmesg(lmp,
                   "{}: {:.4g} s in {} marker passes of the direct forcing (interpolation and "
                   "spreading, rank 0): {:.4g} us per marker per pass\n",
                   kStyle, pass_time_, marker_passes_, 1e6 * pass_time_ / marker_passes_);
  if (vtk_frames_ > 0) {
    // every rank's share: the slowest writer and the bytes of all pieces
    double time_max = 0.0, bytes = 0.0;
    MPI_Reduce(&vtk_time_, &time_max, 1, MPI_DOUBLE, MPI_MAX, 0, world);
    MPI_Reduce(&vtk_bytes_, &bytes, 1, MPI_DOUBLE, MPI_SUM, 0, world);
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "{}: {:.4g} s writing {} VTK frames ({}, {:.4g} MB of values per frame; "
                     "slowest rank)\n",
                     kStyle, time_max, vtk_frames_, vtk_double_ ? "float64" : "float32",
                     1e-6 * bytes / vtk_frames_);
  }
  lattice_time_ = coupling_time_ = pass_time_ = vtk_time_ = vtk_bytes_ = 0.0;
  coupling_steps_ = marker_passes_ = 0;
  vtk_frames_ = 0;
}

// VTK XML image data: one piece per rank (.vti) and a .pvti that ParaView opens. A lattice node is a
// VTK cell (the nodes sit at cell centres), so the values are cell data and the image's points are
// the cell corners, from boxlo with spacing dx; velocity and density in LAMMPS units. The values
// are raw binary appended to the XML (float32 by default, float64 with vtk_precision double), each
// array behind its byte count as a UInt64, in the machine's byte order.
void FixLbIbm::write_vtk()
{
  const double start = MPI_Wtime();
  const std::string base = fmt::format("{}.{}", vtk_prefix_, update->ntimestep);
  const double *origin = domain->boxlo;
  auto extent = [&](const int lo[3], const int n[3]) {    // in points: n cells need n + 1
    return fmt::format("{} {} {} {} {} {}", lo[0], lo[0] + n[0], lo[1], lo[1] + n[1], lo[2],
                       lo[2] + n[2]);
  };
  const std::uint16_t one = 1;
  const char *byte_order = *reinterpret_cast<const unsigned char *>(&one) == 1 ? "LittleEndian"
                                                                               : "BigEndian";
  const char *type = vtk_double_ ? "Float64" : "Float32";
  const std::size_t value_bytes = vtk_double_ ? sizeof(double) : sizeof(float);
  const std::size_t nodes = static_cast<std::size_t>(local_n_[0]) * local_n_[1] * local_n_[2];
  const std::uint64_t density_bytes = nodes * value_bytes, velocity_bytes = 3 * density_bytes;

  const std::string piece = fmt::format("{}.{}.vti", base, comm->me);
  FILE *fp = fopen(piece.c_str(), "wb");
  if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, piece);
  const std::string ext = extent(offset_, local_n_);
  fmt::print(fp,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
             "byte_order=\"{}\" header_type=\"UInt64\">\n<ImageData WholeExtent=\"{}\" "
             "Origin=\"{} {} {}\" Spacing=\"{} {} {}\">\n<Piece Extent=\"{}\">\n<CellData "
             "Scalars=\"density\" Vectors=\"velocity\">\n<DataArray type=\"{}\" "
             "Name=\"density\" format=\"appended\" offset=\"0\"/>\n<DataArray type=\"{}\" "
             "Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{}\"/>\n"
             "</CellData>\n</Piece>\n</ImageData>\n<AppendedData encoding=\"raw\">\n_",
             byte_order, ext, origin[0], origin[1], origin[2], dx_, dx_, dx_, ext, type, type,
             sizeof(std::uint64_t) + density_bytes);
  std::vector<double> density(nodes), velocity(3 * nodes);
  std::size_t n = 0;
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++, n++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        density[n] = rho * rho_f_;
        for (int d = 0; d < 3; d++) velocity[3 * n + d] = u[d] * velocity_scale_;
      }
  auto append = [&](const std::vector<double> &values, std::uint64_t bytes) {
    bool ok = fwrite(&bytes, sizeof(bytes), 1, fp) == 1;
    if (vtk_double_) {
      ok = ok && fwrite(values.data(), sizeof(double), values.size(), fp) == values.size();
    } else {
      const std::vector<float> narrow(values.begin(), values.end());
      ok = ok && fwrite(narrow.data(), sizeof(float), narrow.size(), fp) == narrow.size();
    }
    return ok;
  };
  const bool written = append(density, density_bytes) && append(velocity, velocity_bytes) &&
      fputs("\n</AppendedData>\n</VTKFile>\n", fp) >= 0;
  if (fclose(fp) != 0 || !written)
    error->one(FLERR, "{}: writing {} failed (disk full?)", kStyle, piece);

  // the .pvti lists every piece with its extent
  std::vector<int> all(6 * comm->nprocs), mine(6);
  for (int d = 0; d < 3; d++) {
    mine[d] = offset_[d];
    mine[3 + d] = local_n_[d];
  }
  MPI_Gather(mine.data(), 6, MPI_INT, all.data(), 6, MPI_INT, 0, world);
  if (comm->me == 0) {
    const std::string name = base + ".pvti";
    FILE *fp = fopen(name.c_str(), "w");
    if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, name);
    const int zero[3] = {0, 0, 0};
    fmt::print(fp,
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"PImageData\" version=\"1.0\" "
               "byte_order=\"{}\" header_type=\"UInt64\">\n<PImageData WholeExtent=\"{}\" "
               "GhostLevel=\"0\" Origin=\"{} {} {}\" Spacing=\"{} {} {}\">\n<PCellData "
               "Scalars=\"density\" Vectors=\"velocity\">\n<PDataArray type=\"{}\" "
               "Name=\"density\"/>\n<PDataArray type=\"{}\" Name=\"velocity\" "
               "NumberOfComponents=\"3\"/>\n</PCellData>\n",
               byte_order, extent(zero, global_n_), origin[0], origin[1], origin[2], dx_, dx_, dx_,
               type, type);
    for (int p = 0; p < comm->nprocs; p++) {
      const std::string file = fmt::format("{}.{}.vti", base, p);
      const std::size_t slash = file.find_last_of('/');
      fmt::print(fp, "<Piece Extent=\"{}\" Source=\"{}\"/>\n", extent(&all[6 * p], &all[6 * p + 3]),
                 slash == std::string::npos ? file : file.substr(slash + 1));
    }
    fmt::print(fp, "</PImageData>\n</VTKFile>\n");
    fclose(fp);
  }
  vtk_time_ += MPI_Wtime() - start;
  vtk_bytes_ += static_cast<double>(density_bytes + velocity_bytes);
  vtk_frames_++;
}
