// Work–precision table for users who benchmark integrators (issue #12 item 9):
// every scheme on problems with known answers, error at T (weak, with its
// standard error; strong where the exact solution on a path is known)
// against the cost in ns per path, via the library's work_precision().
//
//   work_precision [--quick] [--out papers/work_precision.md] [--png
//   papers/figures/work_precision.png]
//
// Problems:
//   GBM        dX = 0.6 X dt + 0.3 X dW (Itô), X_0 = 1, T = 1; f = (X, X²),
//              E X_T = e^{0.6}, E X_T² = e^{1.2 + 0.09}; X_T = exp(0.555 T + 0.3 W_T) on the path.
//              (σ = 0.3 keeps sd X_T² ≈ 2.4, so 40000 paths resolve weak errors of 0.03.)
//   SO(3)      δR = R Σ σ ê_i ∘ δW^i, σ = 0.5, T = 1 (group_bm_system); E R_T = e^{−σ² T} I.
//   W1 wheels  noisy wheels of Section 5.2 at the paper's data (wheels_system), q_0 =
//   (0,0,1,0,π/2),
//              T = 3π/2 + √(π/2); f = (x_T, y_T), exact E from the e:A^u derivation
//              (verify/symbolic/out/wheels_mean.json, paper_data at t = T).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/mechanics/systems/wheels_sde.hpp"
#include "nhdiff/stochastic/batch_work_precision.hpp"
#include "nhdiff/stochastic/lie_group_bm.hpp"
#include "nhdiff/stochastic/sde.hpp"
#include "nhdiff/stochastic/work_precision.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {
/// Where the costs were measured: CPU model, load average at the end.
std::string machine_line() {
  std::string model = "unknown CPU", load = "?";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      model = c == std::string::npos ? line : line.substr(c + 2);
      break;
    }
  std::ifstream la("/proc/loadavg");
  la >> load;
  return model + ", 1-minute load average " + load + " at the end";
}

/// The GBM above as a StaticSde, for the batch kernels' rows.
struct GbmStatic {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(0.6 * x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(0.3 * x(0));
  }
};
const std::vector<BatchScheme> kBatchSchemes = {
    BatchScheme::euler_maruyama, BatchScheme::euler_heun, BatchScheme::srk15, BatchScheme::weak2};

struct GbmDrift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    return Vec<S>(x * 0.6);
  }
};
struct GbmNoise {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    Mat<S> B(1, 1);
    B(0, 0) = 0.3 * x(0);
    return B;
  }
};

