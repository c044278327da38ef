// The figure layer of `nhdiff report` (figures.hpp): validation, the .dat
// and .gp files, and running gnuplot.
#include "nhdiff/verify/figures.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "nhdiff/geometry/files.hpp"
#include "nhdiff/verify/registry.hpp"

#ifndef NHDIFF_GNUPLOT_EXECUTABLE
#define NHDIFF_GNUPLOT_EXECUTABLE ""
#endif

namespace nhdiff::verify::figures {
namespace fs = std::filesystem;

const std::vector<FigureEntry>& builtin_figures() {
  // One line per figure; the functions compute their series.
  static const std::vector<FigureEntry> list = {
      {"fig1_noisy_wheels", noisy_wheels_figure},
      {"fig2_snakeboard", snakeboard_figure},
      {"fig3_robot", robot_drift_figure},
  };
  return list;
}

std::uint64_t figure_seed(std::uint64_t global, const std::string& name) {
  return Registry::claim_seed(global, "figure:" + name);
}

namespace {

int needed_columns(Style s) {
  switch (s) {
    case Style::line:
    case Style::dashed:
    case Style::points:
      return 2;
    case Style::band:
      return 3;
    case Style::boxes:
      return 6;
  }
  return 0;
}

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);  // round-trips a double
  return buf;
}

/// A gnuplot single-quoted string ('' stands for ').
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'')
      out += "''";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out + "'";
}

std::string one_line(std::string s) {
  for (auto& ch : s)
    if (ch == '\n') ch = ' ';
  return s;
}

bool executable(const std::string& path) {
  return !path.empty() && ::access(path.c_str(), X_OK) == 0 && !fs::is_directory(path);
}

std::string on_path(const std::string& prog) {
  const char* p = std::getenv("PATH");
  if (!p) return "";
  std::stringstream ss(p);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path d = dir.empty() ? fs::current_path() : fs::path(dir);
    const std::string cand = (d / prog).string();
    if (executable(cand)) return cand;
  }
  return "";
}

/// Run `prog script` with working directory `dir`; returns the exit status
/// (−1 when it could not be started) and its stdout+stderr in `output`.
int run_in(const std::string& dir, const std::string& prog, const std::string& script,
           std::string& output) {
  int fds[2];
  if (::pipe(fds) != 0) {
    output = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    output = std::string("fork: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return -1;
  }
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execl(prog.c_str(), prog.c_str(), script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0) output.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

bool non_empty_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && fs::file_size(p, ec) > 0 && !ec;
}

}  // namespace

void validate(const Figure& f) {
  if (f.name.empty()) throw FigureError("figure with an empty name");
  for (char ch : f.name)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
      throw FigureError("figure '" + f.name + "': name must match [a-z0-9_-]+");
  if (f.series.empty()) throw FigureError("figure '" + f.name + "': no data series");
  if (f.inset) {
    const Inset& in = *f.inset;
    for (double v : {in.x0, in.x1, in.y0, in.y1, in.ox, in.oy, in.w, in.h})
      if (!std::isfinite(v))
        throw FigureError("figure '" + f.name + "': inset has a non-finite bound");
    if (!(in.x1 > in.x0) || !(in.y1 > in.y0) || !(in.w > 0) || !(in.h > 0))
      throw FigureError("figure '" + f.name +
                        "': inset needs x0 < x1, y0 < y1 and a positive size");
  }
  for (const auto& s : f.series) {
    const std::string who = "figure '" + f.name + "', series '" + s.name + "'";
    if (s.columns.empty()) throw FigureError(who + ": no columns");
    if (s.rows.empty()) throw FigureError(who + ": no rows");
    const int ncol = static_cast<int>(s.columns.size());
    for (size_t r = 0; r < s.rows.size(); ++r) {
      if (static_cast<int>(s.rows[r].size()) != ncol) {
        std::ostringstream os;
        os << who << ": row " << r << " has " << s.rows[r].size() << " values, expected " << ncol;
        throw FigureError(os.str());
      }
      for (int c = 0; c < ncol; ++c)
        if (!std::isfinite(s.rows[r][static_cast<size_t>(c)])) {
          std::ostringstream os;
          os << who << ": non-finite value " << s.rows[r][static_cast<size_t>(c)] << " at row " << r
             << ", column '" << s.columns[static_cast<size_t>(c)] << "'";
          throw FigureError(os.str());
        }
    }
    if (s.draws.empty()) throw FigureError(who + ": nothing to draw");
    for (const auto& d : s.draws) {
      if (static_cast<int>(d.columns.size()) != needed_columns(d.style)) {
        std::ostringstream os;
        os << who << ": a draw of this style uses " << needed_columns(d.style) << " columns, "
           << d.columns.size() << " given";
        throw FigureError(os.str());
      }
      for (int c : d.columns)
        if (c < 1 || c > ncol) {
          std::ostringstream os;
          os << who << ": draw column " << c << " outside 1.." << ncol;
          throw FigureError(os.str());
        }
    }
  }
}

