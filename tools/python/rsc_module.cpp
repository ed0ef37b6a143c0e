// The Python module `rsc` (pybind11): load a scene, load or build its cache,
// plan (the GIL released, so threads plan in parallel), validate, save and
// view plans. Scenes, artefacts and plans are held by shared pointers, so a
// Python object never outlives what it refers to. Paths and configurations
// are numpy arrays (copies). Errors are Python exceptions: rsc.InputError
// (file, line, element, reason), rsc.CacheError (a subclass, with kind).
#include <atomic>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "rsc/cache/cache_error.h"
#include "rsc/geometry/collision.h"
#include "rsc/geometry/start_check.h"
#include "rsc/geometry/file_io.h"
#include "rsc/geometry/scene.h"
#include "rsc/pipeline/pipeline.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/tools/validator.h"
#include "rsc/tools/view.h"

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
  rsc::RscStatus status = rsc::RscStatus::Infeasible;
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
    for (int c = 0; c < dof; ++c) m(static_cast<py::ssize_t>(r), c) = c < path[r].size() ? path[r][c] : 0.0;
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
    throw py::value_error(what + ": not a rigid transform (orthonormal rotation, last row 0 0 0 1)");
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

std::string statusName(rsc::RscStatus s) {
  std::string n = rsc::toString(s);
  for (auto& c : n)
    if (c == '-') c = '_';
  return n;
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
    }
  });

  // --- scene -------------------------------------------------------------------
  py::class_<rsc::Scene, std::shared_ptr<rsc::Scene>>(m, "Scene", "A loaded scene.yaml with its meshes and robot.")
      .def_property_readonly("name", [](const rsc::Scene& s) { return s.name; })
      .def_property_readonly("dir", [](const rsc::Scene& s) { return s.dir; })
      .def_property_readonly("file", [](const rsc::Scene& s) { return s.file; })
      .def_property_readonly("movables", [](const rsc::Scene& s) { return namesOf(s, true); })
      .def_property_readonly("statics", [](const rsc::Scene& s) { return namesOf(s, false); })
      .def_property_readonly("joints", [](const rsc::Scene& s) { return s.robot_model.planningJointNames(); })
      .def_property_readonly("dof", [](const rsc::Scene& s) { return s.robot_model.dof(); })
      .def_property_readonly("start", [](const rsc::Scene& s) { return toArray(s.robot.start); },
                             "the robot's start configuration (numpy, one value per planning joint)")
      .def_property_readonly("goals", [](const rsc::Scene& s) {
        py::list out;
        for (const rsc::GoalSpec& g : s.goals) out.append(py::make_tuple(g.object, toArray(g.X_WO)));
        return out;
      }, "every goal, in scene-file order: a list of (object name, 4x4 numpy goal pose)")
      // A scene has at least one goal (the loader refuses one without), so
      // the one-goal properties of before stay meaningful: the first goal.
      .def_property_readonly("goal_object", [](const rsc::Scene& s) { return s.goals.front().object; },
                             "the first goal's object (goals[0][0]; a one-goal scene's only one)")
      .def_property_readonly("goal_pose", [](const rsc::Scene& s) { return toArray(s.goals.front().X_WO); },
                             "the first goal's pose (goals[0][1], 4x4 numpy)")
      .def("movable_pose", [](const rsc::Scene& s, const std::string& name) {
        const int i = s.movableIndex(name);
        if (i < 0) throw py::key_error("no movable object '" + name + "' in scene '" + s.name + "'");
        return toArray(s.movables[static_cast<size_t>(i)].X_WO);
      }, py::arg("name"), "a movable object's start pose (4x4 numpy)")
      .def("__repr__", [](const rsc::Scene& s) {
        std::ostringstream o;
        o << "<rsc.Scene '" << s.name << "': " << s.movables.size() << " movable, " << s.statics.size()
          << " static, " << s.robot_model.dof() << " joints>";
        return o.str();
      });

  m.def("load_scene", [](const fs::path& dir) {
    py::gil_scoped_release release;
    return std::make_shared<rsc::Scene>(rsc::loadScene(dir));
  }, py::arg("scene_dir"), "Loads SCENE_DIR/scene.yaml (rsc.InputError names the file and line of a problem).");

  // --- artefacts ---------------------------------------------------------------
  py::class_<Artifacts, std::shared_ptr<Artifacts>>(m, "Artifacts", "A scene's preprocessed cache.")
      .def_property_readonly("scene", [](const Artifacts& a) { return std::const_pointer_cast<rsc::Scene>(a.scene); })
      .def_readonly("path", &Artifacts::path)
      .def_readonly("built", &Artifacts::built, "built (and saved) by this call")
      .def_readonly("reason", &Artifacts::reason, "why it was built")
      .def_readonly("seconds", &Artifacts::seconds)
      .def_property_readonly("regions", [](const Artifacts& a) { return a.data->regions.size(); })
      .def_property_readonly("placements", [](const Artifacts& a) {
        py::dict d;
        for (const auto& o : a.data->objects) d[py::str(o.name)] = o.placements.size();
        return d;
      }, "stable placements per movable object")
      .def("__repr__", [](const Artifacts& a) {
        return "<rsc.Artifacts of '" + a.scene->name + "' at " + a.path.string() +
               (a.built ? " (built: " + a.reason + ")>" : " (loaded)>");
      });

  m.def("load_or_build_artifacts",
        [](const std::shared_ptr<rsc::Scene>& scene, const std::optional<fs::path>& cache, const std::string& policy,
           int placements, std::uint64_t seed, bool rejection_sampler) {
          rsc::CachePolicy p;
          if (policy == "build") p = rsc::CachePolicy::kBuildIfNeeded;
          else if (policy == "load") p = rsc::CachePolicy::kLoadOnly;
          else if (policy == "rebuild") p = rsc::CachePolicy::kRebuild;
          else throw py::value_error("policy must be 'build', 'load' or 'rebuild', not '" + policy + "'");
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
        py::arg("scene"), py::arg("cache") = py::none(), py::arg("policy") = "build", py::arg("placements") = 200,
        py::arg("seed") = 1, py::arg("rejection_sampler") = false,
        "The scene's cache (default SCENE_DIR/.rsc-cache/artifacts.rsccache): loaded when current, else built in "
        "this process and saved ('build'); 'load' raises rsc.CacheError instead; 'rebuild' always builds.");

  // --- plans -------------------------------------------------------------------
  py::class_<rsc::PlanStats>(m, "PlanStats", "Seconds per component (the paper's Table I) and counters.")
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
      .def_property_readonly("op", [](const rsc::PlanStep& s) {
        return s.op == rsc::PlanStep::Op::Manipulate ? "manipulate" : "navigate";
      })
      .def_readonly("object", &rsc::PlanStep::object)
      .def_readonly("grasp", &rsc::PlanStep::grasp)
      .def_property_readonly("path", [](const rsc::PlanStep& s) {
        return toArray(s.path, s.path.empty() ? 0 : static_cast<int>(s.path.front().size()));
      }, "waypoints (numpy, one row per waypoint)")
      .def_property_readonly("final_pose", [](const rsc::PlanStep& s) { return toArray(s.final_pose); })
      .def_readonly("approach_from", &rsc::PlanStep::approach_from)
      .def_readonly("retreat_to", &rsc::PlanStep::retreat_to)
      .def("__repr__", [](const rsc::PlanStep& s) {
        return std::string("<rsc.PlanStep ") + (s.op == rsc::PlanStep::Op::Manipulate ? "manipulate '" + s.object + "'"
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
      .def("to_json", [](const rsc::Plan& p, bool reproducible) { return rsc::planToJson(p, {reproducible}); },
           py::arg("reproducible") = false, "the plan file's text; reproducible: 0 for wall-clock timings")
      .def("save", [](const rsc::Plan& p, const fs::path& path, bool reproducible) {
        rsc::writePlan(path, p, {reproducible});
      }, py::arg("path"), py::arg("reproducible") = false, "writes the plan file atomically")
      .def("__repr__", [](const rsc::Plan& p) {
        return "<rsc.Plan of '" + p.scene + "': " + p.status + ", " + std::to_string(p.steps.size()) + " steps>";
      });
  m.def("read_plan", [](const fs::path& path) { return std::make_shared<rsc::Plan>(rsc::readPlan(path)); },
        py::arg("path"));

  py::enum_<rsc::RscStatus>(m, "PlanStatus")
      .value("solved", rsc::RscStatus::Solved)
      .value("time_limit", rsc::RscStatus::TimeLimit)
      .value("infeasible", rsc::RscStatus::Infeasible)
      .value("cancelled", rsc::RscStatus::Cancelled);

  py::class_<PlanResult>(m, "PlanResult")
      .def_readonly("status", &PlanResult::status)
      .def_readonly("message", &PlanResult::message, "what was tried, for a failure")
      .def_readonly("plan", &PlanResult::plan)
      .def_property_readonly("solved", [](const PlanResult& r) { return r.status == rsc::RscStatus::Solved; })
      .def_property_readonly("objects_moved", [](const PlanResult& r) { return r.plan->objects_moved; })
      .def_property_readonly("stats", [](const PlanResult& r) { return r.plan->stats; })
      .def("__repr__", [](const PlanResult& r) {
        return "<rsc.PlanResult " + statusName(r.status) + " in " + std::to_string(r.plan->stats.t_total) + " s>";
      });

  py::class_<CancelToken, std::shared_ptr<CancelToken>>(m, "CancelToken",
                                                         "Pass to plan(cancel=...); cancel() from any thread.")
      .def(py::init<>())
      .def("cancel", [](CancelToken& t) { t.flag = true; })
      .def("reset", [](CancelToken& t) { t.flag = false; })
      .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });

  py::class_<rsc::RscProgress>(m, "Progress")
      .def_readonly("round", &rsc::RscProgress::round)
      .def_readonly("nodes", &rsc::RscProgress::nodes)
      .def_readonly("rrt_calls", &rsc::RscProgress::rrt_calls)
      .def_readonly("elapsed", &rsc::RscProgress::elapsed)
      .def_readonly("time_limit", &rsc::RscProgress::time_limit);

  m.def("plan",
        [](const std::shared_ptr<rsc::Scene>& scene, const std::shared_ptr<Artifacts>& art,
           const std::string& planner, std::uint64_t seed, double time_limit, double padding, int rrt_iterations, bool simplify, bool prefer_free_paths,
           bool discrete_swept_volume, bool approach_prefilter, bool fcl_only, bool feasibility_check,
           const std::shared_ptr<CancelToken>& cancel,
           const std::function<void(const rsc::RscProgress&)>& progress,
           const std::optional<std::vector<std::pair<std::string, py::array_t<double>>>>& goals) {
          if (art->scene.get() != scene.get() && art->scene->file != scene->file)
            throw py::value_error("these artefacts belong to scene '" + art->scene->name + "' (" +
                                  art->scene->file.string() + "), not to '" + scene->name + "'");
          rsc::RscOptions opt;
          opt.planner = planner;
          opt.seed = seed;
          opt.time_limit = time_limit;
          opt.padding = padding;
          opt.rrt_iterations = rrt_iterations;
          opt.simplify = simplify;
          opt.prefer_free_paths = prefer_free_paths;
          opt.discrete_swept_volume = discrete_swept_volume;
          opt.approach_prefilter = approach_prefilter;
          opt.fcl_only = fcl_only;
          if (cancel) opt.cancel = [cancel] { return cancel->flag.load(std::memory_order_relaxed); };
          if (progress)
            opt.progress = [progress](const rsc::RscProgress& p) {
              py::gil_scoped_acquire acquire;
              progress(p);
            };
          // Other goals than the scene's: a request of their own (the start
          // state is checked; the feasibility check is the scene's goals').
          std::optional<rsc::PlanRequest> request;
          if (goals) {
            request = rsc::PlanRequest::fromScene(*scene);
            request->goals.clear();
            for (const auto& [name, pose] : *goals) {
              const int i = scene->movableIndex(name);
              if (i < 0) throw py::value_error("goals: unknown movable object '" + name + "'");
              request->goals.push_back({i, poseFromArray(pose, "goals: the pose of '" + name + "'")});
            }
          }
          rsc::RscResult r;
          {
            py::gil_scoped_release release;
            if (request) {
              rsc::CollisionWorld exact(*scene, 0.0, false, rsc::SelfCollisionUse::kCheckNever);
              rsc::requireCollisionFreeStart(exact);
              r = rsc::planRequest(*scene, *art->data, opt, *request);
            } else {
              r = rsc::planWithChecks(*scene, *art->data, opt, feasibility_check);
            }
          }
          PlanResult out;
          out.status = r.status;
          out.message = r.message;
          out.plan = std::make_shared<rsc::Plan>(std::move(r.plan));
          return out;
        },
        py::arg("scene"), py::arg("artifacts"), py::kw_only(), py::arg("planner") = rsc::kDefaultPlanner,
        py::arg("seed") = 1, py::arg("time_limit") = 30.0,
        py::arg("padding") = 0.01, py::arg("rrt_iterations") = 1000, py::arg("simplify") = true,
        py::arg("prefer_free_paths") = true, py::arg("discrete_swept_volume") = false,
        py::arg("approach_prefilter") = true, py::arg("fcl_only") = false, py::arg("feasibility_check") = true,
        py::arg("cancel") = nullptr, py::arg("progress") = nullptr, py::arg("goals") = py::none(),
        "Plans with RSC, as rsc-plan does (same options, same plan for a seed; planner: one of planners()). "
        "goals=[(object name, 4x4 pose), ...] plans that request instead of the scene's goals (same cache). The GIL is released while "
        "planning. progress(rsc.Progress) is called at the start of every sampling round.");

  m.def("planners", [] { return rsc::plannerNames(); },
        "The planners plan(planner=...) takes (rsc-plan --planner); the default is rsc-buffers.");

  // --- validation and viewing ----------------------------------------------------
  py::class_<rsc::ValidationResult>(m, "ValidationReport")
      .def_readonly("valid", &rsc::ValidationResult::valid)
      .def_readonly("states_checked", &rsc::ValidationResult::states_checked)
      .def_property_readonly("violations", [](const rsc::ValidationResult& r) {
        std::vector<std::string> out;
        for (const auto& v : r.violations) out.push_back(v.rule + ": " + v.message);
        return out;
      })
      .def("__bool__", [](const rsc::ValidationResult& r) { return r.valid; })
      .def("__repr__", [](const rsc::ValidationResult& r) {
        return std::string("<rsc.ValidationReport ") + (r.valid ? "valid" : "INVALID") + ", " +
               std::to_string(r.states_checked) + " states checked>";
      });

  m.def("validate",
        [](const std::shared_ptr<rsc::Scene>& scene, const PlanPtr& plan, double resolution, bool stop_at_first) {
          rsc::ValidateOptions o;
          o.resolution = resolution;
          o.stop_at_first = stop_at_first;
          py::gil_scoped_release release;
          return rsc::validatePlan(*scene, *plan, o);
        },
        py::arg("scene"), py::arg("plan"), py::kw_only(), py::arg("resolution") = 0.002,
        py::arg("stop_at_first") = true, "Replays the plan as rsc-validate does (exact geometry, no padding).");

  m.def("view",
        [](const std::shared_ptr<rsc::Scene>& scene, const PlanPtr& plan, const fs::path& html,
           const std::optional<fs::path>& frames) {
          py::gil_scoped_release release;
          rsc::writeFileAtomically(html, rsc::replayHtml(*scene, *plan, "<python>"));
          if (frames) rsc::writePlanFrames(*scene, *plan, "<python>", *frames);
        },
        py::arg("scene"), py::arg("plan"), py::arg("html"), py::arg("frames") = py::none(),
        "Writes the self-contained HTML replay (and, with frames=DIR, PNG stills of every step).");
}
