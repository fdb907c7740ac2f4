/* -*- c++ -*- ----------------------------------------------------------
   WETLB - Lagrangian markers on the surface of a sphere for the immersed-boundary coupling.
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_IB_MARKERS_H
#define WETLB_IB_MARKERS_H

#include <array>
#include <vector>

namespace WETLB {
namespace IB {

  using Point = std::array<double, 3>;

  // Number of markers for a sphere of radius R (lattice spacing dx), markers retracted to the radius
  // R - retraction: the area of the shell divided by dx^2, so that the marker spacing is about dx
  // (Uhlmann 2005; Breugem 2012 retracts the markers by about 0.3 dx).
  int marker_count(double radius, double dx, double retraction = 0.0);

  // n points near-uniformly on the unit sphere (golden-spiral / Fibonacci lattice): equal areas
  // 4 pi / n, the same arrangement on every rank for the same n.
  std::vector<Point> unit_sphere_markers(int n);

}    // namespace IB
}    // namespace WETLB

#endif
