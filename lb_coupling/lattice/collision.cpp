/* ----------------------------------------------------------------------
   WETLB - lattice-Boltzmann collision operators
------------------------------------------------------------------------- */

#include "collision.h"

namespace WETLB {
namespace LB {

  CollisionParameters CollisionParameters::make(CollisionOperator op, double tau, double magic)
  {
    CollisionParameters p;
    p.op = op;
    p.omega_plus = 1.0 / tau;
    // Lambda = (tau - 1/2)(tau_minus - 1/2)
    p.omega_minus = op == CollisionOperator::TRT ? 1.0 / (magic / (tau - 0.5) + 0.5) : p.omega_plus;
    return p;
  }

  std::string operator_name(CollisionOperator op)
  {
    switch (op) {
      case CollisionOperator::BGK:
        return "bgk";
      case CollisionOperator::TRT:
        return "trt";
      case CollisionOperator::Regularized:
        return "regularized";
    }
    return "unknown";
  }

}    // namespace LB
}    // namespace WETLB
