// study_mode_curvature: how much of a capillary mode's curvature each tracker's
// "interface_curvature" stage keeps (issue #18). On the 2D oscillating drop's initial shape
// r(φ) = R(1 + ε cos nφ) (configs/validation/oscillating_drop_2d.json) at D/Δx cells across, the
// per-face curvature is fitted by least squares with c₀ + c_n cos nφ (φ the angle of x_θ about
// the centre), and so is the curve's exact curvature at the same angles,
// κ = (r² + 2r'² − r r'')/(r² + r'²)^{3/2}. The ratio c_n / c_n(exact) is the part of the mode's
// restoring force the stage keeps: the drop's ω² scales with it (Lamb), so a ratio of 0.96 makes
// the frequency 2% low.
//
//   study_mode_curvature [--scene FILE] [--diameters 16,32,64] [--cycles 0] [--frames 0]
//                        [--set P=V ...]
//
// --cycles N: N particle-to-grid + grid-to-particle passes first (the state of a running
// simulation); --frames N: run the scene N frames instead (mlsls or levelset, as the scene
// says) and, at the end of each, fit r = r₀ + a cos nφ (+ sin nφ and translation terms) through
// the x_θ the projection uses and c₀ + c_n cos nφ (+ sin) through the faces' curvature: the
// ratio of c_n to the linear mode's a(n²−1)/r₀² is what the restoring force keeps while the drop
// moves, and the slope over all frames sums it up; --set: JSON-pointer edits of the scene (e.g.
// /method/mlsls/mls_radius=3).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "apps/pipeline/stage_factory.h"
#include "core/flow/mac_interpolation.h"
#include "core/flow/views_of.h"
#include "tools/curvature_circle.h"
#include "tools/study_arguments.h"

namespace {

using namespace bubblesim;

struct Options {
  std::string scene = BUBBLESIM_SOURCE_DIR "/configs/validation/oscillating_drop_2d.json";
  std::vector<int> diameters = {16, 32, 64};
  int cycles = 0;
  int frames = 0;
  std::vector<std::pair<std::string, std::string>> sets;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "study_mode_curvature: %s\nusage: study_mode_curvature [--scene FILE] "
               "[--diameters 16,32,64] [--cycles 0] [--frames 0] [--set POINTER=VALUE ...]\n",
               why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  study::forEachOption(
      argc, argv,
      [&o](const std::string& arg, const std::string& value) {
        if (arg == "--scene") {
          o.scene = value;
        } else if (arg == "--diameters") {
          o.diameters.clear();
          for (double d : study::numberList(value)) o.diameters.push_back(static_cast<int>(d));
        } else if (arg == "--cycles") {
          o.cycles = std::max(0, std::stoi(value));
        } else if (arg == "--frames") {
          o.frames = std::max(0, std::stoi(value));
        } else if (arg == "--set") {
          const std::size_t eq = value.find('=');
          if (eq == std::string::npos) usage("--set needs POINTER=VALUE");
          o.sets.emplace_back(value.substr(0, eq), value.substr(eq + 1));
        } else {
          usage("unknown option " + arg);
        }
      },
      usage);
  return o;
}

// The curvature of the polar curve r(φ) = R(1 + ε cos nφ) at φ.
double polarCurvature(double radius, int n, double eps, double phi) {
  const double r = radius * (1 + eps * std::cos(n * phi));
  const double r1 = -radius * eps * n * std::sin(n * phi);
  const double r2 = -radius * eps * n * n * std::cos(n * phi);
  return (r * r + 2 * r1 * r1 - r * r2) / std::pow(r * r + r1 * r1, 1.5);
}

// c_n of the least-squares fit c₀ + c_n cos nφ through (φ_k, κ_k).
double modeCoefficient(const std::vector<double>& phi, const std::vector<double>& kappa, int n) {
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(phi.size()), 2);
  Eigen::VectorXd values(static_cast<Eigen::Index>(phi.size()));
  for (std::size_t k = 0; k < phi.size(); ++k) {
    basis(static_cast<Eigen::Index>(k), 0) = 1.0;
    basis(static_cast<Eigen::Index>(k), 1) = std::cos(n * phi[k]);
    values[static_cast<Eigen::Index>(k)] = kappa[k];
  }
  return basis.colPivHouseholderQr().solve(values)[1];
}

