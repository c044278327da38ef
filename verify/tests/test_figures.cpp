// The figure layer of `nhdiff report` (figures.hpp): the built-in figures at
// quick size into a temporary directory (seconds), the .dat files' columns
// and finiteness, the images when gnuplot is present, the refusal of
// non-finite data, the behaviour without gnuplot, and the ledger section.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/verify/figures.hpp"
#include "nhdiff/verify/report.hpp"

using namespace nhdiff::verify;
using namespace nhdiff::verify::figures;
namespace fs = std::filesystem;

namespace {

struct Block {
  std::string name;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

/// Parse a .dat file: blocks start with "# index i: name", the columns line
/// is "# columns: a b c"; every data value must parse completely.
std::vector<Block> parse_dat(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in) << p;
  std::vector<Block> blocks;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# index ", 0) == 0) {
      blocks.push_back({line.substr(line.find(':') + 2), {}, {}});
    } else if (line.rfind("# columns:", 0) == 0) {
      EXPECT_FALSE(blocks.empty());
      std::istringstream ss(line.substr(10));
      std::string c;
      while (ss >> c) blocks.back().columns.push_back(c);
    } else if (!line.empty() && line[0] != '#') {
      EXPECT_FALSE(blocks.empty()) << line;
      std::istringstream ss(line);
      std::string tok;
      std::vector<double> row;
      while (ss >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        EXPECT_EQ(*end, '\0') << "not a number: " << tok;
        row.push_back(v);
      }
      blocks.back().rows.push_back(row);
    }
  }
  return blocks;
}

