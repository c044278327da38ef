// The Python module `nhdiff` (python/README section of the top-level
// README): the library's own system registry, Chaplygin models, ensemble
// runner and claim registry with NumPy arrays in and out.  Nothing here
// computes mechanics or statistics itself; every number comes from the C++
// layers through the same functions the command line calls:
//   systems()          ← mechanics::system_registry()   (as `nhdiff systems --json`)
//   system(...).drift  ← SystemInfo::drift               (as `nhdiff drift`)
//   system(...).measure← SystemInfo::measure             (as `nhdiff measure`)
//   metric, reduced_metric, beta, christoffel ← SystemInfo::model (ChaplyginModel)
//   metric(name)       ← geometry/standard_metrics.hpp + geometry/metric.hpp
//   simulate(...)      ← mechanics::run_simulation        (as `nhdiff simulate`)
//   verify(...)        ← verify::Registry                 (as `nhdiff verify`)
//   load_systems(path) ← mechanics::load_system_module    (a user's compiled systems)
//   chaplygin_system   ← nhdiff_sympy.py: SymPy → C++ → a system module, loaded
// Errors: InputError → ValueError (the library's one-line message),
// DomainError → ArithmeticError, Ctrl-C during simulate → KeyboardInterrupt.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/system_module.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/registry.hpp"

namespace py = pybind11;
using nhdiff::InputError;
using nhdiff::MatX;
using nhdiff::VecX;
using nhdiff::mechanics::ParamMap;
using nhdiff::mechanics::SystemInfo;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- arrays ------------------------------------------------------------------

/// Points given as shape (dim,) or (n, dim): the points and whether one was given.
struct Points {
  std::vector<VecX> pts;
  bool single = true;
};

std::string shape_string(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) os << ",";
  os << ")";
  return os.str();
}

Points to_points(const py::object& obj, int dim, const std::string& arg) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (const py::error_already_set&) {
    a = Array();
  }
  if (!a) {
    PyErr_Clear();
    throw InputError(arg + ": expected an array of numbers of shape (" + std::to_string(dim) +
                     ",) or (n, " + std::to_string(dim) + ")");
  }
  const bool ok = (a.ndim() == 1 && a.shape(0) == dim) || (a.ndim() == 2 && a.shape(1) == dim);
  if (!ok)
    throw InputError(arg + ": expected shape (" + std::to_string(dim) + ",) or (n, " +
                     std::to_string(dim) + "), got " + shape_string(a));
  Points p;
  p.single = a.ndim() == 1;
  const py::ssize_t n = p.single ? 1 : a.shape(0);
  const double* d = a.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    VecX x = Eigen::Map<const VecX>(d + i * dim, dim);
    if (!x.allFinite())
      throw InputError(arg + ": point " + std::to_string(i) + " has a non-finite coordinate");
    p.pts.push_back(std::move(x));
  }
  return p;
}

py::array_t<double> vec_array(const VecX& v) {
  py::array_t<double> a(v.size());
  std::memcpy(a.mutable_data(), v.data(), sizeof(double) * v.size());
  return a;
}

/// Row-major (rows, cols) array from a column-major Eigen matrix.
py::array_t<double> mat_array(const MatX& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return a;
}

/// Evaluate f at each point: one result per point, stacked along a new
/// first axis when several points were given.  f returns a flat vector and
/// its shape.
template <class F>
py::array_t<double> map_points(const Points& p, F f) {
  std::vector<py::ssize_t> shape;
  std::vector<double> flat;
  for (std::size_t i = 0; i < p.pts.size(); ++i) {
    std::vector<py::ssize_t> s;
    std::vector<double> v = f(p.pts[i], s);
    if (i == 0) shape = s;
    flat.insert(flat.end(), v.begin(), v.end());
  }
  std::vector<py::ssize_t> full = shape;
  if (!p.single) full.insert(full.begin(), static_cast<py::ssize_t>(p.pts.size()));
  py::array_t<double> a(full);
  std::memcpy(a.mutable_data(), flat.data(), sizeof(double) * flat.size());
  return a;
}

std::vector<double> flat_of(const VecX& v, std::vector<py::ssize_t>& s) {
  s = {v.size()};
  return std::vector<double>(v.data(), v.data() + v.size());
}
std::vector<double> flat_of(const MatX& m, std::vector<py::ssize_t>& s) {
  s = {m.rows(), m.cols()};
  std::vector<double> out;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) out.push_back(m(i, j));
  return out;
}
std::vector<double> flat_of(const nhdiff::Tensor3<double>& t, std::vector<py::ssize_t>& s) {
  const int n = t.dim();
  s = {n, n, n};
  std::vector<double> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out.push_back(t(i, j, k));
  return out;
}

std::vector<double> flat_of(const nhdiff::Tensor4<double>& t, std::vector<py::ssize_t>& s) {
  const int n = t.dim();
  s = {n, n, n, n};
  std::vector<double> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l) out.push_back(t(i, j, k, l));
  return out;
}

py::object num_or_none(double x) {
  if (std::isfinite(x)) return py::float_(x);
  return py::none();
}

// ---- systems -------------------------------------------------------------------

