// The Python module `rsc` (pybind11): load a scene, load or build its cache,
// plan (the GIL released, so threads plan in parallel), validate, save and
// view plans. Scenes, artefacts and plans are held by shared pointers, so a
// Python object never outlives what it refers to. Paths and configurations
// are numpy arrays (copies). Errors are Python exceptions: rsc.InputError
// (file, line, element, reason), rsc.CacheError (a subclass, with kind); an
// argument of the wrong type (None where a Scene is expected) is a TypeError
// naming it, never a crash; a file-system error an OSError. plan()'s and
// validate()'s keywords are built from the option tables rsc-plan's and
// rsc-validate's command lines come from (options.h, validator.h) and are
// checked by the same code; plan() runs rsc-plan's checked entry point.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "rsc/cache/cache_error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/scene.h"
#include "rsc/pipeline/pipeline.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/options.h"
#include "rsc/planner/planner_registry.h"
#include "rsc/planner/rsc.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/start_check.h"
#include "rsc/validate/validator.h"
#include "rsc/view/view.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using ScenePtr = std::shared_ptr<const rsc::Scene>;
using PlanPtr = std::shared_ptr<rsc::Plan>;

// A scene's cache, loaded or built; the scene it belongs to is kept alive.
struct Artifacts {
  ScenePtr scene;
  std::shared_ptr<const rsc::SceneArtifacts> data;
  fs::path path;
  bool built = false;
  std::string reason;
  double seconds = 0;
};

// Set from any thread (or a signal handler's Python code) to stop a plan()
// in progress: the search polls it without the GIL.
struct CancelToken {
  std::atomic<bool> flag{false};
};

struct PlanResult {
  rsc::PlanStatus status = rsc::PlanStatus::Infeasible;
  std::string message;
  PlanPtr plan;
};

py::array_t<double> toArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  auto m = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) m(i) = v[i];
  return a;
}

py::array_t<double> toArray(const std::vector<Eigen::VectorXd>& path, int dof) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), static_cast<py::ssize_t>(dof)});
  auto m = a.mutable_unchecked<2>();
  for (size_t r = 0; r < path.size(); ++r)
    for (int c = 0; c < dof; ++c)
      m(static_cast<py::ssize_t>(r), c) = c < path[r].size() ? path[r][c] : 0.0;
  return a;
}

// A 4x4 rigid transform from numpy (a rotation block within 1e-6 of
// orthonormal, last row 0 0 0 1); `what` names it in the ValueError.
rsc::Pose poseFromArray(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                        const std::string& what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(what + ": expected a 4x4 pose");
  auto m = a.unchecked<2>();
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m(r, c);
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite() || !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) ||
      R.determinant() < 0 || !M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
    throw py::value_error(what +
                          ": not a rigid transform (orthonormal rotation, last row 0 0 0 1)");
  rsc::Pose X = rsc::Pose::Identity();
  X.linear() = R;
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

py::array_t<double> toArray(const rsc::Pose& X) {
  py::array_t<double> a({4, 4});
  auto m = a.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = X.matrix()(r, c);
  return a;
}

std::vector<std::string> namesOf(const rsc::Scene& s, bool movables) {
  std::vector<std::string> out;
  if (movables)
    for (const auto& o : s.movables) out.push_back(o.name);
  else
    for (const auto& o : s.statics) out.push_back(o.name);
  return out;
}

std::string statusName(rsc::PlanStatus s) {
  std::string n = rsc::toString(s);
  for (auto& c : n)
    if (c == '-') c = '_';
  return n;
}

// --- arguments -------------------------------------------------------------------
// Every argument is taken as a Python object and converted here, so that a
// wrong type is a TypeError that names the function and the argument
// ("plan(): artifacts must be an rsc.Artifacts, not NoneType") instead of
// pybind11's overload listing or a null holder dereferenced.

std::string typeName(py::handle h) { return Py_TYPE(h.ptr())->tp_name; }

[[noreturn]] void wrongType(const std::string& fn, const std::string& arg,
                            const std::string& expected, py::handle h) {
  throw py::type_error(fn + "(): " + arg + " must be " + expected + ", not " + typeName(h));
}

// A value refused: a ValueError (rsc.InputError) naming the argument.
[[noreturn]] void badValue(const std::string& arg, const std::string& problem) {
  throw rsc::InputError("", problem, -1, arg);
}

