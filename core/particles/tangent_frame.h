// \brief The local frame R = [e_1.., n] at a surface point (MLSLS appendix A.1): orthonormal
// tangents completed by the unit normal n as the last column. In 2D e_1 is n turned a quarter
// left; in 3D e_1 is built from the axis least aligned with n, so the frame is a smooth function
// of n away from the switches between axes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "core/grid/grid.h"

namespace bubblesim {

template <int D>
Eigen::Matrix<double, D, D> frameFromNormal(const Vec<D>& n) {
  Eigen::Matrix<double, D, D> r;
  if constexpr (D == 2) {
    r.col(0) = Vec<2>(-n[1], n[0]);
    r.col(1) = n;
  } else {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(n[a]) < std::abs(n[axis])) axis = a;
    Vec<3> e = Vec<3>::Zero();
    e[axis] = 1.0;
    const Vec<3> e1 = n.cross(e).normalized();
    r.col(0) = e1;
    r.col(1) = n.cross(e1);
    r.col(2) = n;
  }
  return r;
}

}  // namespace bubblesim
