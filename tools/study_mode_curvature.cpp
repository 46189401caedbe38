// study_mode_curvature: how much of a capillary mode's curvature each tracker's
// "interface_curvature" stage keeps (issue #18). On the 2D oscillating drop's initial shape
// r(φ) = R(1 + ε cos nφ) (configs/validation/oscillating_drop_2d.json) at D/Δx cells across, the
// per-face curvature is fitted by least squares with c₀ + c_n cos nφ (φ the angle of x_θ about
// the centre), and so is the curve's exact curvature at the same angles,
// κ = (r² + 2r'² − r r'')/(r² + r'²)^{3/2}. The ratio c_n / c_n(exact) is the part of the mode's
// restoring force the stage keeps: the drop's ω² scales with it (Lamb), so a ratio of 0.96 makes
// the frequency 2% low.
//
//   study_mode_curvature [--scene FILE] [--diameters 16,32,64] [--cycles 0] [--set P=V ...]
//
// --cycles N: N particle-to-grid + grid-to-particle passes first (the state of a running
// simulation); --set: JSON-pointer edits of the scene (e.g. /method/mlsls/mls_radius=3).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tools/curvature_circle.h"

namespace {

using namespace bubblesim;

struct Options {
  std::string scene = BUBBLESIM_SOURCE_DIR "/configs/validation/oscillating_drop_2d.json";
  std::vector<int> diameters = {16, 32, 64};
  int cycles = 0;
  std::vector<std::pair<std::string, std::string>> sets;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "study_mode_curvature: %s\nusage: study_mode_curvature [--scene FILE] "
               "[--diameters 16,32,64] [--cycles 0] [--set POINTER=VALUE ...]\n",
               why.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage("missing value after " + arg);
    const std::string value = argv[i + 1];
    if (arg == "--scene") {
      o.scene = value;
    } else if (arg == "--diameters") {
      o.diameters.clear();
      std::stringstream s(value);
      for (std::string item; std::getline(s, item, ',');) o.diameters.push_back(std::stoi(item));
    } else if (arg == "--cycles") {
      o.cycles = std::max(0, std::stoi(value));
    } else if (arg == "--set") {
      const std::size_t eq = value.find('=');
      if (eq == std::string::npos) usage("--set needs POINTER=VALUE");
      o.sets.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    } else {
      usage("unknown option " + arg);
    }
  }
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