template <class T>
std::shared_ptr<T> objectArg(py::handle h, const std::string& fn, const std::string& arg,
                             const char* type) {
  if (h.is_none() || !py::isinstance<T>(h)) wrongType(fn, arg, std::string("an rsc.") + type, h);
  std::shared_ptr<T> p = h.cast<std::shared_ptr<T>>();
  if (!p) wrongType(fn, arg, std::string("an rsc.") + type, h);
  return p;
}

// str, bytes or os.PathLike; not empty, no NUL character.
fs::path pathArg(py::handle h, const std::string& fn, const std::string& arg) {
  if (!(py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h) || py::hasattr(h, "__fspath__")))
    wrongType(fn, arg, "a path (str, bytes or os.PathLike)", h);
  const std::string text = py::bytes(py::module_::import("os").attr("fsencode")(h));
  if (text.empty()) badValue(arg, "an empty path");
  if (text.find('\0') != std::string::npos) badValue(arg, "a path with a NUL character");
  return fs::path(text);
}

std::optional<fs::path> optionalPathArg(py::handle h, const std::string& fn,
                                        const std::string& arg) {
  if (h.is_none()) return std::nullopt;
  return pathArg(h, fn, arg);
}

bool isNumpyBool(py::handle h) {
  const std::string t = typeName(h);
  return t == "numpy.bool_" || t == "numpy.bool";
}

bool boolArg(py::handle h, const std::string& fn, const std::string& arg) {
  if (PyBool_Check(h.ptr())) return h.ptr() == Py_True;
  if (isNumpyBool(h)) return PyObject_IsTrue(h.ptr()) == 1;
  wrongType(fn, arg, "True or False", h);
}

std::string strArg(py::handle h, const std::string& fn, const std::string& arg) {
  if (!PyUnicode_Check(h.ptr())) wrongType(fn, arg, "a str", h);
  return h.cast<std::string>();
}

// A Python int (or numpy integer; not a bool, not a float) as an exact integer.
py::int_ integerObject(py::handle h, const std::string& fn, const std::string& arg) {
  if (PyBool_Check(h.ptr()) || isNumpyBool(h) || !PyIndex_Check(h.ptr()))
    wrongType(fn, arg, "an int", h);
  PyObject* i = PyNumber_Index(h.ptr());  // a numpy array of floats has __index__, and raises
  if (!i) {
    PyErr_Clear();
    wrongType(fn, arg, "an int", h);
  }
  return py::reinterpret_steal<py::int_>(i);
}

// An int within [lo, hi]; `bounds` says so in the message.
long long integerArg(py::handle h, const std::string& fn, const std::string& arg, long long lo,
                     long long hi, const std::string& bounds) {
  const py::int_ i = integerObject(h, fn, arg);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || v < lo || v > hi)
    badValue(arg, std::string(py::repr(i)) + " is outside " + bounds);
  return v;
}

std::uint64_t seedArg(py::handle h, const std::string& fn, const std::string& arg) {
  const py::int_ i = integerObject(h, fn, arg);
  const unsigned long long v = PyLong_AsUnsignedLongLong(i.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    // The words of rsc::cli::unsigned64 (the command line's --seed).
    badValue(arg,
             "expected an integer from 0 to 18446744073709551615, got " + std::string(py::repr(i)));
  }
  return v;
}

// A real number: a float, an int (too large for a double: infinite) or an
// object with __float__ (numpy floats); not a bool, not a str.
double realArg(py::handle h, const std::string& fn, const std::string& arg) {
  PyObject* o = h.ptr();
  if (PyBool_Check(o) || isNumpyBool(h)) wrongType(fn, arg, "a real number", h);
  if (PyFloat_Check(o)) return PyFloat_AsDouble(o);
  if (PyIndex_Check(o)) {
    const py::int_ i = integerObject(h, fn, arg);
    const double v = PyLong_AsDouble(i.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      return PyObject_RichCompareBool(i.ptr(), py::int_(0).ptr(), Py_LT) == 1
                 ? -std::numeric_limits<double>::infinity()
                 : std::numeric_limits<double>::infinity();
    }
    return v;
  }
  if (Py_TYPE(o)->tp_as_number && Py_TYPE(o)->tp_as_number->nb_float) {
    const double v = PyFloat_AsDouble(o);
    if (PyErr_Occurred()) throw py::error_already_set();
    return v;
  }
  wrongType(fn, arg, "a real number", h);
}

