/* -*- c++ -*- ----------------------------------------------------------
   WETLB - lattice-Boltzmann fluid for LAMMPS
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lb/ibm,FixLbIbm);
// clang-format on
#else

#ifndef LMP_FIX_LB_IBM_H
#define LMP_FIX_LB_IBM_H

#include "fix.h"
#include "fluid_grid.h"
#include "halo_exchange.h"
#include "ib_coupling.h"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

// D3Q19 lattice-Boltzmann fluid on LAMMPS's domain decomposition: each rank owns the nodes whose
// centres lie in its subdomain, with one halo layer exchanged by MPI. Periodic where the box is
// periodic, halfway bounce-back walls (optionally moving) on the other faces, a uniform body force.
// The finite-size spheres of the group are coupled by a resolved immersed boundary
// (WETLB::IB::Coupler): each gets its hydrodynamic force and torque, held between lattice steps.
class FixLbIbm : public Fix {
 public:
  FixLbIbm(class LAMMPS *, int, char **);
  ~FixLbIbm() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_run() override;
  double compute_vector(int) override;
  void write_restart_file(const char *) override;
  // per-atom state of the coupling (see state_), which migrates and is restarted with its atom
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  // owners to ghosts: the spheres' coupling inputs; ghosts to owners: their exact partial sums
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

  // The velocity field, for compute lb/spectrum. The lattice exists from the first init() on
  // (lattice_built); its nodes, global_n per dimension, are spread over the ranks in blocks of
  // block_n nodes starting at global node block_offset. node_velocity: interior node (i, j, k) of
  // this rank's block (0 <= i < block_n[0], ...) after the last lattice step, in velocity units.
  bool lattice_built() const { return grid_ != nullptr; }
  const int *lattice_n() const { return grid_built_n_; }
  const int *block_offset() const { return offset_; }
  const int *block_n() const { return local_n_; }
  double lattice_spacing() const { return dx_; }
  void node_velocity(int i, int j, int k, double u[3]) const
  {
    double rho;
    node_state(i, j, k, rho, u);
    for (int d = 0; d < 3; d++) u[d] *= velocity_scale_;
  }

 private:
  double rho_f_, mu_, dx_;
  int nevery_;
  WETLB::LB::CollisionOperator op_;
  double magic_;
  double body_force_[3];             // force per volume (LAMMPS units)
  double wall_velocity_[3][2][3];    // [dim][lo/hi][component] (LAMMPS velocity units)
  double umax_;                      // expected largest velocity, for the Mach number report
  int check_every_;                  // lattice steps between NaN / Mach checks
  int vtk_every_;
  bool vtk_double_ = false;                    // vtk_precision: float64 values instead of float32
  double vtk_time_ = 0.0, vtk_bytes_ = 0.0;    // this run's VTK writing (post_run reports it)
  bigint vtk_frames_ = 0;
  std::string vtk_prefix_, read_fluid_;
  double shear_wave_;    // initial u_y = U sin(2 pi (x - xlo) / Lx), 0 for a fluid at rest

  // lattice
  int global_n_[3], offset_[3], local_n_[3], grid_built_n_[3];
  double dt_lb_, tau_, velocity_scale_, force_scale_;
  WETLB::LB::CollisionParameters params_;
  double force_lb_[3], wall_lb_[3][2][3];
  std::unique_ptr<WETLB::LB::FluidBlock> grid_;
  bool single_precision_;
  bool streaming_aa_;    // one grid streamed in place (FluidGridAA, default) instead of two (A/B)
  WETLB::LB::HaloBuffers halo_buffers_;    // of the population halo exchange
  bigint lattice_steps_;
  double mass0_;
  bigint diagnostics_step_;
  double diagnostics_[7];

  void build_lattice();
  void exchange_halos();
  WETLB::LB::BlockNeighbours block_neighbours() const;
  bool lattice_step();
  void check_state();
  void coupling_map_note();    // the stability map's verdict on the group's spheres
  // retraction calibrated at this run's tau, and its warnings (diameters in dx)
  void calibrate_retraction();
  void calibration_warnings(double d_min, double d_max);
  std::string retraction_note(double r_min, double r_max) const;
  std::string taylor_green_map_note(std::string &msg) const;    // and on the fluid
  std::string time_step_advice() const;    // the time steps that fit tau and umax's Mach number
  void compute_diagnostics();
  void write_vtk();
  void read_fluid_state();
  std::string fluid_file(const char *restart) const;    // the companion of restart file FILE
  double write_time_ = 0.0;                             // seconds of the last write_restart_file
  double local_mass() const;
  void node_state(int i, int j, int k, double &rho, double u[3]) const;

  // immersed-boundary coupling of the group's spheres
  WETLB::IB::CouplingOptions ib_options_;
  bool buoyancy_;
  bool retraction_calibrated_ = false;    // retraction calibrated (ib/retraction.h)
  bool retraction_given_ = false;         // the retraction keyword given (else the default)
  // why the default is 0.3 dx where it is (the set-up report)
  std::string retraction_default_reason_ =
      "no calibration measured for operator bgk, kernel peskin4 or passes other than 2";
  double reynolds_ = -1.0;    // reynolds keyword: every sphere's Re for the blend (< 0: umax's)
  double calibrated_tau_ = 0.0;    // the tau it was calibrated at
  std::unique_ptr<WETLB::IB::Coupler> coupler_;
  // the spheres of the group that this rank holds, owned or ghost, one entry per atom ID in order
  // of ID (the coupler makes its own periodic images), and the local index of each entry's atom
  std::vector<WETLB::IB::Sphere> spheres_;
  std::vector<int> sphere_atom_;
  // Per atom (LbIbmDetail::AtomState): the inner-fluid integrals of the last lattice step, the
  // accelerations of the virtual-mass scheme, the loads held until the next lattice step, the
  // impulses' velocity changes read from a restart file and not yet seen by a lattice step.
  // Migrates with its atom (exchange) and is saved in LAMMPS's restart files; zero for a new atom.
  double **state_ = nullptr;
  // per atom, owned and ghost: what its owner forwards (LbIbmDetail::GhostValue), and the exact
  // partial sums of the coupling (ExactSum limbs as ubuf) its ghosts reverse to it
  double **ghost_ = nullptr;
  double **limbs_ = nullptr;
  int nmax_ = 0;
  double virtual_mass_;    // C_v of Schwarz, Kempe & Froehlich (2015); < 0: by density ratio
  double ratio_min_ = 0.0, ratio_max_ = 0.0;    // density ratios of the group at the set-up
  double impulse_min_ = -1.0;                // keyword impulse_min (velocity units), < 0: from umax
  WETLB::LB::HaloBuffers window_buffers_;    // of the velocity window exchange
  std::vector<class Fix *> gravity_;
  double coupling_time_;    // seconds spent in the coupling, for the benchmark
  double lattice_time_;     // seconds spent in lattice steps (coupling included)
  double pass_time_;        // of which in Coupler::iterate (the direct-forcing passes)
  int hydro_nmax_;
  double **hydro_;    // per-atom output: hydrodynamic force and torque of the last lattice step
  // per atom: the force the fluid gave it in this step beyond its weight and the buoyancy (the
  // hydrodynamic load through the virtual-mass scheme), for the collision styles' rebound window
  // (extract "fluid_force")
  double **fluid_force_;
  bigint coupling_steps_;
  bigint marker_passes_;    // markers times passes of this rank's iterate calls

  std::map<tagint, std::array<double, 6>> *collision_jumps() const;
  // the communication cutoff this fix set (0: none) and the user's it replaced, see
  // set_ghost_cutoff()
  double ghost_cutoff_ = 0.0, user_cutoff_ = 0.0;
  double coupling_reach() const;    // how far from a block a sphere acts on its nodes
  double sort_binsize_ = 0.0;       // the atom sort's bin size this fix set (0: none)
  void set_ghost_cutoff();
  void release_ghost_cutoff();    // the cutoff and sort bin size back, if still this fix's
  void make_coupler();
  void gather_spheres();
  void forward_spheres(const std::map<tagint, std::array<double, 6>> *jumps);
  void couple();
  void exchange_window();
  void apply_loads();
  void gravity_on(int mask, double mass, double displaced, double weight[3],
                  double buoyancy[3]) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
