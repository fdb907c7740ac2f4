/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the D3Q19 lattice. Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_D3Q19_H
#define WETLB_LB_D3Q19_H

namespace WETLB {
namespace LB {

  // D3Q19 velocity set in lattice units: rest, 6 faces, 12 edges; opposite directions are adjacent
  // (q and q + 1 for q odd), so that opposite[q] is a table lookup.
  struct D3Q19 {
    static constexpr int Q = 19;
    static constexpr double cs2 = 1.0 / 3.0;    // lattice speed of sound squared

    static constexpr int c[Q][3] = {
        {0, 0, 0},                                                                // 0 rest
        {1, 0, 0}, {-1, 0, 0},  {0, 1, 0},  {0, -1, 0}, {0, 0, 1}, {0, 0, -1},    // 1-6 faces
        {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0},                           // 7-10 xy edges
        {1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1},                           // 11-14 xz edges
        {0, 1, 1}, {0, -1, -1}, {0, 1, -1}, {0, -1, 1}};                          // 15-18 yz edges

    static constexpr double w[Q] = {
        1.0 / 3.0,                                                                 // rest
        1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0,    // faces
        1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0,    // edges
        1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0};

    static constexpr int opposite[Q] = {0, 2,  1,  4,  3,  6,  5,  8,  7, 10,
                                        9, 12, 11, 14, 13, 16, 15, 18, 17};
  };

}    // namespace LB
}    // namespace WETLB

#endif
