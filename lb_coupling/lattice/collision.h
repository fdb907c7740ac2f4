/* -*- c++ -*- ----------------------------------------------------------
   WETLB - lattice-Boltzmann collision operators with Guo forcing, in lattice units.
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_COLLISION_H
#define WETLB_LB_COLLISION_H

#include "d3q19.h"

#include <string>

namespace WETLB {
namespace LB {

  enum class CollisionOperator {
    BGK,    // single relaxation time
    TRT,    // two relaxation times (Ginzburg); even rate sets the viscosity, odd by the magic
            // parameter Lambda = (1/w+ - 1/2)(1/w- - 1/2)
    Regularized    // BGK on the second-order Hermite projection of the non-equilibrium part (Latt &
                   // Chopard 2006): the ghost moments are discarded at every step, which keeps the
                   // scheme stable at low viscosity and high grid Reynolds number
  };

  // Ginzburg's magic parameter giving viscosity-independent walls for halfway bounce-back
  constexpr double kMagicTRT = 3.0 / 16.0;

  struct CollisionParameters {
    CollisionOperator op = CollisionOperator::TRT;
    double omega_plus = 1.0;     // 1/tau: nu = cs2 (1/omega_plus - 1/2)
    double omega_minus = 1.0;    // odd-moment rate (TRT)

    // tau > 1/2 is the relaxation time of the shear stress
    static CollisionParameters make(CollisionOperator op, double tau, double magic = kMagicTRT);
    double viscosity() const { return D3Q19::cs2 * (1.0 / omega_plus - 0.5); }
  };

  std::string operator_name(CollisionOperator op);

  // Second-order equilibrium, w_q rho (1 + 3 c.u + 9/2 (c.u)^2 - 3/2 u.u)
  inline double equilibrium(int q, double rho, const double u[3])
  {
    const double cu = D3Q19::c[q][0] * u[0] + D3Q19::c[q][1] * u[1] + D3Q19::c[q][2] * u[2];
    const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    return D3Q19::w[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * uu);
  }

  // Density and velocity of a node with Guo's half-force shift, u = (sum f c + F/2)/rho
  inline void moments(const double f[D3Q19::Q], const double force[3], double &rho, double u[3])
  {
    rho = 0.0;
    double j[3] = {0.0, 0.0, 0.0};
    for (int q = 0; q < D3Q19::Q; q++) {
      rho += f[q];
      j[0] += f[q] * D3Q19::c[q][0];
      j[1] += f[q] * D3Q19::c[q][1];
      j[2] += f[q] * D3Q19::c[q][2];
    }
    for (int d = 0; d < 3; d++) u[d] = (j[d] + 0.5 * force[d]) / rho;
  }

  // One collision in place, Guo et al. (2002) forcing:
  //   f* = f - omega (f - f_eq) + (1 - omega/2) S,  S_q = w_q [3 (c_q - u) + 9 (c_q . u) c_q] . F
  // TRT relaxes and forces the even and odd parts of f with omega_plus and omega_minus; the
  // regularized operator replaces f - f_eq by its Hermite projection up to second order,
  // w_q [c_q . (j - rho u)/cs^2 + Q_q : Pi_neq/(2 cs^4)].
  // All three conserve mass, change the momentum by exactly F, and share the moments up to second
  // order (hence the Navier-Stokes limit) with BGK.
  template <CollisionOperator OP>
  inline void collide(double f[D3Q19::Q], const double force[3], const CollisionParameters &p,
                      double &rho, double u[3])
  {
    constexpr int Q = D3Q19::Q;
    moments(f, force, rho, u);
    double feq[Q], source[Q];
    const double uf = u[0] * force[0] + u[1] * force[1] + u[2] * force[2];
    for (int q = 0; q < Q; q++) {
      feq[q] = equilibrium(q, rho, u);
      const double cu = D3Q19::c[q][0] * u[0] + D3Q19::c[q][1] * u[1] + D3Q19::c[q][2] * u[2];
      const double cf =
          D3Q19::c[q][0] * force[0] + D3Q19::c[q][1] * force[1] + D3Q19::c[q][2] * force[2];
      source[q] = D3Q19::w[q] * (3.0 * (cf - uf) + 9.0 * cu * cf);
    }
    if constexpr (OP == CollisionOperator::BGK) {
      const double w = p.omega_plus, sw = 1.0 - 0.5 * w;
      for (int q = 0; q < Q; q++) f[q] += -w * (f[q] - feq[q]) + sw * source[q];
    } else if constexpr (OP == CollisionOperator::TRT) {
      const double wp = p.omega_plus, wm = p.omega_minus;
      const double sp = 1.0 - 0.5 * wp, sm = 1.0 - 0.5 * wm;
      double out[Q];
      out[0] = f[0] - wp * (f[0] - feq[0]) + sp * source[0];
      for (int q = 1; q < Q; q += 2) {
        const int r = q + 1;    // opposite of q
        const double fp = 0.5 * (f[q] + f[r]), fm = 0.5 * (f[q] - f[r]);
        const double ep = 0.5 * (feq[q] + feq[r]), em = 0.5 * (feq[q] - feq[r]);
        const double spp = 0.5 * (source[q] + source[r]), smm = 0.5 * (source[q] - source[r]);
        const double dp = -wp * (fp - ep) + sp * spp, dm = -wm * (fm - em) + sm * smm;
        out[q] = f[q] + dp + dm;
        out[r] = f[r] + dp - dm;
      }
      for (int q = 0; q < Q; q++) f[q] = out[q];
    } else {
      // Pi_neq = sum_q (f - f_eq) c c (symmetric: xx yy zz xy xz yz)
      double pi[6] = {0, 0, 0, 0, 0, 0};
      for (int q = 0; q < Q; q++) {
        const double g = f[q] - feq[q];
        const int *c = D3Q19::c[q];
        pi[0] += g * c[0] * c[0];
        pi[1] += g * c[1] * c[1];
        pi[2] += g * c[2] * c[2];
        pi[3] += g * c[0] * c[1];
        pi[4] += g * c[0] * c[2];
        pi[5] += g * c[1] * c[2];
      }
      const double w = p.omega_plus, sw = 1.0 - 0.5 * w;
      const double trace = pi[0] + pi[1] + pi[2];
      for (int q = 0; q < Q; q++) {
        const int *c = D3Q19::c[q];
        // Q_q : Pi = (c c - cs2 I) : Pi, and w_q / (2 cs^4) = 4.5 w_q
        const double qpi = c[0] * c[0] * pi[0] + c[1] * c[1] * pi[1] + c[2] * c[2] * pi[2] +
            2.0 * (c[0] * c[1] * pi[3] + c[0] * c[2] * pi[4] + c[1] * c[2] * pi[5]) -
            D3Q19::cs2 * trace;
        // first-order part of f - f_eq: 3 w_q c_q . (j - rho u) = -3/2 w_q c_q . F, kept so that the
        // momentum changes by exactly F
        const double cf = c[0] * force[0] + c[1] * force[1] + c[2] * force[2];
        f[q] = feq[q] + (1.0 - w) * D3Q19::w[q] * (4.5 * qpi - 1.5 * cf) + sw * source[q];
      }
    }
  }

  // collide<OP> with the operator chosen at run time (one node; reference and tests)
  inline void collide(CollisionOperator op, double f[D3Q19::Q], const double force[3],
                      const CollisionParameters &p, double &rho, double u[3])
  {
    switch (op) {
      case CollisionOperator::BGK:
        collide<CollisionOperator::BGK>(f, force, p, rho, u);
        break;
      case CollisionOperator::TRT:
        collide<CollisionOperator::TRT>(f, force, p, rho, u);
        break;
      case CollisionOperator::Regularized:
        collide<CollisionOperator::Regularized>(f, force, p, rho, u);
        break;
    }
  }

}    // namespace LB
}    // namespace WETLB

#endif
