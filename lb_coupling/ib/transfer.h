/* -*- c++ -*- ----------------------------------------------------------
   WETLB - interpolation of the fluid velocity to a Lagrangian marker and spreading of a marker force
   to the lattice with a regularized delta kernel (Peskin 2002), in lattice units.
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_TRANSFER_H
#define WETLB_IB_TRANSFER_H

#include "delta_kernel.h"

#include <cmath>

namespace WETLB {
namespace IB {

  // Nodes sit at cell centres: node i of a dimension is at x = i + 1/2 (lattice units from the origin
  // of the field). A marker at X touches the nodes i with |X - (i + 1/2)| < w, w the kernel half-width.
  //
  // Field is any grid accessor with
  //   double value(int i, int j, int k, int d) const;      // component d of the field at node (i,j,k)
  //   void add(int i, int j, int k, int d, double v);      // add v to component d at node (i,j,k)
  // so that the same kernels run on a fix's local block (with halo) and on a test array.

  template <class Visit>
  inline void for_each_node(DeltaKernel kernel, const double x[3], Visit visit)
  {
    const double w = kernel_support(kernel);
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = static_cast<int>(std::ceil(x[d] - 0.5 - w));
      hi[d] = static_cast<int>(std::floor(x[d] - 0.5 + w));
    }
    for (int k = lo[2]; k <= hi[2]; k++) {
      const double wz = phi(kernel, x[2] - (k + 0.5));
      for (int j = lo[1]; j <= hi[1]; j++) {
        const double wyz = wz * phi(kernel, x[1] - (j + 0.5));
        for (int i = lo[0]; i <= hi[0]; i++) {
          const double weight = wyz * phi(kernel, x[0] - (i + 0.5));
          if (weight != 0.0) visit(i, j, k, weight);
        }
      }
    }
  }

  // U(X) = sum_nodes u(x) delta(x - X) dx^3 (lattice units: dx = 1)
  template <class Field>
  inline void interpolate(const Field &field, DeltaKernel kernel, const double x[3], double out[3])
  {
    out[0] = out[1] = out[2] = 0.0;
    for_each_node(kernel, x, [&](int i, int j, int k, double weight) {
      for (int d = 0; d < 3; d++) out[d] += weight * field.value(i, j, k, d);
    });
  }

  // f(x) += F delta(x - X) dV: a marker force F (times its volume dV, lattice units) spread to the nodes.
  // The total spread equals F dV exactly (partition of unity) and so does its moment about any point
  // (vanishing first moment of the kernel), and spreading is the adjoint of interpolation.
  template <class Field>
  inline void spread(Field &field, DeltaKernel kernel, const double x[3], const double force[3],
                     double volume)
  {
    for_each_node(kernel, x, [&](int i, int j, int k, double weight) {
      for (int d = 0; d < 3; d++) field.add(i, j, k, d, weight * force[d] * volume);
    });
  }

}    // namespace IB
}    // namespace WETLB

#endif