// One keyword of an option table into `target`: the type checked here (a
// TypeError), the value by the table (a ValueError naming the keyword and
// the bound, the same check and text as the command line's).
template <class O>
void setOption(O& target, const rsc::OptionSpec<O>& spec, py::handle v, const std::string& fn) {
  std::visit(
      [&](auto member) {
        auto& field = target.*member;
        using T = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<T, double>) {
          field = realArg(v, fn, spec.name);
        } else if constexpr (std::is_same_v<T, int>) {
          const py::int_ i = integerObject(v, fn, spec.name);
          int overflow = 0;
          const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
          if (overflow != 0)
            badValue(spec.name,
                     std::string(py::repr(i)) + " is outside " + rsc::integerBounds(spec.bounds));
          if (const std::string p = rsc::integerProblem(x, spec.bounds); !p.empty())
            badValue(spec.name, p);
          field = static_cast<int>(x);
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          field = seedArg(v, fn, spec.name);
        } else if constexpr (std::is_same_v<T, bool>) {
          field = boolArg(v, fn, spec.name);
        } else {
          field = strArg(v, fn, spec.name);
        }
      },
      spec.field);
  if (const std::string p = rsc::optionProblem(spec, target); !p.empty()) badValue(spec.name, p);
}

// Keywords of an option table; `extra` lists the other keywords the function
// takes (handled by the caller), anything else is a TypeError.
template <class O>
O optionsFromKwargs(const py::kwargs& kwargs, const std::vector<rsc::OptionSpec<O>>& table,
                    const std::string& fn, const std::vector<std::string>& extra) {
  O out;
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (std::find(extra.begin(), extra.end(), key) != extra.end()) continue;
    const rsc::OptionSpec<O>* spec = nullptr;
    for (const auto& s : table)
      if (s.flag && key == s.name) spec = &s;
    if (!spec) {
      std::string known;
      for (const auto& s : table)
        if (s.flag) known += (known.empty() ? "" : ", ") + std::string(s.name);
      for (const auto& e : extra) known += ", " + e;
      throw py::type_error(fn + "() got an unexpected keyword argument '" + key +
                           "' (keywords: " + known + ")");
    }
    setOption(out, *spec, item.second, fn);
  }
  return out;
}

// The table's default of a row as a Python value.
template <class O>
const O& defaultOptions() {
  static const O defaults;
  return defaults;
}

template <class O>
py::object defaultOf(const rsc::OptionSpec<O>& spec) {
  return std::visit(
      [&](auto member) -> py::object { return py::cast(defaultOptions<O>().*member); }, spec.field);
}

// plan_options() / validate_options(): the rows with a keyword, as dicts.
template <class O>
py::list describeTable(const std::vector<rsc::OptionSpec<O>>& table) {
  py::list out;
  for (const auto& spec : table) {
    if (!spec.flag) continue;
    py::dict d;
    d["name"] = spec.name;
    d["flag"] = spec.flag;
    d["type"] = rsc::typeOf(spec);
    d["default"] = defaultOf(spec);
    d["bounds"] = rsc::boundsOf(spec);
    d["help"] = spec.help;
    out.append(d);
  }
  return out;
}

// The keyword lines of a docstring: "time_limit=30 (real: finite, > 0 s): ...".
template <class O>
std::string keywordDoc(const std::vector<rsc::OptionSpec<O>>& table) {
  std::string out;
  for (const auto& spec : table) {
    if (!spec.flag) continue;
    out += "\n  " + std::string(spec.name) + "=" + std::string(py::repr(defaultOf(spec))) + " (" +
           rsc::boundsOf(spec) + "; " + spec.flag + "): " + spec.help;
  }
  return out;
}

// Ctrl-C while a plan runs without the GIL: the planner's cancel hook
// (polled with its deadline) takes the GIL at most every 50 ms of planning
// and runs the pending signal handlers (PyErr_CheckSignals: only the main
// thread's do anything); an exception they raise (KeyboardInterrupt)
// cancels the plan and is raised when it returns.
struct SignalWatch {
  std::chrono::steady_clock::time_point next = std::chrono::steady_clock::now();
  std::optional<py::error_already_set> error;

  bool poll() {
    if (error) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now < next) return false;
    next = now + std::chrono::milliseconds(50);
    py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() != 0) error.emplace();
    return error.has_value();
  }
};