fs::path temp_dir(const std::string& tag) {
  const fs::path d =
      fs::temp_directory_path() / ("nhdiff_figures_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

bool png_magic(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char b[8] = {};
  in.read(b, 8);
  return in && std::string(b + 1, 3) == "PNG";
}

Figure tiny(double bad) {
  Figure f;
  f.name = "tiny";
  f.title = "tiny";
  f.series = {{"good series", {"t", "x"}, {{0, 1}, {1, 2}}, "", {{{1, 2}, Style::line, "g", ""}}},
              {"bad series", {"t", "x"}, {{0, 1}, {1, bad}}, "", {{{1, 2}, Style::line, "b", ""}}}};
  return f;
}

}  // namespace

TEST(Figures, BuiltinQuickDataAndImages) {
  const fs::path dir = temp_dir("builtin");
  const std::string gnuplot = find_gnuplot();
  FigureContext ctx;
  ctx.quick = true;
  ctx.threads = 2;
  // Sizes are set by ctx.quick; speed is measured in bench/, not asserted here.
  const auto out = make_figures(builtin_figures(), ctx, 20260101, dir.string(), gnuplot);
  ASSERT_EQ(out.size(), builtin_figures().size());
  // Expected blocks: name prefix → columns.
  const std::map<std::string, std::vector<std::pair<std::string, std::vector<std::string>>>> want =
      {{"fig1_noisy_wheels",
        {{"Monte Carlo mean", {"t", "Ex", "Ey", "se_x", "se_y", "x_lo", "x_hi", "y_lo", "y_hi"}},
         {"noise-free path, accelerating", {"t", "x", "y"}},
         {"noise-free path, braking", {"t", "x", "y"}},
         {"mean, closed form, accelerating", {"t", "Ex", "Ey"}},
         {"mean, closed form, braking", {"t", "Ex", "Ey"}},
         {"planned control: mean path", {"t", "Ex", "Ey"}}}},
       {"fig2_snakeboard",
        {{"noise-free centre of mass", {"t", "x", "y"}},
         {"mean, reconstructed, sigma = 0.1", {"t", "Ex", "Ey", "x_lo", "x_hi", "y_lo", "y_hi"}},
         {"mean, reconstructed, sigma = 0.3", {"t", "Ex", "Ey", "x_lo", "x_hi", "y_lo", "y_hi"}},
         {"mean, reconstructed, sigma = 0.3", {"t", "Ex", "Ey", "x_lo", "x_hi", "y_lo", "y_hi"}},
         {"sample path 1", {"t", "x", "y"}},
         {"sample path 2", {"t", "x", "y"}},
         {"sample path 3", {"t", "x", "y"}}}},
       {"fig3_robot",
        {{"Monte Carlo E[x_t]", {"t", "Ex", "se", "lo", "hi"}},
         {"printed law", {"t", "x"}},
         {"derived law", {"t", "x"}}}}};
  for (const auto& o : out) {
    SCOPED_TRACE(o.name);
    ASSERT_TRUE(o.data_ok) << o.error;
    const auto blocks = parse_dat(dir / o.dat);
    ASSERT_TRUE(want.count(o.name)) << "no expectation for figure " << o.name;
    const auto& w = want.at(o.name);
    ASSERT_EQ(blocks.size(), w.size());
    for (size_t i = 0; i < w.size(); ++i) {
      EXPECT_EQ(blocks[i].name.rfind(w[i].first, 0), 0u) << blocks[i].name;
      EXPECT_EQ(blocks[i].columns, w[i].second) << blocks[i].name;
      EXPECT_GE(blocks[i].rows.size(), 2u);
      for (const auto& r : blocks[i].rows) {
        ASSERT_EQ(r.size(), w[i].second.size()) << blocks[i].name;
        for (double v : r) EXPECT_TRUE(std::isfinite(v)) << blocks[i].name;
      }
    }
    EXPECT_TRUE(fs::file_size(dir / o.gp) > 0);
    if (gnuplot.empty()) {
      EXPECT_FALSE(o.rendered);
      EXPECT_NE(o.error.find("gnuplot not found"), std::string::npos);
    } else {
      EXPECT_TRUE(o.rendered) << o.error;
      EXPECT_GT(fs::file_size(dir / o.png), 1000u);
      EXPECT_GT(fs::file_size(dir / o.svg), 1000u);
      EXPECT_TRUE(png_magic(dir / o.png));
    }
  }
  // The noise-free wheels path is the circle x = ρ sin θ(t), y = −ρ cos θ(t)
  // (θ(t) = wheels_theta_mean).  Euler–Heun on the ODE has global error
  // C h² with h = T/600 ≈ 0.01 and C = O(|x'''| T) = O(λ³ T) ≈ O(20·6): a
  // few 1e-3 at most; 1e-2 leaves room and is far below the radius 1.
  const auto wheels = parse_dat(dir / "fig1_noisy_wheels.dat");
  for (int b : {1, 2})
    for (const auto& r : wheels[static_cast<size_t>(b)].rows) {
      const double th = nhdiff::mechanics::wheels_theta_mean(r[0]);
      EXPECT_LT(std::hypot(r[1] - std::sin(th), r[2] + std::cos(th)), 1e-2) << "t = " << r[0];
    }
  // The accelerating parts end at t1, the braking parts start there.
  const double t1 = nhdiff::mechanics::wheels_t1();
  EXPECT_NEAR(wheels[1].rows.back()[0], t1, 1e-12);
  EXPECT_NEAR(wheels[2].rows.front()[0], t1, 1e-12);
  EXPECT_NEAR(wheels[4].rows.back()[0], nhdiff::mechanics::wheels_T(), 1e-12);

  // The ledger links every figure relatively.
  const std::string md = render_figures_section(out, "figures");
  for (const auto& o : out) {
    EXPECT_NE(md.find("(figures/" + o.dat + ")"), std::string::npos);
    if (o.rendered) {
      EXPECT_NE(md.find("](figures/" + o.png + ")"), std::string::npos);
    }
  }
  fs::remove_all(dir);
}

TEST(Figures, NonFiniteValueIsAnErrorNamingTheSeries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {nan, std::numeric_limits<double>::infinity()}) {
    try {
      validate(tiny(bad));
      FAIL() << "accepted " << bad;
    } catch (const FigureError& e) {
      EXPECT_NE(std::string(e.what()).find("bad series"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("column 'x'"), std::string::npos) << e.what();
    }
  }
  const fs::path dir = temp_dir("nan");
  const FigureOutcome o = write_figure(tiny(nan), dir.string(), find_gnuplot(), "test");
  EXPECT_FALSE(o.data_ok);
  EXPECT_FALSE(o.rendered);
  EXPECT_NE(o.error.find("bad series"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "tiny.dat"));  // nothing written silently
  // A figure function that throws becomes its outcome's error.
  const auto out = make_figures(
      {{"thrower", [](const FigureContext&) -> Figure { throw FigureError("no data"); }}}, {}, 1,
      dir.string(), "");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].data_ok);
  EXPECT_NE(out[0].error.find("no data"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Figures, WithoutGnuplotDataAndScriptStillWritten) {
  const fs::path dir = temp_dir("nognuplot");
  const FigureOutcome o = write_figure(tiny(3.0), dir.string(), "", "test");
  EXPECT_TRUE(o.data_ok);
  EXPECT_FALSE(o.rendered);
  EXPECT_NE(o.error.find("gnuplot not found"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "tiny.dat"));
  EXPECT_TRUE(fs::exists(dir / "tiny.gp"));
  EXPECT_FALSE(fs::exists(dir / "tiny.png"));
  const std::string md = render_figures_section({o}, "figures");
  EXPECT_NE(md.find("Not rendered"), std::string::npos);
  EXPECT_EQ(md.find("!["), std::string::npos);  // no broken image link
  // NHDIFF_GNUPLOT naming a non-executable path means: none.
  ::setenv("NHDIFF_GNUPLOT", (dir / "no-such-gnuplot").c_str(), 1);
  EXPECT_EQ(find_gnuplot(), "");
  ::unsetenv("NHDIFF_GNUPLOT");
  fs::remove_all(dir);
}

TEST(Figures, BadDrawsAndNamesRefused) {
  Figure f = tiny(1.0);
  f.series[0].draws[0].columns = {1, 3};
  EXPECT_THROW(validate(f), FigureError);
  f = tiny(1.0);
  f.series[0].draws[0].style = Style::band;  // needs 3 columns
  EXPECT_THROW(validate(f), FigureError);
  f = tiny(1.0);
  f.name = "../evil";
  EXPECT_THROW(validate(f), FigureError);
  f = tiny(1.0);
  f.series[1].rows[0].pop_back();
  EXPECT_THROW(validate(f), FigureError);
}
