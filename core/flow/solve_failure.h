// \brief Why a linear solve (the pressure's MGPCG, the viscosity's CG) stopped short of its
// tolerance, as the stage's error message says it: a residual that is no number is a numerical
// blow-up, not a matter of more iterations.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace bubblesim {

inline std::string solveFailure(int iterations, int max_iterations, double residual,
                                double tolerance) {
  std::ostringstream why;
  if (!std::isfinite(residual)) {
    why << "its residual became " << (std::isnan(residual) ? "NaN" : "infinite") << " after "
        << iterations << " iterations: the numbers blew up (check the scene's magnitudes: "
        << "densities, viscosities, gravity, the time step), more iterations would not help";
    return why.str();
  }
  why << iterations << " of at most " << max_iterations << " iterations, relative residual "
      << residual << " > /method/pressure/tolerance " << tolerance;
  if (iterations < max_iterations)  // stopped before its iterations ran out
    why << ": the solver stopped early, stalled at round-off or broken down (more iterations "
           "would not help): loosen /method/pressure/tolerance, or look for extreme values in "
           "the state";
  else
    why << "; raise /method/pressure/max_iterations, or loosen /method/pressure/tolerance";
  return why.str();
}

}  // namespace bubblesim