py::list param_list(const std::vector<nhdiff::mechanics::SystemParam>& ps) {
  py::list out;
  for (const auto& p : ps) {
    py::dict d;
    d["name"] = p.name;
    d["default"] = p.default_value;
    d["description"] = p.description;
    out.append(d);
  }
  return out;
}

// ---- systems: the built-in registry and the modules loaded ---------------------

/// Entries of system modules loaded by load_systems (system_module.hpp), in
/// load order; a deque, so the pointers PySystem holds stay valid.
struct LoadedSystems {
  std::deque<SystemInfo> entries;
  std::deque<std::string> origin;                           // module path of entries[i]
  std::map<std::string, std::vector<std::string>> by_path;  // canonical path → names
};

LoadedSystems& loaded_systems() {
  static LoadedSystems l;
  return l;
}

const std::string* loaded_origin(const SystemInfo& s) {
  const LoadedSystems& l = loaded_systems();
  for (std::size_t i = 0; i < l.entries.size(); ++i)
    if (&l.entries[i] == &s) return &l.origin[i];
  return nullptr;
}

/// A system by name: a loaded module's entry, else a built-in one; an
/// unknown name is the registry's InputError with the loaded names added.
const SystemInfo& find_system(const std::string& name) {
  const LoadedSystems& l = loaded_systems();
  for (const auto& s : l.entries)
    if (s.name == name) return s;
  try {
    return nhdiff::mechanics::system_registry().at(name);
  } catch (const InputError& e) {
    if (l.entries.empty()) throw;
    std::string msg = e.what();
    msg += " (loaded:";
    for (const auto& s : l.entries) msg += " " + s.name;
    msg += ")";
    throw InputError(msg);
  }
}

/// nhdiff.load_systems(path): the module's entries join the systems by name.
/// Loading the same file again returns its names; a name taken by a built-in
/// or an already loaded system is an InputError naming both.
std::vector<std::string> load_systems(const std::string& path) {
  LoadedSystems& l = loaded_systems();
  std::error_code ec;
  const std::string key = std::filesystem::weakly_canonical(path, ec).string();
  if (const auto it = l.by_path.find(key); !ec && it != l.by_path.end()) return it->second;
  std::vector<SystemInfo> entries = nhdiff::mechanics::load_system_module(path);
  std::vector<std::string> names;
  for (const auto& s : entries) {
    if (nhdiff::mechanics::system_registry().find(s.name))
      throw InputError("system module '" + path + "': system '" + s.name +
                       "' has the name of a built-in system; rename it");
    for (std::size_t i = 0; i < l.entries.size(); ++i)
      if (l.entries[i].name == s.name)
        throw InputError("system module '" + path + "': system '" + s.name +
                         "' is already loaded from '" + l.origin[i] +
                         "' (give this one another name, or restart Python to replace it)");
    for (const auto& n : names)
      if (n == s.name)
        throw InputError("system module '" + path + "': two entries are named '" + n + "'");
    names.push_back(s.name);
  }
  for (auto& s : entries) {
    l.entries.push_back(std::move(s));
    l.origin.push_back(path);
  }
  l.by_path[ec ? path : key] = names;
  return names;
}

/// The entry as `nhdiff systems --json` prints it, plus "model" (whether
/// metric / reduced_metric / beta / christoffel are available).
py::dict info_dict(const SystemInfo& s) {
  py::dict d;
  d["name"] = s.name;
  d["description"] = s.description;
  d["params"] = param_list(s.params);
  d["coords"] = s.coords;
  d["base"] = s.base;
  d["base_coords"] = s.base_coords;
  d["at_coords"] = s.at_coords;
  d["group"] = s.group;
  d["drift"] = static_cast<bool>(s.drift);
  d["measure"] = static_cast<bool>(s.measure);
  d["capabilities"] = nhdiff::mechanics::capabilities(s);
  d["plan_params"] = param_list(s.plan_params);
  d["model"] = static_cast<bool>(s.model);
  const std::string* from = loaded_origin(s);
  d["module"] = from ? py::object(py::str(*from)) : py::object(py::none());
  return d;
}

/// Keyword arguments → parameter values; a value that is not a real number
/// is a ValueError naming the parameter.
ParamMap to_param_map(const py::dict& kw, const std::string& what) {
  ParamMap out;
  for (auto item : kw) {
    const std::string k = py::str(item.first);
    double v = 0.0;
    try {
      v = py::float_(py::reinterpret_borrow<py::object>(item.second)).cast<double>();
    } catch (const py::error_already_set&) {
      throw InputError(what + " " + k + ": '" + std::string(py::str(item.second)) +
                       "' is not a number");
    }
    out[k] = nhdiff::check_real(what + " " + k, v);  // the command line's rule: finite
  }
  return out;
}

class PySystem {
 public:
  PySystem(const std::string& name, const py::dict& kw)
      : info_(&find_system(name)),
        params_(nhdiff::mechanics::resolve_param_values(*info_, to_param_map(kw, "--param"))) {
    // Validate the parameters now (the systems' own rules, one-line
    // InputErrors) through the first hook that takes parameters only.
    if (info_->model)
      model_ = info_->model(params_);
    else if (info_->simulate)
      (void)info_->simulate(params_, {});
  }

