#pragma once
// Hold constraint of a fixed DD ambiguity (fix-and-hold, rtk_fixing.cpp):
//     r = (N_i - N_ref - z) / sigma,   parameters N_i, N_ref (SD ambiguities, cycles).
#include <ceres/sized_cost_function.h>

namespace canyon::estimator {

class AmbiguityHold : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  AmbiguityHold(double z, double sigma) : z_(z), w_(1.0 / sigma) {}
  void shift(double dz) { z_ += dz; }
  bool Evaluate(double const* const* x, double* r, double** j) const override {
    r[0] = w_ * (x[0][0] - x[1][0] - z_);
    if (j) {
      if (j[0]) j[0][0] = w_;
      if (j[1]) j[1][0] = -w_;
    }
    return true;
  }

 private:
  double z_, w_;
};

}  // namespace canyon::estimator
