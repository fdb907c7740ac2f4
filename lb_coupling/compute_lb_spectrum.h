/* -*- c++ -*- ----------------------------------------------------------
   WETLB - compute lb/spectrum: kinetic-energy spectrum of the fluid of fix lb/ibm
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(lb/spectrum,ComputeLbSpectrum);
// clang-format on
#else

#ifndef LMP_COMPUTE_LB_SPECTRUM_H
#define LMP_COMPUTE_LB_SPECTRUM_H

#include "compute.h"

#include <memory>
#include <string>
#include <vector>

namespace WETLB {
namespace LB {
  class DistributedSpectrum;
}
}    // namespace WETLB

namespace LAMMPS_NS {

// Shell-binned kinetic-energy spectrum E(k) of the velocity field of a fix lb/ibm (global array, one
// row per wavenumber shell: k, E, E / dk, modes) and the share of the fluctuating energy in the last
// shell (global scalar, the grid-scale pile-up indicator; a warning when it exceeds a threshold).
// The transform runs where the fluid is, on FFTW's MPI interface (WETLB::LB::DistributedSpectrum):
// each rank sends its block's z planes to the ranks whose slabs hold them.
class ComputeLbSpectrum : public Compute {
 public:
  static constexpr int kColumns = 4;

  ComputeLbSpectrum(class LAMMPS *, int, char **);
  ~ComputeLbSpectrum() override;
  void init() override;
  void setup() override;
  double compute_scalar() override;
  void compute_array() override;
  double memory_usage() override;

 private:
  std::string fix_id_;
  class FixLbIbm *fix_;
  int n_[3];            // lattice nodes per dimension
  double length_[3];    // box lengths
  double dk_;           // shell width
  double threshold_;    // pile-up share above which to warn (> 1: never)
  double max_nodes_;    // lattice nodes above which the compute refuses to run (default: none)
  bool above_;          // the share exceeded the threshold at the last evaluation
  bool prepared_;       // lattice checked and plan made since the last init()
  bigint evaluated_;    // step of the last evaluation, -1 for none
  std::unique_ptr<WETLB::LB::DistributedSpectrum> spectrum_;
  std::vector<double> energy_, field_;    // the shells; this rank's block of node velocities

  void prepare();
  void evaluate();
  void fill_field();
};

}    // namespace LAMMPS_NS

#endif
#endif