// The (object name, 4x4 pose) pairs of plan(goals=...): a request of the scene.
rsc::PlanRequest requestOf(const rsc::Scene& scene, py::handle goals) {
  const std::string fn = "plan";
  if (PyUnicode_Check(goals.ptr()) || PyBytes_Check(goals.ptr()) || !PySequence_Check(goals.ptr()))
    wrongType(fn, "goals", "a list of (object name, 4x4 pose) pairs or None", goals);
  rsc::PlanRequest request = rsc::PlanRequest::fromScene(scene);
  request.goals.clear();
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(goals);
  if (seq.size() == 0) badValue("goals", "an empty list (None plans the scene's own goals)");
  for (size_t k = 0; k < seq.size(); ++k) {
    const py::object item = seq[k];
    const std::string where = "goals[" + std::to_string(k) + "]";
    if (PyUnicode_Check(item.ptr()) || !PySequence_Check(item.ptr()) || py::len(item) != 2)
      wrongType(fn, where, "an (object name, 4x4 pose) pair", item);
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(item);
    const std::string name = strArg(pair[0], fn, where + "[0] (the object name)");
    const int i = scene.movableIndex(name);
    if (i < 0) badValue("goals", "unknown movable object '" + name + "'");
    for (const rsc::PlanGoal& g : request.goals)
      if (g.object == i) badValue("goals", "'" + name + "' has two goals");
    const py::object pose = pair[1];
    auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pose);
    if (!array) {
      PyErr_Clear();
      wrongType(fn, where + "[1] (the pose of '" + name + "')", "a 4x4 array of numbers", pose);
    }
    request.goals.push_back({i, poseFromArray(array, "goals: the pose of '" + name + "'")});
  }
  return request;
}

}  // namespace