std::string render_dat(const Figure& f, const std::string& mode_line) {
  validate(f);
  std::ostringstream os;
  os << "# nhdiff figure " << f.name << ": " << one_line(f.title) << "\n"
     << "# Generated by `nhdiff report` (do not edit by hand); " << one_line(mode_line) << ".\n";
  for (const auto& n : f.notes) os << "# " << one_line(n) << "\n";
  os << "# " << f.series.size() << " data blocks (gnuplot index 0.." << f.series.size() - 1
     << "), separated by two blank lines.\n";
  for (size_t i = 0; i < f.series.size(); ++i) {
    const Series& s = f.series[i];
    os << "\n\n# index " << i << ": " << one_line(s.name) << "\n";
    if (!s.note.empty()) os << "# " << one_line(s.note) << "\n";
    os << "# columns:";
    for (const auto& c : s.columns) os << " " << c;
    os << "\n";
    for (const auto& row : s.rows) {
      for (size_t c = 0; c < row.size(); ++c) os << (c ? " " : "") << fmt(row[c]);
      os << "\n";
    }
  }
  return os.str();
}

namespace {

/// The plot command of every draw of every series (`titles`: with legend).
std::string plot_command(const Figure& f, bool titles) {
  std::ostringstream os;
  os << "plot \\\n";
  bool first = true;
  for (size_t i = 0; i < f.series.size(); ++i) {
    for (const auto& d : f.series[i].draws) {
      if (!first) os << ", \\\n";
      first = false;
      os << "  '" << f.name << ".dat' index " << i << " using ";
      for (size_t c = 0; c < d.columns.size(); ++c) os << (c ? ":" : "") << d.columns[c];
      const std::string lc = d.color.empty() ? "" : " lc rgb " + quoted(d.color);
      switch (d.style) {
        case Style::line:
          os << " with lines lw 2" << lc;
          break;
        case Style::dashed:
          os << " with lines lw 2 dt 2" << lc;
          break;
        case Style::points:
          os << " with points pt 7 ps 0.6" << lc;
          break;
        case Style::band:
          os << " with filledcurves fs transparent solid 0.3 noborder" << lc;
          break;
        case Style::boxes:
          os << " with boxxyerror fs transparent solid 0.3 noborder" << lc;
          break;
      }
      os << (!titles || d.title.empty() ? " notitle" : " title " + quoted(d.title));
    }
  }
  os << "\n";
  return os.str();
}

/// Everything drawn on one output (emitted once per terminal).
std::string draw_block(const Figure& f) {
  std::ostringstream os;
  os << "reset\n"
     << "set encoding utf8\n"
     << "set title " << quoted(f.title) << "\n"
     << "set xlabel " << quoted(f.xlabel) << "\n"
     << "set ylabel " << quoted(f.ylabel) << "\n"
     << "set key " << f.key << " box opaque\n"
     << "set grid\n";
  if (f.equal_axes) os << "set size ratio -1\n";
  if (!f.inset) {
    os << plot_command(f, true);
    return os.str();
  }
  const Inset& in = *f.inset;
  os << "set multiplot\n"
     << "set object 1 rect from " << fmt(in.x0) << "," << fmt(in.y0) << " to " << fmt(in.x1) << ","
     << fmt(in.y1) << " fs empty border lc rgb 'gray40' dt 3 front\n"
     << plot_command(f, true) << "unset object 1\n"
     << "set origin " << fmt(in.ox) << "," << fmt(in.oy) << "\n"
     << "set size " << fmt(in.w) << "," << fmt(in.h) << "\n";
  if (f.equal_axes) os << "set size ratio -1\n";
  os << "set xrange [" << fmt(in.x0) << ":" << fmt(in.x1) << "]\n"
     << "set yrange [" << fmt(in.y0) << ":" << fmt(in.y1) << "]\n"
     << "unset key\nunset xlabel\nunset ylabel\n"
     << "set title " << quoted(in.title) << "\n"
     << "set xtics font ',9'\nset ytics font ',9'\n"
     << "set object 2 rect from graph 0,0 to graph 1,1 behind fc rgb 'white' fs solid 1.0\n"
     << plot_command(f, false) << "unset multiplot\n";
  return os.str();
}

}  // namespace

