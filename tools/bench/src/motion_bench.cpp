// rsc-bench --motion: MotionBenchMaker problems through rsc's RRT-Connect and
// through plain OMPL RRT-Connect + FCL, every path replayed (motion_bench.h).
#include "rsc/bench/motion_bench.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "rsc/bench/bench.h"
#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/search/search.h"

extern char** environ;

namespace rsc::bench {
namespace {

namespace fs = std::filesystem;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// rsc's wall-clock safety net, in multiples of the time limit.
constexpr double kRscWallFactor = 10.0;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread (seconds): what the planners' times are
// measured in, so that other processes on a shared machine do not count.
double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string scenarioName(std::string folder) {
  const std::string suffix = "_panda";
  if (folder.size() > suffix.size() &&
      folder.compare(folder.size() - suffix.size(), suffix.size(), suffix) == 0)
    folder.erase(folder.size() - suffix.size());
  return folder;
}

const std::vector<std::string>& vampOrder() {
  static const std::vector<std::string> order = {
      "table_pick",     "table_under_pick", "box", "bookshelf_small",
      "bookshelf_tall", "bookshelf_thin",   "cage"};
  return order;
}

// The number NNNN of a file called PREFIXNNNN.yaml, -1 otherwise.
int problemNumber(const fs::path& p, const std::string& prefix) {
  const std::string name = p.filename().string();
  if (p.extension() != ".yaml" || name.rfind(prefix, 0) != 0) return -1;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - 5);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoi(digits);
}

bool hasScenarioFolders(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "scene0001.yaml")) return true;
  return false;
}

// Unpacks the archive into a fresh temporary folder (removed by the destructor).
class Unpacked {
 public:
  explicit Unpacked(const fs::path& archive) {
    std::string templ = (fs::temp_directory_path() / "rsc-mbm-XXXXXX").string();
    if (!mkdtemp(templ.data()))
      throw BenchInputError("cannot make a temporary folder to unpack " + archive.string());
    dir_ = templ;
    std::vector<std::string> args = {"tar", "-xjf", archive.string(), "-C", dir_.string()};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, "tar", nullptr, nullptr, argv.data(), environ) != 0)
      throw BenchInputError("cannot run tar to unpack " + archive.string());
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw BenchInputError(archive.string() +
                            ": tar -xjf failed (a bzip2 tar archive is expected)");
  }
  ~Unpacked() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

// The folder of scenario folders below `dir` (itself, dir/problems, or
// what dir/problems.tar.bz2 unpacks to).
fs::path problemRoot(const fs::path& dir, std::unique_ptr<Unpacked>& unpacked) {
  if (!fs::is_directory(dir)) throw BenchInputError(dir.string() + ": no such folder (--motion)");
  if (hasScenarioFolders(dir)) return dir;
  if (fs::is_directory(dir / "problems") && hasScenarioFolders(dir / "problems"))
    return dir / "problems";
  if (fs::is_regular_file(dir / "problems.tar.bz2")) {
    unpacked = std::make_unique<Unpacked>(dir / "problems.tar.bz2");
    for (const fs::path& p : {unpacked->dir(), unpacked->dir() / "problems"})
      if (hasScenarioFolders(p)) return p;
    throw BenchInputError((dir / "problems.tar.bz2").string() +
                          ": holds no <scenario>/scene0001.yaml");
  }
  throw BenchInputError(
      dir.string() +
      ": no MotionBenchMaker problems (<scenario>/sceneNNNN.yaml + requestNNNN.yaml folders, "
      "a problems/ folder of them, or problems.tar.bz2)");
}

}  // namespace

// --- problems ----------------------------------------------------------------