// (measured c_n, exact c_n) over the interface faces of `state`; φ from the mode axis.
std::pair<double, double> modeOfFaces(const SimState<2>& state, const Shape& shape) {
  const Vec<2> centre(shape.center[0], shape.center[1]);
  const int drop = state.interfaces.chi(state.grid.cellContaining(centre));
  const std::vector<study::FaceCurvature> faces =
      study::faceCurvatures(state, centre, shape.radius, drop);
  const double axis_angle = std::atan2(shape.mode_axis[1], shape.mode_axis[0]);
  std::vector<double> phi, measured, exact;
  for (const study::FaceCurvature& f : faces) {
    const double p = f.angle * M_PI / 180.0 - axis_angle;
    phi.push_back(p);
    measured.push_back(f.exact > 0 ? f.kappa : -f.kappa);  // convex: positive
    exact.push_back(polarCurvature(shape.radius, shape.mode_n, shape.mode_amplitude, p));
  }
  return {modeCoefficient(phi, measured, shape.mode_n), modeCoefficient(phi, exact, shape.mode_n)};
}

// Least-squares coefficients of `columns` (one basis function per column) through `values`.
Eigen::VectorXd leastSquares(const std::vector<std::vector<double>>& columns,
                             const std::vector<double>& values) {
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(values.size()),
                        static_cast<Eigen::Index>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (std::size_t k = 0; k < values.size(); ++k)
      basis(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = columns[c][k];
  const Eigen::Map<const Eigen::VectorXd> v(values.data(),
                                            static_cast<Eigen::Index>(values.size()));
  return basis.colPivHouseholderQr().solve(v);
}

struct MovingMode {
  double r0, a, c0, cn, un;  // un: the cos nφ mode of the radial velocity at the x_θ
};

Vec<2> velocityAt(const ConstMacView& u, const Vec<2>& x) {
  double world[3] = {x[0], x[1], 0.0}, g[3], v[3];
  gridCoordinate(u.shape, world, g);
  sampleVelocityAt(u, g, v);
  return Vec<2>(v[0], v[1]);
}

// The mode of the x_θ (r₀, a) and of the faces' curvature (c₀, c_n) in the state now.
MovingMode movingMode(const SimState<2>& state, const Shape& shape) {
  const Vec<2> centre(shape.center[0], shape.center[1]);
  const int drop = state.interfaces.chi(state.grid.cellContaining(centre));
  const Grid<2>& grid = state.grid;
  const InterfaceState<2>& in = state.interfaces;
  const double axis_angle = std::atan2(shape.mode_axis[1], shape.mode_axis[0]);
  const int n = shape.mode_n;
  std::vector<std::vector<double>> shape_basis(5), kappa_basis(3);
  std::vector<double> radii, kappas, radial_velocity;
  const ConstMacView u = constView(state.velocity);
  for (int axis = 0; axis < 2; ++axis) {
    const std::vector<float>& kappa = state.interface_curvature.component(axis);
    for (std::size_t f = 0; f < kappa.size(); ++f) {
      const Index<2> hi = grid.faceFromLinear(axis, f);
      if (hi[axis] == 0 || hi[axis] == grid.resolution()[axis]) continue;
      Index<2> lo = hi;
      lo[axis] -= 1;
      if (in.chi(lo) == in.chi(hi)) continue;
      const double theta = interfaceFraction(in.phi_global(lo), in.phi_global(hi));
      const Vec<2> x = (1 - theta) * grid.cellCenter(lo) + theta * grid.cellCenter(hi) - centre;
      const double p = std::atan2(x[1], x[0]) - axis_angle;
      for (auto* b : {&shape_basis, &kappa_basis}) {
        (*b)[0].push_back(1.0);
        (*b)[1].push_back(std::cos(n * p));
        (*b)[2].push_back(std::sin(n * p));
      }
      shape_basis[3].push_back(std::cos(p));
      shape_basis[4].push_back(std::sin(p));
      radii.push_back(x.norm());
      radial_velocity.push_back(velocityAt(u, x + centre).dot(x) / x.norm());
      kappas.push_back(in.chi(hi) == drop ? kappa[f] : -kappa[f]);  // convex: positive
    }
  }
  const Eigen::VectorXd r = leastSquares(shape_basis, radii);
  const Eigen::VectorXd k = leastSquares(kappa_basis, kappas);
  const Eigen::VectorXd v = leastSquares(kappa_basis, radial_velocity);
  return {r[0], r[1], k[0], k[1], v[1]};
}

// --frames: the drop's mode and its curvature at the end of every frame, and the slope of c_n
// against the linear mode's a(n²−1)/r₀² over all of them.
void measureWhileMoving(const nlohmann::json& doc, int frames) {
  const Scene scene = parseScene(doc, "mode_curvature");
  Pipeline<2> pipeline(scene, Device::kCpu);
  const Shape& shape = scene.regions.front().shape;
  const int n = shape.mode_n;
  std::printf("%5s %8s %10s %12s %12s %12s %8s %12s %12s\n", "frame", "t", "a/R", "c0*r0", "c_n",
              "linear", "ratio", "u_n", "da/dt");
  double num = 0, den = 0;
  std::vector<MovingMode> modes;
  std::vector<double> times;
  for (int frame = 1; frame <= frames; ++frame) {
    const FrameStats stats = pipeline.simulation.advanceFrame();
    modes.push_back(movingMode(pipeline.simulation.state(), shape));
    times.push_back(stats.time);
  }
  for (std::size_t f = 0; f < modes.size(); ++f) {
    const MovingMode& m = modes[f];
    const double t = times[f];
    // da/dt by central differences of the frames' a (one-sided at the ends)
    const std::size_t lo = f == 0 ? 0 : f - 1, hi = std::min(f + 1, modes.size() - 1);
    const double rate = hi > lo ? (modes[hi].a - modes[lo].a) / (times[hi] - times[lo]) : 0.0;
    const double linear = m.a * (n * n - 1) / (m.r0 * m.r0);
    num += m.cn * linear;
    den += linear * linear;
    std::printf("%5zu %8.4f %10.6f %12.6f %12.6g %12.6g %8.4f %12.6g %12.6g\n", f + 1, t,
                m.a / shape.radius, m.c0 * m.r0, m.cn, linear, m.cn / linear, m.un, rate);
    std::fflush(stdout);
  }
  std::printf("slope of c_n against a(n^2-1)/r0^2 over %d frames: %.4f\n", frames, num / den);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse(argc, argv);
  std::ifstream in(options.scene);
  if (!in) usage("cannot read " + options.scene);
  nlohmann::json base = nlohmann::json::parse(in);
  for (const auto& [pointer, value] : options.sets)
    base[nlohmann::json::json_pointer(pointer)] = nlohmann::json::parse(value);
  if (base.value("dimension", 2) != 2) usage("the scene must be 2D");
  const nlohmann::json& shape = base["regions"][0]["shape"];
  const double radius = shape["radius"].get<double>();
  const double size = base["domain"]["size"][0].get<double>();
  if (options.frames > 0 && options.cycles > 0)
    usage("--cycles prepares a still drop; --frames runs the scene instead: give one of them");
  if (options.frames > 0) {
    for (int cells : options.diameters) {
      nlohmann::json doc = base;
      doc["domain"]["resolution"] = static_cast<int>(std::lround(cells * size / (2 * radius)));
      std::printf("D/dx = %d, tracker %s\n", cells,
                  doc.value("method", nlohmann::json::object())
                      .value("tracker", std::string("mlsls"))
                      .c_str());
      measureWhileMoving(doc, options.frames);
    }
    return 0;
  }
  std::printf("%-8s %6s %6s %12s %12s %8s\n", "tracker", "D/dx", "faces", "c_n", "exact", "ratio");
  for (int cells : options.diameters) {
    nlohmann::json doc = base;
    doc["domain"]["resolution"] = static_cast<int>(std::lround(cells * size / (2 * radius)));
    const Scene scene = parseScene(doc, "mode_curvature");
    SimState<2> state = makeInitialState<2>(scene);
    const Shape& s = scene.regions.front().shape;
    cpu::LevelSetCurvature<2>(scene.method.levelset_curvature).run(state, 0.0);
    const auto [ls, exact_ls] = modeOfFaces(state, s);
    const cpu::MlslsSettings settings = cpu::MlslsSettings::fromScene(scene);
    cpu::ExactDistance<2> exact = [&scene](int region, const Vec<2>& x) {
      return initialSignedDistance<2>(scene, region, x);
    };
    cpu::ParticleAdvection<2>(settings, exact).initialize(state);
    for (int k = 0; k < options.cycles; ++k) {
      cpu::ParticleToGrid<2>(settings).run(state, 0.0);
      cpu::GridToParticle<2>(settings, /*fit_curvatures=*/true).run(state, 0.0);
    }
    cpu::MlsCurvature<2>(settings).run(state, 0.0);
    const auto [mls, exact_mls] = modeOfFaces(state, s);
    const std::size_t faces =
        study::faceCurvatures(state, Vec<2>(s.center[0], s.center[1]), s.radius, 1).size();
    std::printf("%-8s %6d %6zu %12.6g %12.6g %8.4f\n", "levelset", cells, faces, ls, exact_ls,
                ls / exact_ls);
    std::printf("%-8s %6d %6zu %12.6g %12.6g %8.4f\n", "mlsls", cells, faces, mls, exact_mls,
                mls / exact_mls);
    std::fflush(stdout);
  }
  return 0;
}