std::string render_gnuplot(const Figure& f) {
  validate(f);
  std::ostringstream os;
  os << "# gnuplot script of nhdiff figure " << f.name << " (generated by `nhdiff report`; "
     << "do not edit by hand).\n"
     << "# Run in this directory: gnuplot " << f.name << ".gp  ->  " << f.name << ".svg, " << f.name
     << ".png\n"
     << "set terminal svg size 900,650 dynamic enhanced font 'Sans,12' background rgb 'white'\n"
     << "set output '" << f.name << ".svg'\n"
     << draw_block(f) << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
     << "  set terminal pngcairo size 1200,860 enhanced font 'Sans,13' background rgb 'white'\n"
     << "} else {\n"
     << "  set terminal png size 1200,860 background rgb 'white'\n"
     << "}\n"
     << "set output '" << f.name << ".png'\n"
     << draw_block(f) << "unset output\n";
  return os.str();
}

std::string find_gnuplot() {
  if (const char* env = std::getenv("NHDIFF_GNUPLOT"))
    return executable(env) ? std::string(env) : std::string();
  const std::string configured = NHDIFF_GNUPLOT_EXECUTABLE;
  if (executable(configured)) return configured;
  return on_path("gnuplot");
}

FigureOutcome write_figure(const Figure& f, const std::string& dir, const std::string& gnuplot,
                           const std::string& mode_line) {
  FigureOutcome o;
  o.name = f.name;
  o.title = f.title;
  o.notes = f.notes;
  std::string dat, gp;
  try {
    dat = render_dat(f, mode_line);
    gp = render_gnuplot(f);
  } catch (const FigureError& e) {
    o.error = e.what();
    return o;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FigureError("figures: directory '" + dir + "' cannot be created: " + ec.message());
  const fs::path d(dir);
  for (const char* ext : {".png", ".svg"}) fs::remove(d / (f.name + ext), ec);  // no stale images
  // Checked and atomic (issue 24 item 1): a full disk or a file-size limit
  // is an error naming the file, and the previous data stays intact.
  auto write = [&](const std::string& file, const std::string& text) {
    try {
      write_file_checked("figures", (d / file).string(), text);
    } catch (const InputError& e) {
      throw FigureError(e.what());
    }
  };
  o.dat = f.name + ".dat";
  o.gp = f.name + ".gp";
  write(o.dat, dat);
  write(o.gp, gp);
  o.data_ok = true;
  if (gnuplot.empty()) {
    o.error = "gnuplot not found (install gnuplot-nox, or set NHDIFF_GNUPLOT): " + o.dat + " and " +
              o.gp + " written, images not rendered";
    return o;
  }
  std::string log;
  const int rc = run_in(dir, gnuplot, o.gp, log);
  const bool png = non_empty_file(d / (f.name + ".png")),
             svg = non_empty_file(d / (f.name + ".svg"));
  if (rc != 0 || !png || !svg) {
    std::ostringstream os;
    os << "gnuplot (" << gnuplot << ") on " << o.gp << ": exit status " << rc
       << (png ? "" : ", no PNG") << (svg ? "" : ", no SVG");
    if (!log.empty()) os << "; output: " << one_line(log.substr(0, 600));
    o.error = os.str();
    return o;
  }
  o.png = f.name + ".png";
  o.svg = f.name + ".svg";
  o.rendered = true;
  return o;
}

std::vector<FigureOutcome> make_figures(const std::vector<FigureEntry>& entries,
                                        const FigureContext& base, std::uint64_t global_seed,
                                        const std::string& dir, const std::string& gnuplot) {
  std::vector<FigureOutcome> out;
  for (const auto& e : entries) {
    FigureContext ctx = base;
    ctx.seed = figure_seed(global_seed, e.name);
    std::ostringstream mode;
    mode << (ctx.quick ? "quick" : "full") << " mode, global seed " << global_seed
         << ", figure seed " << ctx.seed;
    Figure f;
    try {
      f = e.make(ctx);
      if (f.name != e.name)
        throw FigureError("figure function of '" + e.name + "' returned the name '" + f.name + "'");
    } catch (const std::exception& ex) {
      FigureOutcome o;
      o.name = e.name;
      o.error = std::string("computing the data failed: ") + ex.what();
      out.push_back(std::move(o));
      continue;
    }
    out.push_back(write_figure(f, dir, gnuplot, mode.str()));
  }
  return out;
}

}  // namespace nhdiff::verify::figures
