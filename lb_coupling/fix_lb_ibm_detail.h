/* -*- c++ -*- ----------------------------------------------------------
   WETLB - fix lb/ibm: the constants its source files share (fix_lb_ibm*.cpp only)
------------------------------------------------------------------------- */

#ifndef LMP_FIX_LB_IBM_DETAIL_H
#define LMP_FIX_LB_IBM_DETAIL_H

#include "fluid_grid.h"

namespace LAMMPS_NS {
namespace LbIbmDetail {

  using WETLB::LB::CollisionOperator;
  using WETLB::LB::CollisionParameters;
  using WETLB::LB::D3Q19;
  using WETLB::LB::FluidGrid;

  inline constexpr const char *kStyle = "Fix lb/ibm";
  // ID of the internal fix of pair_style wet/stereo and fix wall/wet/stereo that holds the velocity
  // changes of their impulses (FixWetStereoCollide::kId)
  inline constexpr const char *kCollisionFix = "WET_STEREO_COLLIDE";

  // a box length within this relative tolerance of a whole number of dx is accepted
  inline constexpr double kWholeTolerance = 1e-9;
  // the lattice Mach number |u| / c_s above which the run stops (compressibility errors ~ Ma^2)
  inline constexpr double kMachLimit = 0.3;
  inline constexpr double kPi = 3.14159265358979323846;
  // relaxation times this close to 1/2 are stable only for smooth, slow flows
  inline constexpr double kRiskyTau = 0.51;
  inline constexpr const char *kFaces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  // spheres below this diameter (in dx) are an error: the markers of a retracted surface would sit
  // within one kernel width of the centre; below the warning diameter the drag error exceeds ~5 %
  inline constexpr double kMinDiameter = 4.0;
  inline constexpr double kWarnDiameter = 8.0;
  // the smallest radius of the markers' shell (dx): R - r_d for d = 4 dx and r_d = 0.5
  inline constexpr double kMinShellRadius = 1.5;
  // FixLbIbm::state_, per atom
  enum AtomState {
    S_INNER = 0,           // inner-fluid integrals of the last lattice step (kInnerValues)
    S_HAS_INNER = 7,       // 1: S_INNER holds them (0: no lattice step has seen the sphere)
    S_ACCELERATION = 8,    // linear and angular acceleration, virtual-mass scheme (6)
    S_LOADS = 14,          // hydrodynamic force, torque, and what the integrator receives (12)
    S_HAS_LOADS = 26,      // 1: S_LOADS holds a lattice step's loads
    S_JUMP = 27,           // impulses' velocity and spin changes from a restart file (6)
    kAtomState = 33
  };
  // FixLbIbm::ghost_, per atom: its owner's values, forwarded to the ghosts at each lattice step
  enum GhostValue {
    G_X = 0,        // centre in the box (wrapped as Domain::pbc does), lattice units (3)
    G_V = 3,        // velocity per lattice step (3)
    G_OMEGA = 6,    // angular velocity times dt_lb (3)
    G_JUMP = 9,     // the impulses' changes since the last lattice step, lattice units (6)
    kGhostValues = 15
  };

  // The virtual-mass coefficient C_v of a sphere of density ratio r = rho_p / rho_f when the input
  // sets none. Measured (bench/stability_map.py, doc/stability.md): the explicit coupling is stable
  // when r + C_v exceeds about 2.3 at d = 12 dx, 2.8 at 8, 3.3 at 6 and 4.3 at 4. C_v = 2 (Schwarz,
  // Kempe & Froehlich 2015 use 1-2) keeps r >= 1 stable from d = 6-8 dx; lighter spheres get
  // C_v = 2 + 2 (1 - r), so that r + C_v = 4 - r >= 3.5 for r <= 1/2. The coefficient only lags the
  // fluid's added mass by a lattice step: steady motion and constant accelerations stay exact.
  // with TRT at tau - 1/2 up to this value the stability map measured unstable spheres below
  // WETLB::LB::coupling_threshold (doc/stability.md)
  inline constexpr double kCouplingUnstableTau = 0.01;
  inline constexpr double kVirtualMass = 2.0;
  inline constexpr double kVirtualMassLight = 2.0;    // per unit of 1 - r below r = 1
  // a neutrally buoyant sphere's ratio, from LAMMPS's mass and this fix's volume, can miss 1 by an ulp
  inline constexpr double kRatioRoundoff = 1e-12;
  inline double default_virtual_mass(double density_ratio)
  {
    return density_ratio >= 1.0 - kRatioRoundoff
        ? kVirtualMass
        : kVirtualMass + kVirtualMassLight * (1.0 - density_ratio);
  }

}    // namespace LbIbmDetail
}    // namespace LAMMPS_NS

#endif