std::vector<MotionProblemFiles> findMotionProblems(const fs::path& dir,
                                                   const std::vector<std::string>& wanted,
                                                   int per_scenario) {
  std::map<std::string, fs::path> folders;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) folders[scenarioName(e.path().filename().string())] = e.path();
  std::vector<std::string> names;
  for (const auto& s : vampOrder())
    if (folders.count(s)) names.push_back(s);
  for (const auto& [s, p] : folders)
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
  if (!wanted.empty()) {
    std::vector<std::string> chosen;
    for (const auto& w : wanted) {
      const std::string s = scenarioName(w);
      if (!folders.count(s)) {
        std::string found;
        for (const auto& n : names) found += (found.empty() ? "" : ", ") + n;
        throw BenchInputError("--scenarios: no scenario '" + w + "' in " + dir.string() +
                              " (found: " + found + ")");
      }
      if (std::find(chosen.begin(), chosen.end(), s) == chosen.end()) chosen.push_back(s);
    }
    names = chosen;
  }
  std::vector<MotionProblemFiles> out;
  for (const auto& s : names) {
    std::vector<int> numbers;
    for (const auto& e : fs::directory_iterator(folders[s], ec)) {
      const int k = problemNumber(e.path(), "scene");
      if (k >= 0) numbers.push_back(k);
    }
    std::sort(numbers.begin(), numbers.end());
    int taken = 0;
    for (int k : numbers) {
      if (per_scenario > 0 && taken >= per_scenario) break;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%04d.yaml", k);
      const fs::path request = folders[s] / (std::string("request") + buf);
      if (!fs::is_regular_file(request)) continue;  // a scene without its request is no problem
      out.push_back({s, k, folders[s] / (std::string("scene") + buf), request});
      ++taken;
    }
  }
  return out;
}

// --- the FCL baseline checker ------------------------------------------------

struct FclChecker::Impl {
  const RobotModel* robot = nullptr;
  using Object = fcl::CollisionObjectd;
  struct LinkShape {
    int link;
    Pose X_LS;
    std::unique_ptr<Object> object;
  };
  std::vector<LinkShape> shapes;              // every collision shape of every link
  std::vector<std::vector<int>> link_shapes;  // per link, indices into shapes
  std::vector<int> moving_links;              // links some planning joint moves, with shapes
  std::vector<std::pair<int, int>> self_pairs;
  std::vector<std::unique_ptr<Object>> world_objects;
  fcl::DynamicAABBTreeCollisionManagerd world;
  std::vector<Pose> X_WL;
  fcl::CollisionRequestd request{1, false};