VecX wheels_exact_mean(const std::string& json_path, double T) {
  std::ifstream in(json_path);
  if (!in) throw std::runtime_error("work_precision: cannot read " + json_path);
  nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& row : j["numbers"]["paper_data"]["rows"])
    if (std::abs(row["t"].get<double>() - T) < 1e-9) {
      VecX m(2);
      m << row["derived"][0].get<double>(), row["derived"][1].get<double>();
      return m;
    }
  throw std::runtime_error("work_precision: no row at t = T in " + json_path);
}
}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out = "papers/work_precision.md", png;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--png" && i + 1 < argc)
      png = argv[++i];
    else {
      std::cerr << "work_precision: unknown argument '" << a
                << "' (use --quick, --out FILE, --png FILE)\n";
      return 2;
    }
  }
  WorkPrecisionOptions o;
  o.paths = quick ? 4000 : 40000;
  o.strong_paths = quick ? 200 : 1000;
  o.steps = quick ? std::vector<int>{4, 16} : std::vector<int>{4, 8, 16, 32, 64};
  o.seed = 20260101;
  std::vector<WorkPrecisionRow> all;

  // GBM
  System gbm =
      erase(make_sde(1, 1, NoiseClass::scalar, Calculus::ito, GbmDrift{}, GbmNoise{}), "gbm");
  {
    WorkPrecisionProblem p;
    p.name = "GBM (X, X^2)";
    p.system = &gbm;
    p.x0 = VecX::Constant(1, 1.0);
    p.t_end = 1.0;
    p.observe = [](const VecX& x, VecX& y) {
      y.resize(2);
      y << x(0), x(0) * x(0);
    };
    p.observe_dim = 2;
    p.exact_mean = VecX(2);
    p.exact_mean << std::exp(0.6), std::exp(1.2 + 0.09);
    p.exact_path = [](const BrownianPath& path) {
      return VecX(VecX::Constant(1, std::exp((0.6 - 0.045) * 1.0 + 0.3 * path.total(0)(0))));
    };
    auto rows = work_precision(p, o);
    all.insert(all.end(), rows.begin(), rows.end());
    rows = batch_work_precision(GbmStatic{}, p, kBatchSchemes, o);
    all.insert(all.end(), rows.begin(), rows.end());
  }
  // SO(3)
  {
    const double sigma = 0.5;
    System so3 = group_bm_system(so3_matrix_group(), sigma * MatX::Identity(3, 3), true, "so3-bm");
    WorkPrecisionProblem p;
    p.name = "SO(3) BM (E R_T)";
    p.system = &so3;
    p.x0 = Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9);
    p.t_end = 1.0;
    const MatX E = std::exp(-sigma * sigma) * MatX::Identity(3, 3);
    p.exact_mean = Eigen::Map<const VecX>(E.data(), 9);
    WorkPrecisionOptions os = o;
    os.schemes = {"lie-euler", "rkmk", "euler-heun"};
    auto rows = work_precision(p, os);
    all.insert(all.end(), rows.begin(), rows.end());
  }
  // W1 wheels
  {
    mechanics::WheelsParams wp;
    System w = mechanics::wheels_system(wp);
    WorkPrecisionProblem p;
    p.name = "W1 wheels (E x_T, E y_T)";
    p.system = &w;
    p.x0 = VecX(5);
    p.x0 << 0, 0, wp.rho, 0, 1.5707963267948966;
    p.t_end = mechanics::wheels_T();
    p.observe = [](const VecX& x, VecX& y) {
      y.resize(2);
      y << x(2), x(3);
    };
    p.observe_dim = 2;
    p.exact_mean = wheels_exact_mean(NHDIFF_WHEELS_JSON, p.t_end);
    WorkPrecisionOptions ow = o;
    ow.schemes = {"euler-maruyama", "euler-heun", "milstein", "srk15"};
    auto rows = work_precision(p, ow);
    all.insert(all.end(), rows.begin(), rows.end());
    rows = batch_work_precision(mechanics::WheelsSde{wp}, p, kBatchSchemes, o);
    all.insert(all.end(), rows.begin(), rows.end());
  }

  std::ostringstream md;
  md << "# Work–precision of the SDE schemes (generated)\n\n"
     << "Generated by `bench/work_precision" << (quick ? " --quick" : "")
     << "` (`make bench`); do not edit.\n"
     << "Weak error = max over the observable's components of |Monte Carlo mean − exact| at T, "
        "with its\n"
     << "standard error (" << o.paths << " paths, seed " << o.seed
     << "); strong error = RMS |X_T − X_T^exact| on " << o.strong_paths
     << " Brownian paths where the exact solution on a path is known. Cost = wall clock of\n"
     << "the engine per path on one thread (" << machine_line()
     << "); rows marked (batch) are the batch\n"
     << "engine's kernels (`stochastic::batch_work_precision()`, the same problems), the others "
        "the type-erased\n"
     << "engine. The batch srk15 and weak2 are Rößler's SRI and Platen's explicit weak-2 scheme "
        "(docs/sde.md). A weak error below\n"
     << "about 2 se is Monte Carlo noise, not discretisation error. `stochastic::work_precision()` "
        "builds this\n"
     << "table for a user's own `System`; `cheapest(rows, tol)` picks the cheapest row with error "
        "+ 2 se ≤ tol.\n\n"
     << work_precision_markdown(all)
     << "\n## Cheapest scheme per tolerance\n\n| problem | tolerance | scheme | steps | ns / path "
        "|\n|---|---:|---|---:|---:|\n";
  for (const std::string prob : {"GBM (X, X^2)", "SO(3) BM (E R_T)", "W1 wheels (E x_T, E y_T)"}) {
    std::vector<WorkPrecisionRow> rows;
    for (const auto& r : all)
      if (r.problem == prob) rows.push_back(r);
    for (double tol : {0.1, 0.03, 0.01}) {
      auto b = cheapest(rows, tol);
      md << "| " << prob << " | " << tol << " | ";
      if (b)
        md << b->scheme << " | " << b->steps << " | " << b->ns_per_path << " |\n";
      else
        md << "none reaches it | | |\n";
    }
  }
  std::ofstream(out) << md.str();
  std::cout << md.str();
  if (!png.empty()) {
    const std::string dat = png + ".dat";
    {
      std::ofstream d(dat);
      int idx = 0;
      std::string last;
      for (const auto& r : all) {
        if (!r.refused.empty()) continue;
        const std::string key = r.problem + " / " + r.scheme;
        if (key != last) {
          if (!last.empty()) d << "\n\n";
          d << "# " << key << "\n";
          last = key;
          ++idx;
        }
        d << r.ns_per_path << " " << r.weak_error << "\n";
      }
    }
    std::ostringstream gp;
    gp << "set terminal pngcairo size 900,600; set output '" << png << "'; set logscale xy; "
       << "set xlabel 'ns per path'; set ylabel 'weak error at T'; set key outside; "
       << "plot for [i=0:*] '" << dat << "' index i with linespoints title columnheader(1)";
    const std::string cmd = "gnuplot -e \"" + gp.str() + "\" 2>/dev/null";
    if (std::system(cmd.c_str()) != 0)
      std::cerr << "work_precision: gnuplot failed; table written\n";
  }
  return 0;
}
