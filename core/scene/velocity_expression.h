// \brief A velocity field u(x, y, z, t) written as muparser expressions, one per axis (the scene's
// "velocity" block, docs/scene-format.md#velocity): checked when the scene is parsed, evaluated by
// the prescribed-velocity stage and for the initial velocity. muparser stays inside the .cpp.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/scene/scene.h"

namespace bubblesim {

// An expression muparser rejects (syntax, unknown variable, an assignment, several values).
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(int axis, const std::string& what) : std::runtime_error(what), axis_(axis) {}
  int axis() const { return axis_; }  // which component's expression

 private:
  int axis_;
};

// Evaluates the `dimension` expressions of a VelocityFieldSpec. Variables: x, y, t, and z in 3D
// only (world units, seconds); constants pi, _pi and _e; muparser's functions (sin, cos, exp,
// sqrt, abs, min, max, ...) and operators (^, ?:, comparisons). Evaluation writes the parser's
// variables, so an evaluator serves one thread: copy it per thread (a copy parses anew).
class VelocityEvaluator {
 public:
  // Throws ExpressionError naming the component whose expression is bad.
  VelocityEvaluator(int dimension, const std::array<std::string, 3>& expressions);
  VelocityEvaluator(const VelocityEvaluator& other);
  VelocityEvaluator& operator=(const VelocityEvaluator& other);
  VelocityEvaluator(VelocityEvaluator&&) noexcept;
  VelocityEvaluator& operator=(VelocityEvaluator&&) noexcept;
  ~VelocityEvaluator();

  int dimension() const { return dimension_; }
  const std::string& expression(int axis) const { return expressions_[axis]; }
  // Whether some component uses t (a steady field is evaluated once).
  bool dependsOnTime() const { return time_dependent_; }

  // Component `axis` of u at the world point x (x[2] is ignored in 2D) and time t.
  double component(int axis, const Point& x, double t);

 private:
  struct Parsers;
  int dimension_;
  std::array<std::string, 3> expressions_;
  bool time_dependent_ = false;
  std::unique_ptr<Parsers> parsers_;
};

// The scene check: every expression parses and gives a finite value at `at` (the domain centre)
// at t = 0. Throws SceneError at the pointer of the component that fails, with muparser's message.
void checkVelocityField(const VelocityFieldSpec& field, int dimension, const Point& at);

}  // namespace bubblesim