  const SystemInfo& info() const { return *info_; }
  const ParamMap& params() const { return params_; }

  py::array_t<double> drift(const py::object& x, bool from_beta) const {
    if (!info_->drift)
      throw InputError("drift: system '" + info_->name + "' has no drift computation");
    const Points p = to_points(x, static_cast<int>(info_->at_coords.size()), "x");
    return map_points(p, [&](const VecX& q, std::vector<py::ssize_t>& s) {
      const nhdiff::mechanics::DriftResult d = info_->drift(params_, at(q));
      return flat_of(from_beta ? d.b_from_beta : d.b, s);
    });
  }

  py::dict measure(const py::object& x) const {
    if (!info_->measure)
      throw InputError("measure: system '" + info_->name + "' has no measure computation");
    Points p;
    p.single = false;
    if (!x.is_none()) p = to_points(x, static_cast<int>(info_->at_coords.size()), "x");
    std::vector<ParamMap> pts;
    for (const auto& q : p.pts) pts.push_back(at(q));
    const nhdiff::mechanics::MeasureResult r = info_->measure(params_, pts);
    py::dict d;
    d["system"] = info_->name;
    d["verdict"] = r.preserved_measure ? "preserved" : "not preserved";
    d["preserved_measure"] = r.preserved_measure;
    d["beta_closed"] = r.beta_closed;
    d["beta_exact"] = r.beta_exact;
    d["periods"] =
        vec_array(Eigen::Map<const VecX>(r.periods.data(), static_cast<int>(r.periods.size())));
    d["closed_residual"] = r.closed_residual;
    d["div_residual"] = r.div_residual ? num_or_none(*r.div_residual) : py::none();
    d["density"] = r.density;
    if (r.log_density && !pts.empty()) {
      const auto& l = *r.log_density;
      if (p.single)
        d["log_density"] = py::float_(l.at(0));
      else
        d["log_density"] = vec_array(Eigen::Map<const VecX>(l.data(), static_cast<int>(l.size())));
    } else {
      d["log_density"] = py::none();
    }
    return d;
  }

  const nhdiff::mechanics::ChaplyginModel& model(const char* what) const {
    if (!model_)
      throw InputError(std::string(what) + ": system '" + info_->name +
                       "' has no G-Chaplygin model in global coordinates");
    return *model_;
  }

  py::dict as_dict() const {
    py::dict d;
    for (const auto& p : info_->params) d[py::str(p.name)] = params_.at(p.name);
    return d;
  }

 private:
  ParamMap at(const VecX& q) const {
    ParamMap m;
    for (std::size_t i = 0; i < info_->at_coords.size(); ++i)
      m[info_->at_coords[i]] =
          nhdiff::check_real("--at " + info_->at_coords[i], q(static_cast<int>(i)));
    return m;
  }

  const SystemInfo* info_;
  ParamMap params_;
  std::shared_ptr<const nhdiff::mechanics::ChaplyginModel> model_;
};

// ---- built-in metrics (geometry/standard_metrics.hpp) -------------------------

/// A built-in metric with its Levi-Civita objects (geometry/metric.hpp, by
/// automatic differentiation), type-erased once per metric.
struct PyMetric {
  std::string name;
  int dim = 0;
  std::function<MatX(const VecX&)> matrix;
  std::function<nhdiff::Tensor3<double>(const VecX&)> christoffel;
  std::function<nhdiff::Tensor4<double>(const VecX&)> riemann;
  std::function<MatX(const VecX&)> ricci;
  std::function<double(const VecX&)> scalar;
};

template <class M>
PyMetric erase_metric(std::string name, M g) {
  namespace geo = nhdiff::geometry;
  PyMetric m;
  m.name = std::move(name);
  m.dim = g.dim();
  m.matrix = [g](const VecX& q) { return geo::metric_matrix(g, q); };
  m.christoffel = [g](const VecX& q) { return geo::christoffel(g, q); };
  m.riemann = [g](const VecX& q) { return geo::riemann(g, q); };
  m.ricci = [g](const VecX& q) { return geo::ricci(g, q); };
  m.scalar = [g](const VecX& q) { return geo::scalar_curvature(g, q); };
  return m;
}

PyMetric make_metric(const std::string& name, int n) {
  if (name == "euclidean") {
    if (n < 1) throw InputError("metric euclidean: n must be ≥ 1");
    return erase_metric(name, nhdiff::geometry::EuclideanMetric{n});
  }
  // The sphere and hyperbolic charts are 2-dimensional: another n is an
  // error, never silently ignored.
  if ((name == "sphere" || name == "hyperbolic") && n != 2)
    throw InputError("metric " + name + ": n = " + std::to_string(n) +
                     ", but this chart is 2-dimensional (n must be 2)");
  if (name == "sphere") return erase_metric(name, nhdiff::geometry::SphereStereographic{});
  if (name == "hyperbolic") return erase_metric(name, nhdiff::geometry::HyperbolicHalfPlane{});
  throw InputError("unknown metric '" + name + "' (known: euclidean sphere hyperbolic)");
}