  explicit Impl(const MotionProblem& p) : robot(&p.scene.robot_model) {
    std::map<const TriangleMesh*, std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>> bvhs;
    link_shapes.resize(robot->numLinks());
    for (int l = 0; l < robot->numLinks(); ++l) {
      for (const Shape& s : robot->link(l).collision) {
        std::shared_ptr<fcl::CollisionGeometryd> g;
        switch (s.kind) {
          case Shape::Kind::Box:
            g = std::make_shared<fcl::Boxd>(s.box_size);
            break;
          case Shape::Kind::Cylinder:
            g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
            break;
          case Shape::Kind::Sphere:
            g = std::make_shared<fcl::Sphered>(s.radius);
            break;
          case Shape::Kind::Mesh: {
            auto& bvh = bvhs[s.mesh.get()];
            if (!bvh) {
              bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
              std::vector<fcl::Vector3d> v(s.mesh->vertices.begin(), s.mesh->vertices.end());
              std::vector<fcl::Triangle> t;
              for (const auto& tri : s.mesh->triangles) t.emplace_back(tri[0], tri[1], tri[2]);
              bvh->beginModel();
              bvh->addSubModel(v, t);
              bvh->endModel();
              bvh->computeLocalAABB();
            }
            g = bvh;
            break;
          }
        }
        link_shapes[l].push_back(static_cast<int>(shapes.size()));
        shapes.push_back({l, s.X_LS, std::make_unique<Object>(g)});
      }
      // A link no planning joint moves is where it is in every state: the
      // problem's start decides it once (as rsc's world does).
      if (!link_shapes[l].empty() && robot->movedByPlanning(l)) moving_links.push_back(l);
    }
    std::set<std::pair<std::string, std::string>> allowed;
    for (const auto& [a, b] : p.scene.robot.disable_collisions) {
      allowed.emplace(a, b);
      allowed.emplace(b, a);
    }
    for (int a = 0; a < robot->numLinks(); ++a)
      for (int b = a + 1; b < robot->numLinks(); ++b) {
        if (link_shapes[a].empty() || link_shapes[b].empty() || robot->adjacent(a, b)) continue;
        if (!robot->movedByPlanning(a) && !robot->movedByPlanning(b)) continue;
        if (allowed.count({robot->link(a).name, robot->link(b).name})) continue;
        self_pairs.emplace_back(a, b);
      }
    std::vector<Object*> registered;
    for (const WorldPrimitive& w : p.primitives) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (w.kind) {
        case WorldPrimitive::Kind::Box:
          g = std::make_shared<fcl::Boxd>(w.box_size);
          break;
        case WorldPrimitive::Kind::Cylinder:
          g = std::make_shared<fcl::Cylinderd>(w.radius, w.length);
          break;
        case WorldPrimitive::Kind::Sphere:
          g = std::make_shared<fcl::Sphered>(w.radius);
          break;
      }
      world_objects.push_back(std::make_unique<Object>(g, w.X_WP));
      world_objects.back()->computeAABB();
      registered.push_back(world_objects.back().get());
    }
    world.registerObjects(registered);
    world.setup();
  }

  struct Hit {
    const fcl::CollisionRequestd* request;
    bool hit = false;
  };
  static bool callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* h = static_cast<Hit*>(data);
    fcl::CollisionResultd result;
    fcl::collide(a, b, *h->request, result);
    h->hit = result.isCollision();
    return h->hit;
  }

  bool valid(const Eigen::VectorXd& q) {
    robot->forwardKinematics(q, X_WL);
    for (int l : moving_links)
      for (int s : link_shapes[l]) {
        shapes[s].object->setTransform(X_WL[l] * shapes[s].X_LS);
        shapes[s].object->computeAABB();
      }
    Hit hit{&request};
    for (int l : moving_links)
      for (int s : link_shapes[l]) {
        world.collide(shapes[s].object.get(), &hit, &Impl::callback);
        if (hit.hit) return false;
      }
    for (const auto& [a, b] : self_pairs) {
      // Fixed links keep the pose of the last state that set them: set here.
      for (int l : {a, b})
        if (!robot->movedByPlanning(l))
          for (int s : link_shapes[l]) {
            shapes[s].object->setTransform(X_WL[l] * shapes[s].X_LS);
            shapes[s].object->computeAABB();
          }
      for (int sa : link_shapes[a])
        for (int sb : link_shapes[b]) {
          const Object& oa = *shapes[sa].object;
          const Object& ob = *shapes[sb].object;
          if (!oa.getAABB().overlap(ob.getAABB())) continue;
          fcl::CollisionResultd result;
          fcl::collide(&oa, &ob, request, result);
          if (result.isCollision()) return false;
        }
    }
    return true;
  }
};

FclChecker::FclChecker(const MotionProblem& problem) : impl_(std::make_unique<Impl>(problem)) {}
FclChecker::~FclChecker() = default;

bool FclChecker::valid(const Eigen::VectorXd& q) {
  ++checks_;
  if (!timing_) return impl_->valid(q);
  const double t0 = threadSeconds();
  const bool v = impl_->valid(q);
  seconds_ += threadSeconds() - t0;
  return v;
}

// --- shared pieces -------------------------------------------------------------

Eigen::VectorXd leverWeights(const RobotModel& robot) {
  Eigen::VectorXd w = Eigen::VectorXd::Constant(robot.dof(), 1e-3);
  for (const LinkArtifacts& link : computeLinkArtifacts(robot))
    for (int j = 0; j < robot.dof() && j < static_cast<int>(link.lever.size()); ++j)
      w[j] = std::max(w[j], link.lever[j]);
  return w;
}

long long replayPath(const std::vector<Eigen::VectorXd>& path, FclChecker& checker,
                     const Eigen::VectorXd& w, double step) {
  long long states = 0;
  if (path.empty()) return 0;
  ++states;
  if (!checker.valid(path.front())) return -states;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::VectorXd d = path[i] - path[i - 1];
    const double disp = (w.array() * d.array().abs()).sum();
    const int n = std::max(1, static_cast<int>(std::ceil(disp / step)));
    for (int k = 1; k <= n; ++k) {
      ++states;
      if (!checker.valid(path[i - 1] + d * (static_cast<double>(k) / n))) return -states;
    }
  }
  return states;
}

