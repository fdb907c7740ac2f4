/* -*- c++ -*- ----------------------------------------------------------
   WETLB - kinetic-energy spectrum of a velocity field on a periodic lattice (FFTW3).
   Pure physics: no LAMMPS or MPI header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_SPECTRUM_H
#define WETLB_LB_SPECTRUM_H

#include <cstddef>
#include <vector>

namespace WETLB {
namespace LB {

  // Shell-binned kinetic-energy spectrum of a velocity field u on n[0] x n[1] x n[2] nodes filling a
  // box of lengths L[0..2], taken as periodic in every dimension (the discrete Fourier transform of
  // the box as it is).
  //
  // Fourier modes: u_hat(m) = sum_x u(x) exp(-i k(m).x), k_d = 2 pi m_d / L_d with the integer m_d in
  // -n_d/2 .. n_d/2 (the Nyquist index n_d/2 of an even n_d counted once).
  // Shells: width dk = 2 pi / L_max, L_max the largest length among the dimensions with n_d > 1
  // (the fundamental wavenumber of the longest direction); shell s holds the modes with
  // (s - 1/2) dk <= |k| < (s + 1/2) dk, so shell 0 is the mean flow alone (m = 0) and a mode of
  // wavenumber s dk lands in shell s. The last shell, S - 1 = round(k_c / dk) with the cut-off
  // k_c = pi / dx_max (dx_max = max L_d / n_d over the dimensions with n_d > 1, the Nyquist
  // wavenumber of the coarsest direction), also takes every mode beyond it, up to the corners of the
  // cube of resolved modes (|k| up to sqrt(3) k_c): its share of the energy is the grid-scale
  // pile-up indicator.
  // Normalization (Parseval): E_s = sum_{m in s} |u_hat(m)|^2 / (2 N^2), N = n[0] n[1] n[2], so
  // sum_s E_s = (1/N) sum_x |u(x)|^2 / 2 = <|u|^2> / 2, the node-averaged kinetic energy per unit
  // mass, in the squared units of u.
  // The shells of a lattice's modes (the layout described below, shared by the serial EnergySpectrum
  // and the distributed one of spectrum_mpi.h): dk, the number of shells, the shell of a mode.
  class ShellLayout {
   public:
    ShellLayout(const int n[3], const double length[3]);
    int shells() const { return shells_; }
    double dk() const { return dk_; }
    // the shell of mode m (signed integer indices), clamped to the last shell
    int shell_of(const int m[3]) const;
    // the signed Fourier index of FFT index j of n values: j for 2 j <= n, else j - n
    static int signed_index(int j, int n) { return 2 * j <= n ? j : j - n; }
    // the weight of an r2c value with x index i of n_x: 1 on the planes m_x = 0 and m_x = n_x / 2
    // (their conjugates are stored too), else 2 (the conjugate mode -m is not stored)
    static unsigned char r2c_weight(int i, int nx) { return (i == 0 || 2 * i == nx) ? 1 : 2; }

   private:
    double length_[3];
    double dk_;
    int shells_;
  };

  class EnergySpectrum {
   public:
    EnergySpectrum(const int n[3], const double length[3]);
    ~EnergySpectrum();
    EnergySpectrum(const EnergySpectrum &) = delete;
    EnergySpectrum &operator=(const EnergySpectrum &) = delete;

    // the number of shells S and the shell layout, known without any transform
    static int shell_count(const int n[3], const double length[3]);
    static double shell_width(const int n[3], const double length[3]);
    int shells() const { return shells_; }
    double dk() const { return dk_; }
    double wavenumber(int s) const { return s * dk_; }    // centre of shell s
    // the shell of mode m (signed integer indices), clamped to the last shell
    int shell_of(const int m[3]) const;
    // Fourier modes in shell s (complex modes of the full spectrum, conjugates counted apart)
    long modes(int s) const { return modes_[s]; }
    std::size_t nodes() const { return nodes_; }

    // E_s for the velocity field u: component c of node (i, j, k) at
    // u[c * nodes() + i + n[0] (j + n[1] k)] (x fastest). energy gets shells() values.
    void compute(const double *u, double *energy);
    // share of the fluctuating energy (shells 1 .. S - 1) in the last shell; 0 without fluctuation
    // or with a single shell
    static double last_shell_share(const double *energy, int shells);

   private:
    int n_[3];
    ShellLayout layout_;
    std::size_t nodes_, half_;    // real nodes, complex values of the r2c half spectrum
    int shells_;
    double dk_;
    std::vector<long> modes_;
    // per value of the half spectrum: its shell and its weight (2 for a value whose conjugate mode
    // is not stored, 1 for those on the planes m_x = 0 and m_x = n_x / 2)
    std::vector<int> shell_;
    std::vector<unsigned char> weight_;
    double *in_;    // fftw_malloc'ed: nodes_ reals
    void *out_;     // fftw_complex[half_]
    void *plan_;    // fftw_plan
  };

}    // namespace LB
}    // namespace WETLB

#endif