// ---- simulate ------------------------------------------------------------------

struct PyResult {
  std::string system, scheme, engine, noise_class;
  py::dict params, start;
  long long paths = 0;
  int steps = 0;
  double t_end = 0, dt = 0;
  unsigned long long seed = 0;
  int threads = 1;
  py::array_t<double> times, grid, mean, stderr_, cov, exploded, exploded_stderr,
      exploded_nonfinite;
  py::array_t<long long> survivors;
  std::vector<std::string> coords;
  py::array_t<double> kept;  ///< (sample_paths, times, coords)
};

template <class T>
T int_arg(const py::object& o, const char* name) {
  if (!py::isinstance<py::int_>(o) || py::isinstance<py::bool_>(o))
    throw InputError(std::string("--") + name + ": expected an integer, got " +
                     std::string(py::str(py::repr(o))));
  try {
    return o.cast<T>();
  } catch (const py::cast_error&) {
    throw InputError(std::string("--") + name + ": " + std::string(py::str(o)) +
                     " is out of range");
  }
}

PyResult simulate(const py::object& system, const py::object& paths, const py::object& steps,
                  const py::object& t_end, const py::object& scheme, const py::object& seed,
                  const py::object& threads, const py::object& times, const py::object& start,
                  const py::object& sample_paths, const py::object& engine, const py::dict& kw) {
  nhdiff::mechanics::SimulateRequest q;
  if (!engine.is_none()) {
    if (!py::isinstance<py::str>(engine))
      throw InputError("--engine: expected 'auto', 'batch' or 'ensemble'");
    q.engine = engine.cast<std::string>();
  }
  if (py::isinstance<PySystem>(system)) {
    const PySystem& s = system.cast<const PySystem&>();
    if (!kw.empty())
      throw InputError(
          "simulate: parameters are given by the system object; pass a name to "
          "give them here");
    q.system = s.info().name;
    q.params = s.params();
  } else if (py::isinstance<py::str>(system)) {
    q.system = system.cast<std::string>();
    q.params =
        nhdiff::mechanics::resolve_param_values(find_system(q.system), to_param_map(kw, "--param"));
  } else {
    throw InputError("simulate: system must be a name or an nhdiff.System");
  }
  const SystemInfo& info = find_system(q.system);
  if (!start.is_none()) {
    if (!py::isinstance<py::dict>(start))
      throw InputError("--start: expected a dict coordinate → value");
    q.start = to_param_map(start.cast<py::dict>(), "--start");
    for (const auto& [k, v] : q.start)
      if (!std::isfinite(v)) throw InputError("--start " + k + ": must be a finite number");
  }
  q.paths = int_arg<long long>(paths, "paths");
  q.steps = int_arg<int>(steps, "steps");
  q.threads = int_arg<int>(threads, "threads");
  q.record_paths = int_arg<long long>(sample_paths, "sample_paths");
  if (q.record_paths < 0) throw InputError("sample_paths must be ≥ 0");
  q.seed = int_arg<unsigned long long>(seed, "seed");
  if (!t_end.is_none()) {
    try {
      q.t_end = t_end.cast<double>();
    } catch (const py::cast_error&) {
      throw InputError("--t-end: expected a number");
    }
    nhdiff::check_positive_real("--t-end", q.t_end);  // NaN would read as "the default"
  }
  if (!scheme.is_none()) q.scheme = scheme.cast<std::string>();
  if (!times.is_none()) {
    const Array a = Array::ensure(times);
    if (!a || a.ndim() > 1) {
      PyErr_Clear();
      throw InputError("--times: expected a number or a sequence of numbers");
    }
    for (py::ssize_t i = 0; i < a.size(); ++i) {
      if (!std::isfinite(a.data()[i])) throw InputError("--times: a time is not a finite number");
      q.times.push_back(a.data()[i]);
    }
    if (q.times.empty()) throw InputError("--times: empty list");
  }
  // Ctrl-C: the engine's calling thread polls this hook while the workers
  // run; it takes the GIL and runs Python's signal handlers.  An exception
  // they raise (KeyboardInterrupt) is kept and re-raised after the run.
  bool interrupted = false;
  py::object err_type, err_value, err_tb;
  q.cancel = [&]() -> bool {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    PyObject *t = nullptr, *v = nullptr, *tb = nullptr;
    PyErr_Fetch(&t, &v, &tb);
    err_type = py::reinterpret_steal<py::object>(t);
    err_value = py::reinterpret_steal<py::object>(v);
    err_tb = py::reinterpret_steal<py::object>(tb);
    interrupted = true;
    return true;
  };
  nhdiff::mechanics::SimulateRun run;
  {
    py::gil_scoped_release nogil;
    try {
      run = nhdiff::mechanics::run_simulation(info, q);
    } catch (const nhdiff::stochastic::Cancelled&) {
      if (!interrupted) throw;
    }
  }
  if (interrupted) {
    PyErr_Restore(err_type.release().ptr(), err_value.release().ptr(), err_tb.release().ptr());
    throw py::error_already_set();
  }
  const auto& r = run.result;
  PyResult out;
  out.system = q.system;
  out.scheme = run.scheme;
  out.engine = run.engine;
  out.noise_class = nhdiff::stochastic::to_string(run.spec.system.noise_class);
  for (const auto& p : info.params) out.params[py::str(p.name)] = q.params.at(p.name);
  for (std::size_t i = 0; i < run.spec.start_coords.size(); ++i)
    out.start[py::str(run.spec.start_coords[i])] = run.spec.start(static_cast<int>(i));
  out.paths = q.paths;
  out.steps = q.steps;
  out.t_end = run.t_end;
  out.dt = run.t_end / q.steps;
  out.seed = q.seed;
  out.threads = r.threads > 0 ? r.threads : q.threads;  // what ran (capped by the blocks)
  out.times = vec_array(Eigen::Map<const VecX>(r.times.data(), static_cast<int>(r.times.size())));
  out.grid = vec_array(Eigen::Map<const VecX>(r.grid.data(), static_cast<int>(r.grid.size())));
  out.mean = mat_array(r.mean);
  out.stderr_ = mat_array(r.stderr_);
  const int nt = static_cast<int>(r.cov.size()), d = static_cast<int>(r.mean.cols());
  out.cov = py::array_t<double>({nt, d, d});
  auto c = out.cov.mutable_unchecked<3>();
  for (int i = 0; i < nt; ++i)
    for (int a = 0; a < d; ++a)
      for (int b = 0; b < d; ++b) c(i, a, b) = r.cov[i](a, b);
  out.exploded = vec_array(r.p_stopped);
  out.exploded_stderr = vec_array(r.p_stopped_stderr);
  out.exploded_nonfinite = vec_array(r.p_nonfinite);
  out.survivors = py::array_t<long long>(static_cast<py::ssize_t>(r.survivors.size()));
  for (std::size_t i = 0; i < r.survivors.size(); ++i)
    out.survivors.mutable_data()[i] = r.survivors[i];
  out.coords = run.spec.coords;
  const int nk = static_cast<int>(r.sample_paths.size());
  out.kept = py::array_t<double>({nk, nt, d});
  auto k = out.kept.mutable_unchecked<3>();
  for (int p = 0; p < nk; ++p)
    for (int i = 0; i < nt; ++i)
      for (int a = 0; a < d; ++a) k(p, i, a) = r.sample_paths[p](i, a);
  return out;
}