double omplResolution(const RobotModel& robot, const MotionBenchConfig& cfg,
                      const Eigen::VectorXd& w) {
  if (cfg.ompl_resolution > 0) return cfg.ompl_resolution;
  // OMPL checks states at most resolution * extent apart (Euclidean); a
  // Euclidean step h moves any point at most |w|_2 h.
  const double extent = (robot.upperLimits() - robot.lowerLimits()).norm();
  return cfg.check_step / w.norm() / extent;
}

namespace {

PlannerRun planWithRsc(const MotionProblem& p, const SceneArtifacts& art,
                       const MotionBenchConfig& cfg, double& setup_seconds,
                       std::vector<Eigen::VectorXd>& path, std::unique_ptr<SearchContext>& ctx,
                       std::unique_ptr<Workspace>& ws) {
  PlannerOptions opt;
  opt.seed = cfg.seed;
  // rsc stops after rrt_iterations (deterministic); the wall clock is only a
  // safety net, far enough that a loaded machine does not cut a run short.
  const double wall_limit = kRscWallFactor * cfg.time_limit;
  opt.time_limit = wall_limit;
  opt.padding = cfg.padding;
  opt.check_step = cfg.check_step;
  opt.rrt_iterations = cfg.rrt_iterations;
  opt.simplify = cfg.simplify;
  const double t_setup = threadSeconds();
  ctx = std::make_unique<SearchContext>(p.scene, art, opt);
  ws = std::make_unique<Workspace>(*ctx);
  setup_seconds = threadSeconds() - t_setup;
  Primitives prims(*ws);
  PlannerRun run;
  ws->startClock(wall_limit);
  const double t0 = threadSeconds();
  auto result = prims.planTransit(p.start, p.goal, {});
  run.seconds = threadSeconds() - t0;
  run.checks = ws->stats.collision_checks;
  run.solved = result.has_value();
  if (run.solved) {
    path = std::move(*result);
    run.waypoints = static_cast<int>(path.size());
  } else {
    // Say why when an end is in collision (the RRT never started).
    CollisionReport report;
    RobotQuery query;
    query.all_contacts = true;
    if (ws->world.robotInCollision(p.start, query, &report))
      run.failure = "start in collision: " + ws->world.describe(report);
    else if (ws->world.robotInCollision(p.goal, query, &report))
      run.failure = "goal in collision: " + ws->world.describe(report);
    else
      run.failure =
          "no path within " + std::to_string(cfg.rrt_iterations) + " iterations or the time limit";
  }
  return run;
}

PlannerRun planWithOmpl(const MotionProblem& p, const MotionBenchConfig& cfg, double resolution,
                        FclChecker& checker, std::vector<Eigen::VectorXd>& path) {
  const RobotModel& robot = p.scene.robot_model;
  const int n = robot.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (int i = 0; i < n; ++i) {
    bounds.setLow(i, lo[i]);
    bounds.setHigh(i, hi[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  Eigen::VectorXd q(n);
  ss.setStateValidityChecker([&](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < n; ++i) q[i] = v[i];
    return checker.valid(q);
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(resolution);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[i] = p.start[i];
    goal[i] = p.goal[i];
  }
  ss.setStartAndGoalStates(start, goal);
  ss.setup();
  checker.resetCounters();
  checker.setTiming(true);
  PlannerRun run;
  const double t0 = threadSeconds();
  // The limit counts this thread's CPU time, as the reported times do.
  const ob::PlannerStatus status = ss.solve(
      ob::PlannerTerminationCondition([&] { return threadSeconds() - t0 >= cfg.time_limit; }));
  run.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (run.solved && cfg.simplify) ss.simplifySolution();
  run.seconds = threadSeconds() - t0;
  checker.setTiming(false);
  run.checks = checker.checks();
  run.check_seconds = checker.seconds();
  if (run.solved) {
    for (const ob::State* s : ss.getSolutionPath().getStates()) {
      const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
      path.emplace_back(Eigen::Map<const Eigen::VectorXd>(v, n));
    }
    run.waypoints = static_cast<int>(path.size());
  } else {
    run.failure = !checker.valid(p.start)  ? "start in collision"
                  : !checker.valid(p.goal) ? "goal in collision"
                                           : status.asString();
  }
  return run;
}

void replay(PlannerRun& run, const std::vector<Eigen::VectorXd>& path, FclChecker& checker,
            const Eigen::VectorXd& w, const MotionBenchConfig& cfg) {
  if (!run.solved) return;
  const long long states = replayPath(path, checker, w, cfg.validate_step);
  run.replay_states = std::llabs(states);
  run.valid = states > 0;
  if (!run.valid)
    run.failure = "invalid path (collision at replayed state " + std::to_string(-states) + ")";
}

}  // namespace

MotionRecord runMotionProblem(const MotionProblem& p, const MotionBenchConfig& cfg,
                              const Eigen::VectorXd& w, double resolution, CheckSample* sample) {
  MotionRecord rec;
  rec.statics = static_cast<int>(p.scene.statics.size());
  rec.notes = p.notes;
  SceneArtifacts art;
  art.links = computeLinkArtifacts(p.scene.robot_model);
  FclChecker checker(p);

  std::vector<Eigen::VectorXd> rsc_path, ompl_path;
  std::unique_ptr<SearchContext> ctx;
  std::unique_ptr<Workspace> ws;
  rec.rsc = planWithRsc(p, art, cfg, rec.rsc_setup_seconds, rsc_path, ctx, ws);
  replay(rec.rsc, rsc_path, checker, w, cfg);
  rec.ompl = planWithOmpl(p, cfg, resolution, checker, ompl_path);
  replay(rec.ompl, ompl_path, checker, w, cfg);

  if (sample && cfg.check_samples > 0) {
    // Uniform states within the limits, the same for both checkers.
    const RobotModel& robot = p.scene.robot_model;
    std::mt19937_64 rng(cfg.seed * 1000003ULL + static_cast<std::uint64_t>(rec.statics));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
    std::vector<Eigen::VectorXd> states(cfg.check_samples, Eigen::VectorXd(robot.dof()));
    for (auto& q : states)
      for (int i = 0; i < robot.dof(); ++i) q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    std::vector<char> a(states.size()), b(states.size());
    const RobotQuery query;
    std::vector<Pose> X_WL;
    double t0 = threadSeconds();
    for (std::size_t i = 0; i < states.size(); ++i) {
      robot.forwardKinematics(states[i], X_WL);
      a[i] = !ws->world.robotInCollision(X_WL, query);
    }
    sample->rsc_seconds += threadSeconds() - t0;
    t0 = threadSeconds();
    for (std::size_t i = 0; i < states.size(); ++i) b[i] = checker.valid(states[i]);
    sample->fcl_seconds += threadSeconds() - t0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      sample->rsc_colliding += !a[i];
      sample->fcl_colliding += !b[i];
      sample->disagreements += a[i] != b[i];
    }
    sample->states += static_cast<long long>(states.size());
  }
  return rec;
}

MotionBenchResults runMotionBench(const MotionBenchConfig& cfg) {
  MotionBenchResults res;
  res.config = cfg;
  res.started = utcNow();
  res.cpu = cpuModel();
  res.load_start = loadAverage();
  const auto t_run = Clock::now();
  // OMPL's own generators (RRTConnect's, the simplifier's, GNAT's) all
  // derive from one process seed, set before any exists.
  ompl::RNG::setSeed(cfg.seed);
  ompl::msg::noOutputHandler();

  std::unique_ptr<Unpacked> unpacked;
  const fs::path root = problemRoot(cfg.problems_dir, unpacked);
  const std::vector<MotionProblemFiles> files =
      findMotionProblems(root, cfg.scenarios, cfg.problems);
  if (files.empty()) throw BenchInputError(root.string() + ": no problems selected");

  RobotModel robot;
  try {
    robot = RobotModel::loadUrdf(cfg.robot_urdf);
    robot.setEndEffector(cfg.end_effector);
  } catch (const InputError& e) {
    throw BenchInputError(std::string("--robot: ") + e.what());
  }
  const Eigen::VectorXd w = leverWeights(robot);
  res.ompl_resolution = omplResolution(robot, cfg, w);

  std::set<std::string> notes_said;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const MotionProblemFiles& f = files[i];
    if (res.scenarios.empty() || res.scenarios.back() != f.scenario)
      res.scenarios.push_back(f.scenario);
    MotionProblem problem;
    try {
      char name[64];
      std::snprintf(name, sizeof name, "%s/%04d", f.scenario.c_str(), f.index);
      problem = makeMotionProblem(readPlanningScene(f.scene), readMotionPlanRequest(f.request),
                                  robot, cfg.robot_urdf, name);
    } catch (const InputError& e) {
      throw BenchInputError(e.what());
    }
    MotionRecord rec =
        runMotionProblem(problem, cfg, w, res.ompl_resolution, &res.samples[f.scenario]);
    rec.scenario = f.scenario;
    rec.index = f.index;
    if (!cfg.quiet) {
      for (const auto& n : rec.notes)
        if (notes_said.insert(n).second)
          std::fprintf(stderr, "rsc-bench: note: %s (and so in every such problem)\n", n.c_str());
      std::fprintf(
          stderr, "[%zu/%zu] %s: rsc %s %.2f ms, %lld checks; ompl %s %.2f ms, %lld checks\n",
          i + 1, files.size(), problem.name.c_str(), rec.rsc.valid ? "ok" : rec.rsc.failure.c_str(),
          rec.rsc.seconds * 1e3, rec.rsc.checks, rec.ompl.valid ? "ok" : rec.ompl.failure.c_str(),
          rec.ompl.seconds * 1e3, rec.ompl.checks);
    }
    res.records.push_back(std::move(rec));
  }
  res.wall_seconds = secondsSince(t_run);
  res.load_end = loadAverage();
  return res;
}

// --- outputs -------------------------------------------------------------------

namespace {

struct PlannerSummary {
  int problems = 0, solved = 0, valid = 0;
  Distribution time;  // over valid runs, seconds
  double checks_per_second = 0;
  double mean_checks = 0;
  double check_fraction = -1;
};

PlannerSummary summarizeRuns(const std::vector<const PlannerRun*>& runs) {
  PlannerSummary s;
  std::vector<double> t;
  double secs = 0, check_secs = 0;
  long long checks = 0;
  bool timed = true;
  for (const PlannerRun* r : runs) {
    ++s.problems;
    s.solved += r->solved;
    s.valid += r->valid;
    if (r->valid) t.push_back(r->seconds);
    secs += r->seconds;
    checks += r->checks;
    if (r->check_seconds < 0) timed = false;
    check_secs += std::max(0.0, r->check_seconds);
  }
  s.time = distribution(t);
  s.checks_per_second = secs > 0 ? static_cast<double>(checks) / secs : 0;
  s.mean_checks = s.problems ? static_cast<double>(checks) / s.problems : 0;
  if (timed && secs > 0) s.check_fraction = check_secs / secs;
  return s;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string ms(double seconds) {
  const double m = seconds * 1e3;
  return fmt(m < 10 ? "%.2f" : (m < 100 ? "%.1f" : "%.0f"), m);
}

std::string rate(double per_second) {
  if (per_second >= 1e6) return fmt("%.2f M", per_second / 1e6);
  if (per_second >= 1e3) return fmt("%.0f k", per_second / 1e3);
  return fmt("%.0f", per_second);
}

std::string pct(int a, int b) { return b ? fmt("%.0f%%", 100.0 * a / b) : "–"; }

}  // namespace

std::string motionToMarkdown(const MotionBenchResults& r) {
  const MotionBenchConfig& c = r.config;
  std::ostringstream md;
  md << "- Started " << r.started << ", " << fmt("%.0f", r.wall_seconds)
     << " s wall for the whole run, one thread; CPU: " << r.cpu << "; 1-min load average "
     << fmt("%.1f", r.load_start) << " at the start, " << fmt("%.1f", r.load_end)
     << " at the end. Times are the planning thread's CPU time (CLOCK_THREAD_CPUTIME_ID), not wall "
        "time.\n";
  md << "- Command: `" << r.command << "`\n";
  md << "- rsc: `Primitives::planTransit` (RSC's Navigate: multi-goal RRT-Connect over OMPL, "
        "shortcutting "
     << (c.simplify ? "on" : "off") << ") in the planner's collision world at padding " << c.padding
     << " m, check step " << c.check_step << " m (lever-arm bound), " << c.rrt_iterations
     << " RRT iterations, seed " << c.seed << "; boxes exact, cylinders as the circumscribed "
     << kCylinderSegments << "-gon prism.\n";
  md << "- OMPL baseline: `ompl::geometric::RRTConnect` through `SimpleSetup` on a "
        "`RealVectorStateSpace`, "
     << "default range, state validity checking resolution " << fmt("%.5f", r.ompl_resolution)
     << " of the extent (the same worst-case displacement between checks as rsc's check step)"
     << (c.simplify ? ", `simplifySolution()` included in its time" : "")
     << "; validity by FCL (Panda collision meshes as OBBRSS BVHs, a dynamic AABB tree of the "
        "exact boxes and "
        "cylinders, self-collision of the pairs the problem's matrix does not allow).\n";
  md << "- Limits per problem: rsc " << c.rrt_iterations
     << " RRT iterations (a wall-clock safety net of " << kRscWallFactor * c.time_limit
     << " s never fired unless a failure says so), OMPL " << c.time_limit
     << " s of CPU time. Every path of both is replayed by the FCL "
     << "checker with at most " << c.validate_step * 1e3
     << " mm of any robot point's motion between states; an invalid path counts as unsolved. Times "
        "are over the "
        "valid runs; checks/s is every planning check over the planning time (failures "
        "included).\n\n";

  md << "| scenario | problems | rsc solved | rsc median ms | rsc p95 ms | rsc checks/s | OMPL+FCL "
        "solved | OMPL median ms "
        "| OMPL p95 ms | OMPL checks/s | OMPL time in checks | median ratio OMPL / rsc |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const std::vector<const MotionRecord*>& recs) {
    std::vector<const PlannerRun*> a, b;
    int invalid_a = 0, invalid_b = 0;
    for (const MotionRecord* m : recs) {
      a.push_back(&m->rsc);
      b.push_back(&m->ompl);
      invalid_a += m->rsc.solved && !m->rsc.valid;
      invalid_b += m->ompl.solved && !m->ompl.valid;
    }
    const PlannerSummary sa = summarizeRuns(a), sb = summarizeRuns(b);
    auto solved = [](const PlannerSummary& s, int invalid) {
      std::string out = pct(s.valid, s.problems);
      if (invalid) out += " (" + std::to_string(invalid) + " invalid)";
      return out;
    };
    md << "| " << name << " | " << sa.problems << " | " << solved(sa, invalid_a) << " | "
       << (sa.time.n ? ms(sa.time.median) : "–") << " | " << (sa.time.n ? ms(sa.time.p95) : "–")
       << " | " << rate(sa.checks_per_second) << " | " << solved(sb, invalid_b) << " | "
       << (sb.time.n ? ms(sb.time.median) : "–") << " | " << (sb.time.n ? ms(sb.time.p95) : "–")
       << " | " << rate(sb.checks_per_second) << " | "
       << (sb.check_fraction >= 0 ? fmt("%.0f%%", 100 * sb.check_fraction) : "–") << " | "
       << (sa.time.n && sb.time.n ? fmt("%.2f×", sb.time.median / sa.time.median) : "–") << " |\n";
  };
  std::vector<const MotionRecord*> all;
  for (const auto& s : r.scenarios) {
    std::vector<const MotionRecord*> recs;
    for (const auto& m : r.records)
      if (m.scenario == s) recs.push_back(&m);
    all.insert(all.end(), recs.begin(), recs.end());
    row(s, recs);
  }
  if (r.scenarios.size() > 1) row("**all**", all);