PYBIND11_MODULE(_rsc, m) {
  m.doc() = "rsc: manipulation planning among movable obstacles (ResolveSpatialConstraints)";

  // --- errors ------------------------------------------------------------------
  static py::exception<rsc::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<rsc::CacheError> cache_error(m, "CacheError", input_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    auto raise = [](const py::object& type, const rsc::InputError& e, const char* kind) {
      py::object err = type(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line() >= 0 ? py::object(py::int_(e.line())) : py::object(py::none());
      err.attr("element") = e.element();
      err.attr("reason") = e.reason();
      err.attr("kind") = kind ? py::object(py::str(kind)) : py::object(py::none());
      PyErr_SetObject(type.ptr(), err.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rsc::CacheError& e) {
      raise(cache_error, e, rsc::cacheErrorKindName(e.kind()));
    } catch (const rsc::InputError& e) {
      raise(input_error, e, nullptr);
    } catch (const fs::filesystem_error& e) {
      // An OSError of the errno's subclass (PermissionError, ...), with the path.
      py::object err = py::module_::import("builtins")
                           .attr("OSError")(e.code().value(), e.what(), e.path1().string());
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(err.ptr())), err.ptr());
    }
  });

  // --- scene -------------------------------------------------------------------
  py::class_<rsc::Scene, std::shared_ptr<rsc::Scene>>(
      m, "Scene", "A loaded scene.yaml with its meshes and robot.")
      .def_property_readonly("name", [](const rsc::Scene& s) { return s.name; })
      .def_property_readonly("dir", [](const rsc::Scene& s) { return s.dir; })
      .def_property_readonly("file", [](const rsc::Scene& s) { return s.file; })
      .def_property_readonly("movables", [](const rsc::Scene& s) { return namesOf(s, true); })
      .def_property_readonly("statics", [](const rsc::Scene& s) { return namesOf(s, false); })
      .def_property_readonly("joints",
                             [](const rsc::Scene& s) { return s.robot_model.planningJointNames(); })
      .def_property_readonly("dof", [](const rsc::Scene& s) { return s.robot_model.dof(); })
      .def_property_readonly(
          "start", [](const rsc::Scene& s) { return toArray(s.robot.start); },
          "the robot's start configuration (numpy, one value per planning joint)")
      .def_property_readonly(
          "goals",
          [](const rsc::Scene& s) {
            py::list out;
            for (const rsc::GoalSpec& g : s.goals)
              out.append(py::make_tuple(g.object, toArray(g.X_WO)));
            return out;
          },
          "every goal, in scene-file order: a list of (object name, 4x4 numpy goal pose)")
      // A scene has at least one goal (the loader refuses one without), so
      // the one-goal properties of before stay meaningful: the first goal.
      .def_property_readonly(
          "goal_object", [](const rsc::Scene& s) { return s.goals.front().object; },
          "the first goal's object (goals[0][0]; a one-goal scene's only one)")
      .def_property_readonly(
          "goal_pose", [](const rsc::Scene& s) { return toArray(s.goals.front().X_WO); },
          "the first goal's pose (goals[0][1], 4x4 numpy)")
      .def(
          "movable_pose",
          [](const rsc::Scene& s, py::object name_arg) {
            const std::string name = strArg(name_arg, "movable_pose", "name");
            const int i = s.movableIndex(name);
            if (i < 0)
              throw py::key_error("no movable object '" + name + "' in scene '" + s.name + "'");
            return toArray(s.movables[static_cast<size_t>(i)].X_WO);
          },
          py::arg("name"), "a movable object's start pose (4x4 numpy)")
      .def("__repr__", [](const rsc::Scene& s) {
        std::ostringstream o;
        o << "<rsc.Scene '" << s.name << "': " << s.movables.size() << " movable, "
          << s.statics.size() << " static, " << s.robot_model.dof() << " joints>";
        return o.str();
      });

  m.def(
      "load_scene",
      [](py::object dir_arg) {
        const fs::path dir = pathArg(dir_arg, "load_scene", "scene_dir");
        py::gil_scoped_release release;
        return std::make_shared<rsc::Scene>(rsc::loadScene(dir));
      },
      py::arg("scene_dir"),
      "Loads SCENE_DIR/scene.yaml (rsc.InputError names the file and line of a problem).");

  // --- artefacts ---------------------------------------------------------------
  py::class_<Artifacts, std::shared_ptr<Artifacts>>(m, "Artifacts", "A scene's preprocessed cache.")
      .def_property_readonly(
          "scene", [](const Artifacts& a) { return std::const_pointer_cast<rsc::Scene>(a.scene); })
      .def_readonly("path", &Artifacts::path)
      .def_readonly("built", &Artifacts::built, "built (and saved) by this call")
      .def_readonly("reason", &Artifacts::reason, "why it was built")
      .def_readonly("seconds", &Artifacts::seconds)
      .def_property_readonly("regions", [](const Artifacts& a) { return a.data->regions.size(); })
      .def_property_readonly(
          "placements",
          [](const Artifacts& a) {
            py::dict d;
            for (const auto& o : a.data->objects) d[py::str(o.name)] = o.placements.size();
            return d;
          },
          "stable placements per movable object")
      .def("__repr__", [](const Artifacts& a) {
        return "<rsc.Artifacts of '" + a.scene->name + "' at " + a.path.string() +
               (a.built ? " (built: " + a.reason + ")>" : " (loaded)>");
      });

  m.def(
      "load_or_build_artifacts",
      [](py::object scene_arg, py::object cache_arg, py::object policy_arg,
         py::object placements_arg, py::object seed_arg, py::object rejection_arg) {
        const std::string fn = "load_or_build_artifacts";
        const auto scene = objectArg<rsc::Scene>(scene_arg, fn, "scene", "Scene");
        const std::optional<fs::path> cache = optionalPathArg(cache_arg, fn, "cache");
        const std::string policy = strArg(policy_arg, fn, "policy");
        // rsc-preprocess --placements takes any count >= 0 (an int).
        const int placements = static_cast<int>(
            integerArg(placements_arg, fn, "placements", 0, std::numeric_limits<int>::max(),
                       "[0, 2147483647] (placements per object)"));
        const std::uint64_t seed = seedArg(seed_arg, fn, "seed");
        const bool rejection_sampler = boolArg(rejection_arg, fn, "rejection_sampler");
        rsc::CachePolicy p;
        if (policy == "build")
          p = rsc::CachePolicy::kBuildIfNeeded;
        else if (policy == "load")
          p = rsc::CachePolicy::kLoadOnly;
        else if (policy == "rebuild")
          p = rsc::CachePolicy::kRebuild;
        else
          throw py::value_error("policy must be 'build', 'load' or 'rebuild', not '" + policy +
                                "'");
        rsc::PreprocessParams params;
        params.placements_per_object = placements;
        params.seed = seed;
        params.rejection_sampler = rejection_sampler;
        rsc::ArtifactsLoad load;
        {
          py::gil_scoped_release release;
          load = rsc::loadOrBuildArtifacts(*scene, params, cache.value_or(fs::path()), p);
        }
        // Plans on this scene skip the cache's self-collision pairs from now on.
        rsc::useCachedSelfCollision(*scene, load.artifacts);
        auto a = std::make_shared<Artifacts>();
        a->scene = scene;
        a->data = std::make_shared<const rsc::SceneArtifacts>(std::move(load.artifacts));
        a->path = load.path;
        a->built = load.built;
        a->reason = load.reason;
        a->seconds = load.seconds;
        return a;
      },
      py::arg("scene"), py::arg("cache") = py::none(), py::arg("policy") = "build",
      py::arg("placements") = 200, py::arg("seed") = 1, py::arg("rejection_sampler") = false,
      "The scene's cache (default SCENE_DIR/.rsc-cache/artifacts.rsccache): loaded when current, "
      "else built in "
      "this process and saved ('build'); 'load' raises rsc.CacheError instead; 'rebuild' always "
      "builds.");

  // --- plans -------------------------------------------------------------------
  py::class_<rsc::PlanStats>(m, "PlanStats",
                             "Seconds per component (the paper's Table I) and counters.")
      .def_readonly("seed", &rsc::PlanStats::seed)
      .def_readonly("t_total", &rsc::PlanStats::t_total)
      .def_readonly("t_rrt", &rsc::PlanStats::t_rrt)
      .def_readonly("t_sv", &rsc::PlanStats::t_sv)
      .def_readonly("t_place", &rsc::PlanStats::t_place)
      .def_readonly("t_M", &rsc::PlanStats::t_M)
      .def_readonly("t_N", &rsc::PlanStats::t_N)
      .def_readonly("t_grasp", &rsc::PlanStats::t_grasp)
      .def_readonly("rounds", &rsc::PlanStats::rounds)
      .def_readonly("nodes", &rsc::PlanStats::nodes)
      .def_readonly("rrt_calls", &rsc::PlanStats::rrt_calls)
      .def_readonly("rrt_iterations", &rsc::PlanStats::rrt_iterations)
      .def_readonly("collision_checks", &rsc::PlanStats::collision_checks);

  py::class_<rsc::PlanStep>(m, "PlanStep", "A Navigate or Manipulate step: a joint-space path.")
      .def_property_readonly("op",
                             [](const rsc::PlanStep& s) {
                               return s.op == rsc::PlanStep::Op::Manipulate ? "manipulate"
                                                                            : "navigate";
                             })
      .def_readonly("object", &rsc::PlanStep::object)
      .def_readonly("grasp", &rsc::PlanStep::grasp)
      .def_property_readonly(
          "path",
          [](const rsc::PlanStep& s) {
            return toArray(s.path, s.path.empty() ? 0 : static_cast<int>(s.path.front().size()));
          },
          "waypoints (numpy, one row per waypoint)")
      .def_property_readonly("final_pose",
                             [](const rsc::PlanStep& s) { return toArray(s.final_pose); })
      .def_readonly("approach_from", &rsc::PlanStep::approach_from)
      .def_readonly("retreat_to", &rsc::PlanStep::retreat_to)
      .def("__repr__", [](const rsc::PlanStep& s) {
        return std::string("<rsc.PlanStep ") +
               (s.op == rsc::PlanStep::Op::Manipulate ? "manipulate '" + s.object + "'"
                                                      : std::string("navigate")) +
               ", " + std::to_string(s.path.size()) + " waypoints>";
      });

  py::class_<rsc::Plan, PlanPtr>(m, "Plan", "A plan (DESIGN.md plan file).")
      .def_readonly("scene", &rsc::Plan::scene)
      .def_readonly("joints", &rsc::Plan::joints)
      .def_readonly("status", &rsc::Plan::status)
      .def_readonly("steps", &rsc::Plan::steps)
      .def_readonly("objects_moved", &rsc::Plan::objects_moved)
      .def_readonly("stats", &rsc::Plan::stats)
      .def(
          "to_json",
          [](const rsc::Plan& p, py::object reproducible) {
            return rsc::planToJson(p, {boolArg(reproducible, "to_json", "reproducible")});
          },
          py::arg("reproducible") = false,
          "the plan file's text; reproducible: 0 for wall-clock timings")
      .def(
          "save",
          [](const rsc::Plan& p, py::object path, py::object reproducible) {
            rsc::writePlan(pathArg(path, "save", "path"), p,
                           {boolArg(reproducible, "save", "reproducible")});
          },
          py::arg("path"), py::arg("reproducible") = false, "writes the plan file atomically")
      .def("__repr__", [](const rsc::Plan& p) {
        return "<rsc.Plan of '" + p.scene + "': " + p.status + ", " +
               std::to_string(p.steps.size()) + " steps>";
      });
  m.def(
      "read_plan",
      [](py::object path) {
        return std::make_shared<rsc::Plan>(rsc::readPlan(pathArg(path, "read_plan", "path")));
      },
      py::arg("path"));

  py::enum_<rsc::PlanStatus>(m, "PlanStatus")
      .value("solved", rsc::PlanStatus::Solved)
      .value("time_limit", rsc::PlanStatus::TimeLimit)
      .value("infeasible", rsc::PlanStatus::Infeasible)
      .value("cancelled", rsc::PlanStatus::Cancelled)
      .value("effort_limit", rsc::PlanStatus::EffortLimit);

  py::class_<PlanResult>(m, "PlanResult")
      .def_readonly("status", &PlanResult::status)
      .def_readonly("message", &PlanResult::message, "what was tried, for a failure")
      .def_readonly("plan", &PlanResult::plan)
      .def_property_readonly(
          "solved", [](const PlanResult& r) { return r.status == rsc::PlanStatus::Solved; })
      .def_property_readonly("objects_moved",
                             [](const PlanResult& r) { return r.plan->objects_moved; })
      .def_property_readonly("stats", [](const PlanResult& r) { return r.plan->stats; })
      .def("__repr__", [](const PlanResult& r) {
        return "<rsc.PlanResult " + statusName(r.status) + " in " +
               std::to_string(r.plan->stats.t_total) + " s>";
      });

  py::class_<CancelToken, std::shared_ptr<CancelToken>>(
      m, "CancelToken", "Pass to plan(cancel=...); cancel() from any thread.")
      .def(py::init<>())
      .def("cancel", [](CancelToken& t) { t.flag = true; })
      .def("reset", [](CancelToken& t) { t.flag = false; })
      .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });

  py::class_<rsc::PlannerProgress>(m, "Progress")
      .def_readonly("round", &rsc::PlannerProgress::round)
      .def_readonly("nodes", &rsc::PlannerProgress::nodes)
      .def_readonly("rrt_calls", &rsc::PlannerProgress::rrt_calls)
      .def_readonly("elapsed", &rsc::PlannerProgress::elapsed)
      .def_readonly("time_limit", &rsc::PlannerProgress::time_limit);

  // The keywords come from the option table rsc-plan's command line is built
  // from (options.h), checked by the same code; the plan is made by the
  // checked entry point rsc-plan calls (planWithChecks).
  m.def(
      "plan",
      [](py::object scene_arg, py::object art_arg, py::kwargs kwargs) {
        const std::string fn = "plan";
        const auto scene = objectArg<rsc::Scene>(scene_arg, fn, "scene", "Scene");
        const auto art = objectArg<Artifacts>(art_arg, fn, "artifacts", "Artifacts");
        rsc::PlannerOptions opt =
            optionsFromKwargs(kwargs, rsc::planOptionTable(), fn, {"cancel", "progress", "goals"});
        rsc::checkPlanOptions(opt);
        if (art->scene.get() != scene.get() && art->scene->file != scene->file)
          throw py::value_error("these artefacts belong to scene '" + art->scene->name + "' (" +
                                art->scene->file.string() + "), not to '" + scene->name + "'");
        std::shared_ptr<CancelToken> cancel;
        if (kwargs.contains("cancel") && !py::object(kwargs["cancel"]).is_none())
          cancel = objectArg<CancelToken>(kwargs["cancel"], fn, "cancel", "CancelToken");
        std::function<void(const rsc::PlannerProgress&)> progress;
        if (kwargs.contains("progress") && !py::object(kwargs["progress"]).is_none()) {
          const py::object f = kwargs["progress"];
          if (!PyCallable_Check(f.ptr())) wrongType(fn, "progress", "a callable or None", f);
          progress = f.cast<std::function<void(const rsc::PlannerProgress&)>>();
        }
        // Other goals than the scene's: a request of their own.
        rsc::PlanRequest request = rsc::PlanRequest::fromScene(*scene);
        if (kwargs.contains("goals") && !py::object(kwargs["goals"]).is_none())
          request = requestOf(*scene, kwargs["goals"]);

        auto watch = std::make_shared<SignalWatch>();
        opt.cancel = [cancel, watch] {
          if (cancel && cancel->flag.load(std::memory_order_relaxed)) return true;
          return watch->poll();
        };
        if (progress)
          opt.progress = [progress](const rsc::PlannerProgress& p) {
            py::gil_scoped_acquire acquire;
            progress(p);
          };
        rsc::PlanResult r;
        {
          py::gil_scoped_release release;
          rsc::CollisionWorld exact(*scene, 0.0, false, rsc::SelfCollisionUse::kCheckNever);
          rsc::requireCollisionFreeStart(exact);
          r = rsc::planWithChecks(exact, *art->data, opt, request);
        }
        if (watch->error) throw *watch->error;
        PlanResult out;
        out.status = r.status;
        out.message = r.message;
        out.plan = std::make_shared<rsc::Plan>(std::move(r.plan));
        return out;
      },
      py::arg("scene"), py::arg("artifacts"),
      ("plan(scene, artifacts, **keywords): plans as rsc-plan does (the same options, checked "
       "alike; the "
       "same plan for a seed). Keywords (name=default (bounds; rsc-plan's flag): help):" +
       keywordDoc(rsc::planOptionTable()) +
       "\n  cancel=None: an rsc.CancelToken; cancel() from any thread stops the plan (status "
       "cancelled)"
       "\n  progress=None: called with an rsc.Progress at the start of every sampling round"
       "\n  goals=None: [(object name, 4x4 pose), ...] plans that request instead of the scene's "
       "goals "
       "(same cache)\nThe GIL is released while planning; Ctrl-C raises KeyboardInterrupt.")
          .c_str());

  m.def(
      "plan_options", [] { return describeTable(rsc::planOptionTable()); },
      "plan()'s keywords, from the table rsc-plan's options are built from: a list of dicts "
      "(name, flag, type, default, bounds, help).");

  m.def(
      "planners", [] { return rsc::plannerNames(); },
      "The planners plan(planner=...) takes (rsc-plan --planner); the default is rsc-buffers.");

  // --- validation and viewing ----------------------------------------------------
  py::class_<rsc::ValidationResult>(m, "ValidationReport")
      .def_readonly("valid", &rsc::ValidationResult::valid)
      .def_readonly("states_checked", &rsc::ValidationResult::states_checked)
      .def_property_readonly("violations",
                             [](const rsc::ValidationResult& r) {
                               std::vector<std::string> out;
                               for (const auto& v : r.violations)
                                 out.push_back(v.rule + ": " + v.message);
                               return out;
                             })
      .def("__bool__", [](const rsc::ValidationResult& r) { return r.valid; })
      .def("__repr__", [](const rsc::ValidationResult& r) {
        return std::string("<rsc.ValidationReport ") + (r.valid ? "valid" : "INVALID") + ", " +
               std::to_string(r.states_checked) + " states checked>";
      });

  m.def(
      "validate",
      [](py::object scene_arg, py::object plan_arg, py::kwargs kwargs) {
        const auto scene = objectArg<rsc::Scene>(scene_arg, "validate", "scene", "Scene");
        const auto plan = objectArg<rsc::Plan>(plan_arg, "validate", "plan", "Plan");
        const rsc::ValidateOptions o =
            optionsFromKwargs(kwargs, rsc::validateOptionTable(), "validate", {});
        rsc::checkOptions(o, rsc::validateOptionTable());
        py::gil_scoped_release release;
        return rsc::validatePlan(*scene, *plan, o);
      },
      py::arg("scene"), py::arg("plan"),
      ("validate(scene, plan, **keywords): replays the plan as rsc-validate does (exact geometry, "
       "no "
       "padding). Keywords (name=default (bounds; rsc-validate's flag): help):" +
       keywordDoc(rsc::validateOptionTable()))
          .c_str());

  m.def(
      "validate_options", [] { return describeTable(rsc::validateOptionTable()); },
      "validate()'s keywords, from the table rsc-validate's options are built from.");

  m.def(
      "view",
      [](py::object scene_arg, py::object plan_arg, py::object html_arg, py::object frames_arg) {
        const auto scene = objectArg<rsc::Scene>(scene_arg, "view", "scene", "Scene");
        const auto plan = objectArg<rsc::Plan>(plan_arg, "view", "plan", "Plan");
        const fs::path html = pathArg(html_arg, "view", "html");
        const std::optional<fs::path> frames = optionalPathArg(frames_arg, "view", "frames");
        py::gil_scoped_release release;
        rsc::writeFileAtomically(html, rsc::replayHtml(*scene, *plan, "<python>"));
        if (frames) rsc::writePlanFrames(*scene, *plan, "<python>", *frames);
      },
      py::arg("scene"), py::arg("plan"), py::arg("html"), py::arg("frames") = py::none(),
      "Writes the self-contained HTML replay (and, with frames=DIR, PNG stills of every step).");
}