// ---- verify --------------------------------------------------------------------

py::list verify(const py::object& filter, bool quick, unsigned long long seed,
                const py::object& system, const py::dict& params) {
  using namespace nhdiff::verify;
  const Registry& reg = Registry::instance();
  // system=NAME: the general claims on NAME (as `nhdiff verify --system`).
  std::optional<SystemUnderTest> sut;
  if (!system.is_none()) {
    const std::string name = system.cast<std::string>();
    const SystemInfo& info = find_system(name);
    SystemModelSource src{name, nullptr, info.base_topology.periods, info.base_topology.box};
    const auto values =
        nhdiff::mechanics::resolve_param_values(info, to_param_map(params, "--param"));
    if (info.model) src.model = info.model(values);
    if (info.nh_model) src.nh_model = info.nh_model(values);
    sut = system_under_test(src);
  } else if (!params.empty()) {
    throw InputError("verify: params are for system=NAME");
  }
  const std::string f = filter.is_none() ? std::string() : filter.cast<std::string>();
  std::regex re;
  try {
    re = std::regex(f.empty() ? std::string(".*") : f);
  } catch (const std::regex_error&) {
    throw InputError("verify: --filter '" + f + "' is not a valid regular expression");
  }
  std::vector<const Claim*> selected;
  for (const auto& c : reg.claims())
    if (f.empty() || std::regex_search(c.id, re)) selected.push_back(&c);
  if (!f.empty() && selected.empty())
    throw InputError("verify: --filter '" + f + "' matches no claim id");
  py::list out;
  for (const Claim* c : selected) {
    Result r;
    double secs = 0;
    const std::string why = sut ? not_run_on_system_reason(*c) : std::string();
    if (why.empty()) {
      py::gil_scoped_release nogil;
      const auto t0 = std::chrono::steady_clock::now();
      r = reg.run(*c, seed, quick, sut ? &*sut : nullptr);
      secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } else {
      r.verdict = Verdict::pending;
      r.detail = why;
    }
    const std::string reason = !why.empty() ? why : r.not_applicable;
    py::dict d;
    if (sut) {
      d["system"] = sut->name;
      d["applies"] = reason.empty() || (!why.empty() && c->general);
      d["reason"] = reason.empty() ? py::object(py::none()) : py::object(py::str(reason));
    }
    d["id"] = c->id;
    d["ref"] = c->ref;
    d["kind"] = to_string(c->kind);
    d["statement"] = c->statement;
    d["verdict"] = sut && !reason.empty() && !(c->general && !why.empty())
                       ? py::object(py::none())
                       : py::object(py::str(to_string(r.verdict)));
    d["residual"] = num_or_none(r.residual);
    d["tolerance"] = num_or_none(r.tolerance);
    d["stderr"] = num_or_none(r.stderr_);
    d["detail"] = r.detail;
    d["carried_by"] =
        r.carried_by.empty() ? py::object(py::none()) : py::object(py::str(r.carried_by));
    py::list subs;
    for (const auto& s : r.subchecks) {
      py::dict sd;
      sd["name"] = s.name;
      sd["basis"] = to_string(s.basis);
      sd["method"] = s.basis == Basis::evidence ? py::object(py::str(to_string(s.method)))
                                                : py::object(py::none());
      sd["residual"] = num_or_none(s.residual);
      sd["tolerance"] = num_or_none(s.tolerance);
      sd["stderr"] = num_or_none(s.stderr_);
      sd["ok"] = s.ok;
      const bool pr = s.basis == Basis::printed;
      sd["reject"] = pr ? num_or_none(s.reject) : py::object(py::none());
      sd["outcome"] = pr ? py::object(py::str(s.rejected ? "rejected"
                                              : s.ok     ? "accepted"
                                                         : "inconclusive"))
                         : py::object(py::none());
      subs.append(sd);
    }
    d["subchecks"] = subs;
    d["seconds"] = secs;
    d["seed"] = c->check ? Registry::claim_seed(seed, c->id) : 0;
    if (c->erratum) {
      py::dict e;
      e["printed"] = c->erratum->printed;
      e["correct"] = c->erratum->correct;
      e["evidence"] = c->erratum->evidence;
      d["erratum"] = e;
    } else {
      d["erratum"] = py::none();
    }
    out.append(d);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(nhdiff, m) {
  m.doc() =
      "nhdiff: geometry of non-holonomic diffusion (Hochgerner & Ratiu), the C++ library's "
      "systems, models, ensembles and claim checks with NumPy arrays.";
  static py::exception<nhdiff::DomainError> domain_error(m, "DomainError", PyExc_ArithmeticError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nhdiff::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const nhdiff::DomainError& e) {
      domain_error(e.what());
    } catch (const nhdiff::stochastic::Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  m.def(
      "systems",
      [] {
        py::list out;
        for (const auto& s : nhdiff::mechanics::system_registry().all()) out.append(info_dict(s));
        for (const auto& s : loaded_systems().entries) out.append(info_dict(s));
        return out;
      },
      "The built-in systems: name, description, params (name, default, description), coords, "
      "base, base_coords, at_coords, group, capabilities, plan_params (as `nhdiff systems "
      "--json`), and model (whether metric/reduced_metric/beta/christoffel exist).");

  py::class_<PySystem>(m, "System",
                       "A built-in system with its parameters; construct with nhdiff.system().")
      .def_property_readonly("name", [](const PySystem& s) { return s.info().name; })
      .def_property_readonly("params", &PySystem::as_dict)
      .def_property_readonly("coords", [](const PySystem& s) { return s.info().coords; })
      .def_property_readonly("base_coords", [](const PySystem& s) { return s.info().base_coords; })
      .def_property_readonly("at_coords", [](const PySystem& s) { return s.info().at_coords; })
      .def_property_readonly(
          "capabilities",
          [](const PySystem& s) { return nhdiff::mechanics::capabilities(s.info()); })
      .def_property_readonly("info", [](const PySystem& s) { return info_dict(s.info()); })
      .def(
          "drift", [](const PySystem& s, const py::object& x) { return s.drift(x, false); },
          py::arg("x"),
          "Drift b (e:AM) at base points x of shape (m,) or (n, m), m = len(at_coords), as "
          "`nhdiff drift`, in the coordinates base_coords.")
      .def(
          "drift_from_beta",
          [](const PySystem& s, const py::object& x) { return s.drift(x, true); }, py::arg("x"),
          "b = μ0⁻¹β (lem:b), computed independently of drift().")
      .def("measure", &PySystem::measure, py::arg("x") = py::none(),
           "Preserved-measure verdict (prop:pm) as `nhdiff measure`: dict with verdict, "
           "beta_closed, beta_exact, periods, density, residuals and log_density at x (None, "
           "shape (m,) → a float, (n, m) → shape (n,)).")
      .def(
          "metric",
          [](const PySystem& s, const py::object& q) {
            const auto& mod = s.model("metric");
            return map_points(to_points(q, mod.dim_q(), "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& sh) {
                                return flat_of(mod.metric(x), sh);
                              });
          },
          py::arg("q"), "Kinetic-energy metric μ on Q at q of shape (n,) or (N, n): (n, n) each.")
      .def(
          "reduced_metric",
          [](const PySystem& s, const py::object& x) {
            const auto& mod = s.model("reduced_metric");
            return map_points(to_points(x, mod.dim_base(), "x"),
                              [&](const VecX& y, std::vector<py::ssize_t>& sh) {
                                return flat_of(mod.reduced_metric_base(y), sh);
                              });
          },
          py::arg("x"), "Reduced metric μ0 on M at x of shape (m,) or (N, m): (m, m) each.")
      .def(
          "beta",
          [](const PySystem& s, const py::object& x) {
            const auto& mod = s.model("beta");
            return map_points(to_points(x, mod.dim_base(), "x"),
                              [&](const VecX& y, std::vector<py::ssize_t>& sh) {
                                return flat_of(mod.beta(y), sh);
                              });
          },
          py::arg("x"), "The one-form β on M (e:beta2) at x of shape (m,) or (N, m).")
      .def(
          "christoffel",
          [](const PySystem& s, const py::object& q) {
            const auto& mod = s.model("christoffel");
            return map_points(to_points(q, mod.dim_q(), "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& sh) {
                                return flat_of(mod.christoffel_q(x), sh);
                              });
          },
          py::arg("q"), "Christoffel symbols of μ on Q: G[i, j, k] = Γ^i_jk, shape (n, n, n) each.")
      .def(
          "reduced_christoffel",
          [](const PySystem& s, const py::object& x) {
            const auto& mod = s.model("reduced_christoffel");
            return map_points(to_points(x, mod.dim_base(), "x"),
                              [&](const VecX& y, std::vector<py::ssize_t>& sh) {
                                return flat_of(mod.christoffel_base(y), sh);
                              });
          },
          py::arg("x"), "Christoffel symbols of μ0 on M: G[i, j, k] = Γ^i_jk.")
      .def("__repr__", [](const PySystem& s) {
        std::ostringstream os;
        os << "nhdiff.system('" << s.info().name << "'";
        for (const auto& p : s.info().params) os << ", " << p.name << "=" << s.params().at(p.name);
        os << ")";
        return os.str();
      });

  py::class_<PyMetric>(m, "Metric",
                       "A built-in metric (geometry/standard_metrics.hpp); nhdiff.metric().")
      .def_readonly("name", &PyMetric::name)
      .def_readonly("dim", &PyMetric::dim)
      .def(
          "matrix",
          [](const PyMetric& g, const py::object& q) {
            return map_points(to_points(q, g.dim, "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& s) {
                                return flat_of(g.matrix(x), s);
                              });
          },
          py::arg("q"), "μ(q), shape (n, n) per point")
      .def(
          "christoffel",
          [](const PyMetric& g, const py::object& q) {
            return map_points(to_points(q, g.dim, "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& s) {
                                return flat_of(g.christoffel(x), s);
                              });
          },
          py::arg("q"), "G[i, j, k] = Γ^i_jk (∇_{∂_j}∂_k = Γ^i_jk ∂_i)")
      .def(
          "riemann",
          [](const PyMetric& g, const py::object& q) {
            return map_points(to_points(q, g.dim, "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& s) {
                                return flat_of(g.riemann(x), s);
                              });
          },
          py::arg("q"), "R[i, j, k, l] = R^i_jkl, R(∂_k, ∂_l)∂_j = R^i_jkl ∂_i")
      .def(
          "ricci",
          [](const PyMetric& g, const py::object& q) {
            return map_points(
                to_points(q, g.dim, "q"),
                [&](const VecX& x, std::vector<py::ssize_t>& s) { return flat_of(g.ricci(x), s); });
          },
          py::arg("q"), "Ric_jl = R^i_lij")
      .def(
          "scalar_curvature",
          [](const PyMetric& g, const py::object& q) {
            return map_points(to_points(q, g.dim, "q"),
                              [&](const VecX& x, std::vector<py::ssize_t>& s) {
                                s = {};
                                return std::vector<double>{g.scalar(x)};
                              });
          },
          py::arg("q"), "μ^jl Ric_jl (2K on a surface); a 0-d array per point");
  m.def("metric", &make_metric, py::arg("name"), py::arg("n") = 2,
        "A built-in metric: 'euclidean' (R^n), 'sphere' (unit S², stereographic chart), "
        "'hyperbolic' (upper half-plane, y > 0).");

  m.def(
      "system", [](const std::string& name, const py::kwargs& kw) { return PySystem(name, kw); },
      py::arg("name"),
      "nhdiff.system(name, **params): a built-in system; unknown names or parameters and "
      "values breaking a system's rules raise ValueError with the command line's message.");

  py::class_<PyResult>(m, "SimulationResult",
                       "Monte Carlo ensemble result; arrays are (times, coords) unless noted.")
      .def_readonly("system", &PyResult::system)
      .def_readonly("scheme", &PyResult::scheme)
      .def_readonly("engine", &PyResult::engine)
      .def_readonly("noise_class", &PyResult::noise_class)
      .def_readonly("params", &PyResult::params)
      .def_readonly("start", &PyResult::start)
      .def_readonly("paths", &PyResult::paths)
      .def_readonly("steps", &PyResult::steps)
      .def_readonly("t_end", &PyResult::t_end)
      .def_readonly("dt", &PyResult::dt)
      .def_readonly("seed", &PyResult::seed)
      .def_readonly("threads", &PyResult::threads)
      .def_readonly("times", &PyResult::times)
      .def_readonly("grid", &PyResult::grid, "the step grid actually used")
      .def_readonly("coords", &PyResult::coords)
      .def_readonly("mean", &PyResult::mean, "means over surviving paths (angles unwrapped)")
      .def_readonly("stderr", &PyResult::stderr_, "standard errors of the means")
      .def_readonly("cov", &PyResult::cov, "covariance matrices, shape (times, coords, coords)")
      .def_readonly("exploded", &PyResult::exploded, "fraction of paths stopped by each time")
      .def_readonly("exploded_stderr", &PyResult::exploded_stderr)
      .def_readonly("exploded_nonfinite", &PyResult::exploded_nonfinite,
                    "of exploded, the fraction stopped because the state turned non-finite (the "
                    "rest left the domain)")
      .def_readonly("survivors", &PyResult::survivors)
      .def(
          "paths_sample",
          [](const PyResult& r, long long k) {
            const long long kept = r.kept.shape(0);
            if (k < 0 || k > kept)
              throw InputError("paths_sample: k = " + std::to_string(k) + " but " +
                               std::to_string(kept) +
                               " paths were kept (simulate(..., sample_paths=N) keeps N)");
            const py::ssize_t nt = r.kept.shape(1), d = r.kept.shape(2);
            py::array_t<double> out({static_cast<py::ssize_t>(k), nt, d});
            std::memcpy(out.mutable_data(), r.kept.data(),
                        sizeof(double) * static_cast<std::size_t>(k * nt * d));
            return out;
          },
          py::arg("k"),
          "The first k kept paths (paths 0..k-1 of the ensemble) at the output times, shape "
          "(k, times, coords); NaN from where a path was stopped.")
      .def("__repr__", [](const PyResult& r) {
        std::ostringstream os;
        os << "<nhdiff.SimulationResult " << r.system << ": " << r.paths << " paths, " << r.steps
           << " steps, scheme " << r.scheme << ", " << r.times.size() << " times>";
        return os.str();
      });

  m.def(
      "simulate",
      [](const py::object& system, const py::object& paths, const py::object& steps,
         const py::object& t_end, const py::object& scheme, const py::object& seed,
         const py::object& threads, const py::object& times, const py::object& start,
         const py::object& sample_paths, const py::object& engine, const py::kwargs& kw) {
        return simulate(system, paths, steps, t_end, scheme, seed, threads, times, start,
                        sample_paths, engine, kw);
      },
      py::arg("system"), py::kw_only(), py::arg("paths") = 10000, py::arg("steps") = 1000,
      py::arg("t_end") = py::none(), py::arg("scheme") = py::none(), py::arg("seed") = 1,
      py::arg("threads") = 1, py::arg("times") = py::none(), py::arg("start") = py::none(),
      py::arg("sample_paths") = 0, py::arg("engine") = py::none(),
      "Monte Carlo ensemble as `nhdiff simulate` (same defaults, bitwise the same numbers); "
      "system is a name (parameters as further keywords) or an nhdiff.System.  The GIL is "
      "released during the run; Ctrl-C stops it (KeyboardInterrupt).  sample_paths=N keeps "
      "paths 0..N-1 for result.paths_sample(k) (on the type-erased engine).  engine= 'auto', "
      "'batch' or 'ensemble' as --engine; result.engine says which ran.");

  m.def("load_systems", &load_systems, py::arg("path"),
        "Load a system module (a shared object built with nhdiff_add_system_module from a "
        "source that defines NHDIFF_SYSTEM_MODULE(...), nhdiff/mechanics/system_module.hpp): "
        "its systems join the built-in ones for system(), systems() and simulate().  Returns "
        "their names; loading the same file again returns them again.  ValueError for a "
        "missing file, a file that is not a module, a module built for another ABI (both "
        "tags in the message) or a name already taken.");
  m.def(
      "build_info",
      [] {
        py::dict d;
        d["abi"] = nhdiff::mechanics::system_module_abi();
        d["version"] = NHDIFF_PY_VERSION;
        d["cxx_compiler"] = NHDIFF_PY_CXX_COMPILER;
        d["build_dir"] = NHDIFF_PY_BUILD_DIR;
        return d;
      },
      "What a system module must match: the ABI tag, the package version, the C++ compiler "
      "the library was built with, and the build directory it came from.");
  m.def(
      "chaplygin_system",
      [](py::args args, py::kwargs kw) {
        return py::module_::import("nhdiff_sympy").attr("chaplygin_system")(*args, **kw);
      },
      "chaplygin_system(coords, metric, connection, generators, params={}, base='plane', "
      "name=None): a G-Chaplygin system from its SymPy description, generated as C++, "
      "compiled against the installed nhdiff package into a system module (cached) and "
      "loaded; returns its System (every method of a built-in one).  See nhdiff_sympy.py.");

  m.def("verify", &verify, py::arg("filter") = py::none(), py::arg("quick") = true,
        py::arg("seed") = 20260101ULL, py::arg("system") = py::none(),
        py::arg("params") = py::dict(),
        "Run the claim checks (as `nhdiff verify`): one dict per claim with id, ref, kind, "
        "statement, verdict, residual, tolerance, stderr, detail, seconds, seed, erratum.  "
        "system=NAME (params={k: v}): the claims that hold for every Chaplygin system run on "
        "NAME (as `nhdiff verify --system`); each dict adds system, applies and reason.");
}