  bool any_sample = false;
  for (const auto& [s, smp] : r.samples) any_sample |= smp.states > 0;
  if (any_sample) {
    md << "\nOne check in isolation: " << c.check_samples
       << " states per problem drawn uniformly within the joint limits (seeded), forward "
          "kinematics included, "
          "each checker on the same states.\n\n";
    md << "| scenario | states | in collision (FCL) | rsc µs/check | FCL µs/check | rsc checks/s | "
          "FCL checks/s | "
          "disagreements |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
    CheckSample total;
    auto srow = [&](const std::string& name, const CheckSample& x) {
      md << "| " << name << " | " << x.states << " | "
         << fmt("%.0f%%", 100.0 * x.fcl_colliding / std::max(1LL, x.states)) << " | "
         << fmt("%.2f", 1e6 * x.rsc_seconds / std::max(1LL, x.states)) << " | "
         << fmt("%.2f", 1e6 * x.fcl_seconds / std::max(1LL, x.states)) << " | "
         << rate(x.rsc_seconds > 0 ? x.states / x.rsc_seconds : 0) << " | "
         << rate(x.fcl_seconds > 0 ? x.states / x.fcl_seconds : 0) << " | " << x.disagreements
         << " |\n";
    };
    for (const auto& s : r.scenarios) {
      const auto it = r.samples.find(s);
      if (it == r.samples.end()) continue;
      srow(s, it->second);
      total.states += it->second.states;
      total.rsc_seconds += it->second.rsc_seconds;
      total.fcl_seconds += it->second.fcl_seconds;
      total.rsc_colliding += it->second.rsc_colliding;
      total.fcl_colliding += it->second.fcl_colliding;
      total.disagreements += it->second.disagreements;
    }
    if (r.scenarios.size() > 1) srow("**all**", total);
  }
  std::vector<std::string> failures;
  for (const auto& m : r.records) {
    char name[64];
    std::snprintf(name, sizeof name, "%s/%04d", m.scenario.c_str(), m.index);
    if (!m.rsc.valid) failures.push_back(std::string(name) + " rsc: " + m.rsc.failure);
    if (!m.ompl.valid) failures.push_back(std::string(name) + " OMPL: " + m.ompl.failure);
  }
  if (!failures.empty()) {
    md << "\nUnsolved or invalid:\n\n";
    for (std::size_t i = 0; i < failures.size() && i < 40; ++i) md << "- " << failures[i] << "\n";
    if (failures.size() > 40)
      md << "- ... and " << failures.size() - 40 << " more (see the JSON)\n";
  }
  return md.str();
}

std::string motionToJson(const MotionBenchResults& r) {
  using nlohmann::json;
  const MotionBenchConfig& c = r.config;
  auto run = [](const PlannerRun& p) {
    return json{{"solved", p.solved},
                {"valid", p.valid},
                {"seconds", p.seconds},
                {"checks", p.checks},
                {"check_seconds", p.check_seconds},
                {"waypoints", p.waypoints},
                {"replay_states", p.replay_states},
                {"failure", p.failure}};
  };
  json j;
  j["command"] = r.command;
  j["started"] = r.started;
  j["wall_seconds"] = r.wall_seconds;
  j["cpu"] = r.cpu;
  j["load_start"] = r.load_start;
  j["load_end"] = r.load_end;
  j["config"] = {{"problems_dir", c.problems_dir.string()},
                 {"robot_urdf", c.robot_urdf.string()},
                 {"seed", c.seed},
                 {"time_limit", c.time_limit},
                 {"padding", c.padding},
                 {"check_step", c.check_step},
                 {"rrt_iterations", c.rrt_iterations},
                 {"simplify", c.simplify},
                 {"ompl_resolution", r.ompl_resolution},
                 {"validate_step", c.validate_step},
                 {"check_samples", c.check_samples}};
  j["records"] = json::array();
  for (const auto& m : r.records)
    j["records"].push_back({{"scenario", m.scenario},
                            {"index", m.index},
                            {"statics", m.statics},
                            {"rsc_setup_seconds", m.rsc_setup_seconds},
                            {"rsc", run(m.rsc)},
                            {"ompl", run(m.ompl)},
                            {"notes", m.notes}});
  j["check_samples"] = json::object();
  for (const auto& [s, x] : r.samples)
    j["check_samples"][s] = {{"states", x.states},
                             {"rsc_seconds", x.rsc_seconds},
                             {"fcl_seconds", x.fcl_seconds},
                             {"rsc_colliding", x.rsc_colliding},
                             {"fcl_colliding", x.fcl_colliding},
                             {"disagreements", x.disagreements}};
  return j.dump(1) + "\n";
}

}  // namespace rsc::bench
