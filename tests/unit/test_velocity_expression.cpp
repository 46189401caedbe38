#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "core/scene/scene_error.h"
#include "core/scene/scene_parser.h"
#include "core/scene/velocity_expression.h"
#include "tests/unit/scene_fixtures.h"

namespace bubblesim {
namespace {

const double kPi = 3.14159265358979323846;

std::array<std::string, 3> exprs(std::string x, std::string y, std::string z = "0") {
  return {std::move(x), std::move(y), std::move(z)};
}

// The axis and message of the ExpressionError `make` throws.
template <typename F>
std::pair<int, std::string> expressionError(F make) {
  try {
    make();
  } catch (const ExpressionError& e) {
    return {e.axis(), e.what()};
  }
  ADD_FAILURE() << "expected an ExpressionError";
  return {-1, ""};
}

// The pointer of the SceneError parsing `doc` throws.
std::string sceneErrorWhere(const nlohmann::json& doc, std::string* what = nullptr) {
  try {
    parseScene(doc, "t");
  } catch (const SceneError& e) {
    if (what) *what = e.what();
    return e.where();
  }
  ADD_FAILURE() << "expected a SceneError for " << doc.dump();
  return "";
}

nlohmann::json withVelocity(const nlohmann::json& block) {
  nlohmann::json doc = testing::bubbleScene2D();
  doc["velocity"] = block;
  return doc;
}

}  // namespace

TEST(TestVelocityExpression, EvaluatesTheSingleVortexOfReferences2) {
  VelocityEvaluator u(2, exprs("-sin(pi*x)^2 * sin(2*pi*y) * cos(pi*t/8)",
                               "sin(_pi*y)^2 * sin(2*_pi*x) * cos(_pi*t/8)"));
  EXPECT_EQ(u.dimension(), 2);
  EXPECT_TRUE(u.dependsOnTime());
  for (const Point& p : {Point{0.1, 0.3, 0}, Point{0.5, 0.75, 0}, Point{0.9, 0.05, 0}})
    for (double t : {0.0, 1.3, 8.0}) {
      const double sx = std::sin(kPi * p[0]), sy = std::sin(kPi * p[1]);
      const double c = std::cos(kPi * t / 8);
      EXPECT_NEAR(u.component(0, p, t), -sx * sx * std::sin(2 * kPi * p[1]) * c, 1e-14);
      EXPECT_NEAR(u.component(1, p, t), sy * sy * std::sin(2 * kPi * p[0]) * c, 1e-14);
    }
}

TEST(TestVelocityExpression, ConstantsVariablesAndSteadyFields) {
  VelocityEvaluator u(3, exprs("pi - _pi + _e", "x + 10*y + 100*z", "x > 0.5 ? 1 : -1"));
  EXPECT_FALSE(u.dependsOnTime());
  EXPECT_DOUBLE_EQ(u.component(0, {0, 0, 0}, 0), std::exp(1.0));
  EXPECT_DOUBLE_EQ(u.component(1, {1, 2, 3}, 5), 321.0);
  EXPECT_DOUBLE_EQ(u.component(2, {0.7, 0, 0}, 0), 1.0);
  EXPECT_DOUBLE_EQ(u.component(2, {0.2, 0, 0}, 0), -1.0);
}

TEST(TestVelocityExpression, BadExpressionsNameTheirComponent) {
  auto [axis, what] = expressionError([] { VelocityEvaluator(2, exprs("0", "sin(")); });
  EXPECT_EQ(axis, 1);
  EXPECT_NE(what.find("Unexpected end of expression"), std::string::npos) << what;  // muparser's
  EXPECT_NE(what.find("\"sin(\""), std::string::npos) << what;

  std::tie(axis, what) = expressionError([] { VelocityEvaluator(2, exprs("2*foo", "0")); });
  EXPECT_EQ(axis, 0);
  EXPECT_NE(what.find("\"foo\""), std::string::npos) << what;
  EXPECT_NE(what.find("variables x, y, t"), std::string::npos) << what;

  // z is no variable of a 2D scene, but is one in 3D.
  std::tie(axis, what) = expressionError([] { VelocityEvaluator(2, exprs("z", "0")); });
  EXPECT_EQ(axis, 0);
  EXPECT_NO_THROW(VelocityEvaluator(3, exprs("z", "0", "x")));

  std::tie(axis, what) = expressionError([] { VelocityEvaluator(2, exprs("0", "x=1")); });
  EXPECT_EQ(axis, 1);
  EXPECT_NE(what.find("assignments"), std::string::npos) << what;
  EXPECT_NO_THROW(VelocityEvaluator(2, exprs("x == 1", "(x <= 1) + (x >= 1) + (x != 1)")));

  std::tie(axis, what) = expressionError([] { VelocityEvaluator(2, exprs("1, 2", "0")); });
  EXPECT_NE(what.find("2 values"), std::string::npos) << what;
  std::tie(axis, what) = expressionError([] { VelocityEvaluator(2, exprs("", "0")); });
  EXPECT_EQ(axis, 0);
}

TEST(TestVelocityExpression, CopiesEvaluateOnTheirOwnThreads) {
  auto original = std::make_unique<VelocityEvaluator>(2, exprs("x*t", "y"));
  std::vector<VelocityEvaluator> copies(4, *original);
  original.reset();  // a copy must not read the original's variables
  std::vector<double> sums(copies.size(), 0.0);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < copies.size(); ++i)
    threads.emplace_back([&, i] {
      for (int n = 0; n < 20000; ++n)
        sums[i] += copies[i].component(0, {static_cast<double>(i), 0, 0}, 1.0);
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < copies.size(); ++i) EXPECT_DOUBLE_EQ(sums[i], 20000.0 * i);
}

TEST(TestVelocityExpression, ParserReadsTheVelocityBlock) {
  const Scene s = parseScene(withVelocity({{"prescribed", {{"x", "y - 0.5"}}}}), "t");
  ASSERT_TRUE(s.velocity.prescribed.has_value());
  EXPECT_FALSE(s.velocity.initial.has_value());
  EXPECT_EQ(s.velocity.prescribed->expressions[0], "y - 0.5");
  EXPECT_EQ(s.velocity.prescribed->expressions[1], "0");  // missing components default to "0"
  EXPECT_EQ(s.velocity.prescribed->pointers[1], "/velocity/prescribed/y");
  EXPECT_EQ(s.resolved["velocity"]["prescribed"]["y"], "0");
  EXPECT_FALSE(s.resolved["velocity"]["prescribed"].contains("z"));

  const Scene i = parseScene(withVelocity({{"initial", {{"y", "1"}}}}), "t");
  ASSERT_TRUE(i.velocity.initial.has_value());
  EXPECT_FALSE(i.velocity.prescribed.has_value());

  // A scene without the block resolves (and hashes) as before: no "velocity" key appears.
  const Scene plain = parseScene(testing::bubbleScene2D(), "t");
  EXPECT_FALSE(plain.resolved.contains("velocity"));
  EXPECT_FALSE(plain.velocity.prescribed || plain.velocity.initial);
}

TEST(TestVelocityExpression, ParserErrorsNameThePointer) {
  std::string what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"x", "sin(2*pi*q)"}}}}), &what),
            "/velocity/prescribed/x");
  EXPECT_NE(what.find("\"q\""), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"y", "1/(x-0.5)"}}}}), &what),
            "/velocity/prescribed/y");  // inf at the domain centre (0.5, 0.5)
  EXPECT_NE(what.find("inf"), std::string::npos) << what;
  EXPECT_NE(what.find("domain centre (0.5, 0.5)"), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"initial", {{"x", "sqrt(-1)"}}}})),
            "/velocity/initial/x");
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"z", "1"}}}}), &what),
            "/velocity/prescribed/z");
  EXPECT_NE(what.find("2D"), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"x", 1}}}}), &what),
            "/velocity/prescribed/x");
  EXPECT_NE(what.find("must be a string"), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"u", "1"}}}})),
            "/velocity/prescribed/u");
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescibed", {{"x", "1"}}}}), &what),
            "/velocity/prescibed");
  EXPECT_NE(what.find("did you mean \"prescribed\""), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity({{"prescribed", {{"x", "1"}}}, {"initial", {{"x", "1"}}}}),
                            &what),
            "/velocity/initial");
  EXPECT_NE(what.find("not both"), std::string::npos) << what;
  EXPECT_EQ(sceneErrorWhere(withVelocity("x")), "/velocity");
}

TEST(TestVelocityExpression, CheckUsesTheGivenPoint) {
  VelocityFieldSpec field;
  field.expressions = exprs("log(x)", "0");
  field.pointers = {"/a", "/b", "/c"};
  EXPECT_NO_THROW(checkVelocityField(field, 2, {1, 1, 0}));
  try {
    checkVelocityField(field, 2, {0, 1, 0});
    FAIL() << "log(0) is -inf";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where(), "/a");
  }
}

}  // namespace bubblesim
