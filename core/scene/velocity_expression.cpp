#include "core/scene/velocity_expression.h"

#include <muParser.h>

#include <cmath>
#include <sstream>

#include "core/grid/math_constants.h"
#include "core/scene/scene_error.h"

namespace bubblesim {
namespace {

constexpr double kE = 2.71828182845904523536;

const char* const kVariablesHint[4] = {"", "", "variables x, y, t", "variables x, y, z, t"};

// muparser's "=" assigns to a variable: a field that rewrites x would be nonsense.
bool hasAssignment(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    const char before = i > 0 ? text[i - 1] : ' ';
    const char after = i + 1 < text.size() ? text[i + 1] : ' ';
    if (after == '=') {
      ++i;  // "=="
      continue;
    }
    if (before != '<' && before != '>' && before != '!') return true;
  }
  return false;
}

}  // namespace

struct VelocityEvaluator::Parsers {
  double x = 0, y = 0, z = 0, t = 0;  // the parsers read these by address
  std::array<mu::Parser, 3> parser;
};

VelocityEvaluator::VelocityEvaluator(int dimension, const std::array<std::string, 3>& expressions)
    : dimension_(dimension), expressions_(expressions), parsers_(std::make_unique<Parsers>()) {
  for (int a = 0; a < dimension_; ++a) {
    const std::string& text = expressions_[a];
    if (hasAssignment(text))
      throw ExpressionError(a,
                            "\"" + text + "\": assignments (=) are not allowed; use == to compare");
    mu::Parser& p = parsers_->parser[a];
    try {
      p.DefineVar("x", &parsers_->x);
      p.DefineVar("y", &parsers_->y);
      if (dimension_ == 3) p.DefineVar("z", &parsers_->z);
      p.DefineVar("t", &parsers_->t);
      // muparser's own _pi and _e carry 12 digits (2.3.3): redefined to double precision.
      p.DefineConst("pi", kPi);
      p.DefineConst("_pi", kPi);
      p.DefineConst("_e", kE);
      p.SetExpr(text);
      p.Eval();  // muparser parses on the first evaluation: syntax errors surface here
      if (p.GetNumResults() != 1)
        throw ExpressionError(a, "\"" + text + "\": gives " + std::to_string(p.GetNumResults()) +
                                     " values separated by commas; write one expression");
      const mu::varmap_type used = p.GetUsedVar();
      time_dependent_ = time_dependent_ || used.count("t") > 0;
    } catch (const mu::Parser::exception_type& e) {
      throw ExpressionError(a, "\"" + text + "\": " + e.GetMsg() + " (" +
                                   kVariablesHint[dimension_] + "; constants pi, _pi, _e)");
    }
  }
}

VelocityEvaluator::VelocityEvaluator(const VelocityEvaluator& other)
    : VelocityEvaluator(other.dimension_, other.expressions_) {}

VelocityEvaluator& VelocityEvaluator::operator=(const VelocityEvaluator& other) {
  if (this != &other) *this = VelocityEvaluator(other);
  return *this;
}

VelocityEvaluator::VelocityEvaluator(VelocityEvaluator&&) noexcept = default;
VelocityEvaluator& VelocityEvaluator::operator=(VelocityEvaluator&&) noexcept = default;
VelocityEvaluator::~VelocityEvaluator() = default;

double VelocityEvaluator::component(int axis, const Point& x, double t) {
  parsers_->x = x[0];
  parsers_->y = x[1];
  parsers_->z = x[2];
  parsers_->t = t;
  return parsers_->parser[axis].Eval();
}

void checkVelocityField(const VelocityFieldSpec& field, int dimension, const Point& at) {
  try {
    VelocityEvaluator u(dimension, field.expressions);
    for (int a = 0; a < dimension; ++a) {
      const double value = u.component(a, at, 0.0);
      if (std::isfinite(value)) continue;
      std::ostringstream msg;
      msg << "\"" << field.expressions[a] << "\" is " << value << " at the domain centre (";
      for (int b = 0; b < dimension; ++b) msg << (b ? ", " : "") << at[b];
      msg << ") at t = 0; the velocity must be finite";
      throw SceneError(field.pointers[a], msg.str());
    }
  } catch (const ExpressionError& e) {
    throw SceneError(field.pointers[e.axis()], e.what());
  }
}

}  // namespace bubblesim
