/* ----------------------------------------------------------------------
   WETLB - kinetic-energy spectrum of a velocity field on a periodic lattice (FFTW3)
------------------------------------------------------------------------- */

#include "spectrum.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fftw3.h>
#include <new>
#include <stdexcept>

namespace WETLB {
namespace LB {

  namespace {
    constexpr double kTwoPi = 6.283185307179586476925286766559;

    // dk = 2 pi / L_max and the cut-off pi / dx_max over the dimensions with more than one node
    void shell_layout(const int n[3], const double length[3], double &dk, int &shells)
    {
      double lmax = 0.0, dxmax = 0.0;
      for (int d = 0; d < 3; d++) {
        if (n[d] < 1 || !(length[d] > 0.0))
          throw std::invalid_argument("EnergySpectrum: every n must be >= 1 and every length > 0");
        if (n[d] > 1) {
          lmax = std::max(lmax, length[d]);
          dxmax = std::max(dxmax, length[d] / n[d]);
        }
      }
      if (lmax == 0.0) {    // a single node: the mean flow alone
        dk = kTwoPi / std::max({length[0], length[1], length[2]});
        shells = 1;
        return;
      }
      dk = kTwoPi / lmax;
      shells = static_cast<int>(std::floor(0.5 * kTwoPi / dxmax / dk + 0.5)) + 1;
    }
  }    // namespace

  ShellLayout::ShellLayout(const int n[3], const double length[3])
  {
    shell_layout(n, length, dk_, shells_);
    for (int d = 0; d < 3; d++) length_[d] = length[d];
  }

  int ShellLayout::shell_of(const int m[3]) const
  {
    double kk = 0.0;
    for (int d = 0; d < 3; d++) {
      const double k = kTwoPi * m[d] / length_[d];
      kk += k * k;
    }
    const int s = static_cast<int>(std::floor(std::sqrt(kk) / dk_ + 0.5));
    return std::min(s, shells_ - 1);
  }

  int EnergySpectrum::shell_count(const int n[3], const double length[3])
  {
    double dk;
    int shells;
    shell_layout(n, length, dk, shells);
    return shells;
  }

  double EnergySpectrum::shell_width(const int n[3], const double length[3])
  {
    double dk;
    int shells;
    shell_layout(n, length, dk, shells);
    return dk;
  }

  EnergySpectrum::EnergySpectrum(const int n[3], const double length[3]) :
      layout_(n, length), shells_(layout_.shells()), dk_(layout_.dk()), in_(nullptr),
      out_(nullptr), plan_(nullptr)
  {
    for (int d = 0; d < 3; d++) n_[d] = n[d];
    nodes_ = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    const int hx = n[0] / 2 + 1;    // r2c keeps m_x = 0 .. n_x / 2 of the last (fastest) index
    half_ = static_cast<std::size_t>(hx) * n[1] * n[2];

    modes_.assign(shells_, 0);
    shell_.resize(half_);
    weight_.resize(half_);
    for (int k = 0; k < n[2]; k++)
      for (int j = 0; j < n[1]; j++)
        for (int i = 0; i < hx; i++) {
          const int m[3] = {i, ShellLayout::signed_index(j, n[1]),
                            ShellLayout::signed_index(k, n[2])};
          const std::size_t h =
              static_cast<std::size_t>(i) + hx * (j + static_cast<std::size_t>(n[1]) * k);
          shell_[h] = layout_.shell_of(m);
          weight_[h] = ShellLayout::r2c_weight(i, n[0]);
          modes_[shell_[h]] += weight_[h];
        }

    in_ = fftw_alloc_real(nodes_);
    out_ = fftw_alloc_complex(half_);
    if (!in_ || !out_) {
      fftw_free(in_);
      fftw_free(out_);
      throw std::bad_alloc();
    }
    // FFTW's row-major order: the slowest index first, so (n_z, n_y, n_x) for x-fastest data;
    // FFTW_ESTIMATE: no trial transforms (the plan is made on the first rank only, at init)
    plan_ = fftw_plan_dft_r2c_3d(n[2], n[1], n[0], in_, static_cast<fftw_complex *>(out_),
                                 FFTW_ESTIMATE);
    if (!plan_) {
      fftw_free(in_);
      fftw_free(out_);
      throw std::runtime_error("EnergySpectrum: FFTW could not make a plan");
    }
  }

  EnergySpectrum::~EnergySpectrum()
  {
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
    fftw_free(in_);
    fftw_free(out_);
  }

  int EnergySpectrum::shell_of(const int m[3]) const
  {
    return layout_.shell_of(m);
  }

  void EnergySpectrum::compute(const double *u, double *energy)
  {
    std::fill(energy, energy + shells_, 0.0);
    const fftw_complex *out = static_cast<const fftw_complex *>(out_);
    for (int c = 0; c < 3; c++) {
      std::memcpy(in_, u + c * nodes_, nodes_ * sizeof(double));
      fftw_execute(static_cast<fftw_plan>(plan_));
      for (std::size_t h = 0; h < half_; h++)
        energy[shell_[h]] += weight_[h] * (out[h][0] * out[h][0] + out[h][1] * out[h][1]);
    }
    // Parseval: sum_x |u|^2 = (1/N) sum_m |u_hat|^2, and E = <|u|^2> / 2 = sum_x |u|^2 / (2 N)
    const double norm = 0.5 / (static_cast<double>(nodes_) * static_cast<double>(nodes_));
    for (int s = 0; s < shells_; s++) energy[s] *= norm;
  }

  double EnergySpectrum::last_shell_share(const double *energy, int shells)
  {
    if (shells < 2) return 0.0;
    double fluctuating = 0.0;
    for (int s = 1; s < shells; s++) fluctuating += energy[s];
    return fluctuating > 0.0 ? energy[shells - 1] / fluctuating : 0.0;
  }

}    // namespace LB
}    // namespace WETLB
