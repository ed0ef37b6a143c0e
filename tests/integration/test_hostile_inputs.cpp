// Hostile inputs (issue #18, items 1-12): each test runs the programs as
// processes on a small scene in a temporary directory and checks the exit
// code, that the message names the file (or option) and the problem, and that
// no output file is left behind. Every run is under `timeout`, so a test of a
// former hang fails instead of hanging.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"
#include "test_process.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using test::readFile;
using test::RunResult;
using test::shellQuote;

const std::string kPlan = test::program("rsc-plan");
const std::string kPreprocess = test::program("rsc-preprocess");
const std::string kValidate = test::program("rsc-validate");
const std::string kView = test::program("rsc-view");
const std::string kClutter = test::program("rsc-make-clutter");

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Replaces the first occurrence of `from`; fails the test when absent.
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A binary STL of a tetrahedron, one vertex at `far` on x.
std::string tetrahedronStl(float far) {
  const float v[4][3] = {{0, 0, 0}, {far, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string out(80, '\0');
  const std::uint32_t n = 4;
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), 12);
    for (int k : f) out.append(reinterpret_cast<const char*>(v[k]), 12);
    out.append(2, '\0');
  }
  return out;
}

// Everything the directory holds, recursively, for "nothing left behind".
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

class Hostile : public ::testing::Test {
 protected:
  // One toy scene (tests/data/rsc/direct with absolute paths into scenes/),
  // preprocessed, and a plan of it.
  static void SetUpTestSuite() {
    root_ = new fs::path(test::tempDir("hostile"));
    yaml_ = new std::string(readFile(test::dataDir() / "rsc" / "direct" / "scene.yaml"));
    std::string::size_type at;
    while ((at = yaml_->find("../../../../scenes")) != std::string::npos)
      yaml_->replace(at, 18, test::scenesDir().string());
    makeScene("scene", *yaml_);
    RunResult r = run(kPreprocess + " -q " + shellQuote(scene()));
    if (r.code != 0) ADD_FAILURE() << "rsc-preprocess exited " << r.code << ":\n" << r.output;
    r = run(kPlan + " " + shellQuote(scene()) + " -q --seed 1 -o " + shellQuote(plan()));
    if (r.code != 0) ADD_FAILURE() << "rsc-plan exited " << r.code << ":\n" << r.output;
    writeText(viewerJs(), "console.log('viewer');\n");
  }
  static void TearDownTestSuite() {
    const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (suite && suite->Passed()) fs::remove_all(*root_);  // kept for inspection otherwise
    delete root_;
    delete yaml_;
  }

  // Every program run is bounded: a hang becomes exit 124.
  static RunResult run(const std::string& command) {
    return test::run("timeout 120 " + command, *root_);
  }

  static fs::path makeScene(const std::string& name, const std::string& yaml) {
    const fs::path dir = *root_ / name;
    fs::create_directories(dir);
    writeText(dir / "scene.yaml", yaml);
    return dir;
  }
  static fs::path scene() { return *root_ / "scene"; }
  static fs::path plan() { return *root_ / "plan.json"; }
  static fs::path viewerJs() { return *root_ / "viewer.js"; }
  static fs::path scratch(const std::string& name) {
    const fs::path dir = *root_ / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }
  static const std::string& yaml() { return *yaml_; }
  static std::string view(const fs::path& plan_file, const fs::path& html,
                          const std::string& extra = "") {
    return kView + " " + shellQuote(scene()) + " " + shellQuote(plan_file) + " -o " +
           shellQuote(html) + " --viewer-js " + shellQuote(viewerJs()) + extra;
  }

  static fs::path* root_;
  static std::string* yaml_;
};
fs::path* Hostile::root_ = nullptr;
std::string* Hostile::yaml_ = nullptr;

const std::string kBoxMesh = "/planar_cubicle/meshes/box.stl";

// --- 1: non-physical magnitudes never reach Embree --------------------------

TEST_F(Hostile, Item01_VertexPoseAndGraspBeyondOneKilometreAreRefusedByName) {
  const fs::path dir = scratch("far_vertex");
  writeText(dir / "far.stl", tetrahedronStl(1e20f));
  const std::string mesh_yaml =
      replaceOnce(yaml(), test::scenesDir().string() + kBoxMesh, (dir / "far.stl").string());
  const fs::path s1 = makeScene("far_vertex/scene", mesh_yaml);
  RunResult r =
      run(kPreprocess + " -q " + shellQuote(s1) + " --frames " + shellQuote(dir / "frames"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, (dir / "far.stl").string() + ": vertex ")) << r.output;
  EXPECT_TRUE(
      contains(r.output, ": 1e+20 is outside [-1000, 1000] (coordinates are bounded by 1 km)"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "movable[0].mesh")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "frames"));
  // rsc-view --frames reads the same scene.
  r = run(kView + " " + shellQuote(s1) + " " + shellQuote(plan()) + " -o " +
          shellQuote(dir / "v.html") + " --viewer-js " + shellQuote(viewerJs()) + " --frames " +
          shellQuote(dir / "vframes"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "coordinates are bounded by 1 km")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "v.html"));
  EXPECT_FALSE(fs::exists(dir / "vframes"));

  // A movable pose and a grasp at 1e20 m.
  const fs::path s2 = makeScene("far_vertex/pose", replaceOnce(yaml(), "xyz: [0.950, 0.000, 0.051]",
                                                               "xyz: [1e20, 0, 0.051]"));
  r = run(kPreprocess + " -q " + shellQuote(s2));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(
      contains(r.output, "scene.yaml:15: movable[0].pose.xyz[0]: 1e+20 is outside [-1000, 1000]"))
      << r.output;
  const fs::path s3 =
      makeScene("far_vertex/grasp",
                replaceOnce(yaml(), "xyz: [-0.0600, 0.0000, -0.001]", "xyz: [-1e20, 0, 0]"));
  r = run(kPreprocess + " -q " + shellQuote(s3));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "movable[0].grasps[0].xyz[0]: -1e+20 is outside [-1000, 1000]"))
      << r.output;
}

TEST_F(Hostile, Item01_RebuildNamesTheSignalThatKilledThePreprocessor) {
  // rsc-plan runs the rsc-preprocess beside its own executable: here one
  // that aborts.
  const fs::path bin = scratch("signal_bin");
  fs::copy_file(kPlan, bin / "rsc-plan");
  writeText(bin / "rsc-preprocess", "#!/bin/sh\nkill -ABRT $$\n");
  fs::permissions(bin / "rsc-preprocess", fs::perms::owner_all);
  const fs::path s = makeScene("signal_scene", yaml());
  const RunResult r =
      run(shellQuote(bin / "rsc-plan") + " " + shellQuote(s) + " -q --rebuild-cache");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "rsc-preprocess failed (killed by signal 6 (SIGABRT))"))
      << r.output;
}

// --- 3: FIFOs never block ------------------------------------------------------

TEST_F(Hostile, Item03_FifoAsCacheOrPlanIsRefusedWithoutBlocking) {
  const fs::path dir = scratch("fifo");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -q --cache " + shellQuote(fifo));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(
      r.output, fifo.string() + ": cannot read cache: cache file is a FIFO, not a regular file"))
      << r.output;
  r = run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(fifo));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, fifo.string() + ": plan file is a FIFO, not a regular file"))
      << r.output;
  r = run(view(fifo, dir / "out.html"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, fifo.string() + ": plan file is a FIFO, not a regular file"))
      << r.output;
  EXPECT_EQ(listing(dir), std::vector<std::string>{"fifo"});
}

// Outputs that are not regular files are never renamed over: /dev/null (a
// character device) is written in place, as a shell redirection would; a
// FIFO is refused. (As root, a rename over /dev/null had put a plain file
// there, and every later "> /dev/null" of the machine wrote into it.)
TEST_F(Hostile, OutputToDevNullLeavesTheDeviceAndAFifoIsRefused) {
  const auto isDevice = [](const char* p) {
    struct stat st;
    return ::stat(p, &st) == 0 && S_ISCHR(st.st_mode);
  };
  ASSERT_TRUE(isDevice("/dev/null"));
  writeFileAtomically("/dev/null", "{}\n");
  EXPECT_TRUE(isDevice("/dev/null"));
  {
    OutputFiles out;
    out.write("/dev/null", "plan");
    out.commit();
  }
  EXPECT_TRUE(isDevice("/dev/null"));
  EXPECT_EQ(outputFileProblem("/dev/null"), "");
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -q -o /dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(isDevice("/dev/null"));

  const fs::path dir = scratch("fifo_out");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  EXPECT_THROW_MSG(writeFileAtomically(fifo, "x"), InputError, "is a FIFO, not a regular file");
  OutputFiles out;
  EXPECT_THROW_MSG(out.write(fifo, "x"), InputError, "is a FIFO, not a regular file");
  struct stat st;
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(listing(dir), std::vector<std::string>{"fifo"});
}

// --- 5: the validator's work is counted before it is done ---------------------

TEST(HostileUnits, Item05_CheckedStepCount) {
  EXPECT_EQ(checkedStepCount(1.0, 0.3, 100), 4);
  EXPECT_EQ(checkedStepCount(0.0, 0.3, 100), 1);
  EXPECT_EQ(checkedStepCount(-1.0, 0.5, 100), 2);
  EXPECT_EQ(checkedStepCount(1.0, 0.01, 100), 100);
  EXPECT_FALSE(checkedStepCount(1.0, 0.0099, 100));
  EXPECT_FALSE(checkedStepCount(1.0, 1e-300, std::numeric_limits<std::int64_t>::max()));
  EXPECT_FALSE(checkedStepCount(1.0, std::nan(""), 100));
  EXPECT_FALSE(checkedStepCount(std::numeric_limits<double>::infinity(), 1.0, 100));
}

TEST_F(Hostile, Item05_ResolutionBeyondTheWorkCapIsAnInputError) {
  for (const char* res : {"1e-12", "1e-8", "1e-300"}) {
    const RunResult r = run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(plan()) +
                            " --resolution " + res);
    EXPECT_EQ(r.code, 2) << res << "\n" << r.output;
    EXPECT_TRUE(
        contains(r.output, plan().string() + ": --resolution: validating this plan at resolution"))
        << r.output;
    EXPECT_TRUE(contains(r.output, "would check more than 10 million states (the limit)"))
        << r.output;
    EXPECT_FALSE(contains(r.output, "valid (")) << r.output;
  }
  RunResult r =
      run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " --resolution nan");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--resolution: nan is not a finite number")) << r.output;
  // A fine resolution under the cap still checks every state.
  r = run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(plan()) + " --resolution 1e-4");
  EXPECT_EQ(r.code, 0) << r.output;
}

// --- 6, 7: time limit and padding --------------------------------------------

TEST_F(Hostile, Item06_HugeTimeLimitStillSolvesAndNanIsRefused) {
  const fs::path dir = scratch("time_limit");
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -q --seed 1 --time-limit 1e308 -o " +
                    shellQuote(dir / "p.json"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "p.json"));
  for (const char* bad : {"nan", "inf", "-1"}) {
    r = run(kPlan + " " + shellQuote(scene()) + " -q --time-limit " + bad + " -o " +
            shellQuote(dir / "q.json"));
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, "--time-limit")) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "q.json"));
}

TEST_F(Hostile, Item07_PaddingOutOfRangeNamesTheOptionAndTheBound) {
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -q --padding nan");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--padding: nan is not a finite number")) << r.output;
  r = run(kPlan + " " + shellQuote(scene()) + " -q --padding 1e308");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(
      contains(r.output, "--padding: 1e+308 is outside [0, 1] (paddings are bounded by 1 m)"))
      << r.output;
}

// --- 8: numbers in a plan ------------------------------------------------------

TEST_F(Hostile, Item08_PlanNumbersBeyondTheirBoundsNameTheFile) {
  const fs::path dir = scratch("plan_numbers");
  const std::string text = readFile(plan());
  ASSERT_TRUE(contains(text, "\"seed\": 1")) << text;
  const fs::path huge = dir / "huge.json";
  writeText(huge, replaceOnce(text, "\"seed\": 1", "\"seed\": 1e999"));
  for (const std::string& cmd : {kValidate + " " + shellQuote(scene()) + " " + shellQuote(huge),
                                 view(huge, dir / "out.html")}) {
    const RunResult r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, huge.string() + ": number out of range (not a finite double)"))
        << r.output;
    EXPECT_TRUE(contains(r.output, "1e999")) << r.output;
  }
  // A waypoint far outside any joint range.
  const auto at = text.find("\"path\": [");
  ASSERT_NE(at, std::string::npos);
  std::string far = text;
  const auto num = far.find_first_of("-0123456789", at + 9);
  far.replace(num, far.find_first_of(",]", num) - num, "1e300");
  const fs::path far_plan = dir / "far.json";
  writeText(far_plan, far);
  const RunResult r = run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(far_plan));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, far_plan.string() +
                                     ": steps[0].path[0][0]: 1e+300 is outside [-1000, 1000] "
                                     "(joint values are bounded by 1000 (m or rad))"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.html"));
}

// --- 9: seeds --------------------------------------------------------------------

TEST_F(Hostile, Item09_SeedMustBeAnUnsignedSixtyFourBitInteger) {
  const fs::path dir = scratch("seeds");
  const std::string s = shellQuote(scene());
  for (const std::string& program :
       {kPlan + " " + s + " -q",
        kPreprocess + " " + s + " -q --out " + shellQuote(dir / "c.rsccache"),
        kClutter + " " + shellQuote(dir / "clutter") + " --m 4 --k 1"}) {
    for (const char* seed : {"-1", "18446744073709551616", "1e3", "0x10"}) {
      const RunResult r = run(program + " --seed " + seed);
      EXPECT_EQ(r.code, 2) << program << " --seed " << seed << "\n" << r.output;
      EXPECT_TRUE(contains(r.output, "--seed: ")) << r.output;
      EXPECT_TRUE(contains(r.output, seed)) << r.output;
    }
  }
  EXPECT_TRUE(listing(dir).empty());
  // The largest seed is a seed.
  const RunResult r = run(kClutter + " " + shellQuote(dir / "clutter") +
                          " --m 4 --k 1 --seed 18446744073709551615");
  EXPECT_EQ(r.code, 0) << r.output;
}

// --- 10: an empty output name ------------------------------------------------------

TEST_F(Hostile, Item10_EmptyOutputPathIsRefused) {
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -o ''");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--output: empty file name")) << r.output;
  EXPECT_FALSE(contains(r.output, "solved")) << r.output;
  r = run(view(plan(), ""));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--out: empty file name")) << r.output;
  r = run(kPreprocess + " " + shellQuote(scene()) + " -q --report ''");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--report: empty file name")) << r.output;
  // The library refuses it too.
  EXPECT_THROW_MSG(writeFileAtomically("", "x"), InputError, "empty output file name");
}

// --- 11: temp files of a writer killed mid-write -------------------------------------

TEST_F(Hostile, Item11_StaleTempFilesOfDeadProcessesAreRemovedByReaders) {
  // A pid that is certainly gone: a child that has exited and been reaped.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  char host_buf[HOST_NAME_MAX + 1] = {};
  ASSERT_EQ(::gethostname(host_buf, sizeof host_buf - 1), 0);
  std::string host(host_buf);
  for (char& c : host)
    if (c == '/') c = '_';
  const fs::path cache = scene() / ".rsc-cache" / "artifacts.rsccache";
  ASSERT_TRUE(fs::exists(cache));
  const fs::path dead = cache.string() + ".tmp." + host + "." + std::to_string(child) + ".0";
  const fs::path alive = cache.string() + ".tmp." + host + "." + std::to_string(::getpid()) + ".0";
  const fs::path other_host =
      cache.string() + ".tmp.elsewhere-" + host + "." + std::to_string(child) + ".0";
  for (const fs::path& p : {dead, alive, other_host}) writeText(p, std::string(4096, 'x'));

  // rsc-plan finds the cache current and writes nothing, yet cleans up.
  RunResult r = run(kPlan + " " + shellQuote(scene()) + " -q");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dead)) << "a dead process's temp file survived a run that read the cache";
  EXPECT_TRUE(fs::exists(alive)) << "a live process's temp file was removed";
  EXPECT_TRUE(fs::exists(other_host)) << "another host's temp file was removed";
  // rsc-preprocess finding it up to date too.
  writeText(dead, "x");
  r = run(kPreprocess + " " + shellQuote(scene()) + " -q");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dead));
  fs::remove(alive);
  fs::remove(other_host);

  // The writer was killed before any cache existed: the run that finds no
  // cache cleans up as well.
  const fs::path bare = makeScene("no_cache_yet", yaml());
  const fs::path bare_cache = bare / ".rsc-cache" / "artifacts.rsccache";
  fs::create_directories(bare_cache.parent_path());
  const fs::path bare_dead =
      bare_cache.string() + ".tmp." + host + "." + std::to_string(child) + ".3";
  writeText(bare_dead, "x");
  r = run(kPlan + " " + shellQuote(bare) + " -q");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, bare_cache.string() + ": no cache: run rsc-preprocess"))
      << r.output;
  EXPECT_FALSE(fs::exists(bare_dead));
}

// --- 12: outputs of a failing run, errno, non-regular inputs --------------------------

TEST_F(Hostile, Item12_ViewLeavesNoOutputWhenFramesCannotBeWritten) {
  const fs::path dir = scratch("view_frames");
  writeText(dir / "file", "x");
  // The frames folder cannot be made (a file is in the way).
  RunResult r =
      run(view(plan(), dir / "out.html", " --frames " + shellQuote(dir / "file" / "frames")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output,
                       (dir / "file" / "frames").string() + ": cannot create the frames folder: "))
      << r.output;
  EXPECT_EQ(listing(dir), std::vector<std::string>{"file"});

  // A full disk, as a file-size limit (bash: KiB) that the page fits and
  // the first frame does not. The reason is the system's, and no file or
  // folder is left.
  r = run(view(plan(), dir / "out.html"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto kib = fs::file_size(dir / "out.html") / 1024 + 2;
  fs::remove(dir / "out.html");
  r = run("bash -c " + shellQuote("trap '' XFSZ; ulimit -f " + std::to_string(kib) + "; exec " +
                                  view(plan(), dir / "out.html",
                                       " --frames " + shellQuote(dir / "new" / "frames"))));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, (dir / "new" / "frames" / "step_01_start.png").string() +
                                     ": write failed: File too large"))
      << r.output;
  EXPECT_FALSE(contains(r.output, "wrote")) << r.output;
  EXPECT_EQ(listing(dir), std::vector<std::string>{"file"});
}

TEST_F(Hostile, Item12_NonRegularMeshOrPlanIsNamedForWhatItIs) {
  const fs::path dir = scratch("non_regular");
  ASSERT_EQ(::mkfifo((dir / "fifo.stl").c_str(), 0644), 0);
  fs::create_directory(dir / "dir.stl");
  fs::create_symlink("/dev/zero", dir / "zero.stl");
  const struct {
    const char* file;
    const char* says;
  } cases[] = {{"fifo.stl", "is a FIFO, not a regular file"},
               {"dir.stl", "is a directory, not a regular file"},
               {"zero.stl", "is a device, not a regular file"}};
  for (const auto& c : cases) {
    const fs::path s = makeScene(
        std::string("non_regular/") + c.file + "_scene",
        replaceOnce(yaml(), test::scenesDir().string() + kBoxMesh, (dir / c.file).string()));
    const RunResult r = run(kPreprocess + " -q " + shellQuote(s));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(r.output,
                         "movable[0].mesh: mesh file '" + (dir / c.file).string() + "' " + c.says))
        << r.output;
    EXPECT_FALSE(contains(r.output, "does not exist")) << r.output;
  }
  // The loader itself, without the scene's check first.
  EXPECT_THROW_MSG(loadMesh(dir / "fifo.stl"), InputError,
                   "mesh file is a FIFO, not a regular file");
  EXPECT_THROW_MSG(loadMesh(dir / "zero.stl"), InputError,
                   "mesh file is a device, not a regular file");

  // A directory as the plan.
  const RunResult r =
      run(kValidate + " " + shellQuote(scene()) + " " + shellQuote(dir / "dir.stl"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(
      r.output, (dir / "dir.stl").string() + ": plan file is a directory, not a regular file"))
      << r.output;
  EXPECT_FALSE(contains(r.output, "malformed JSON")) << r.output;
}

TEST(HostileUnits, Item01_UrdfNumbersFollowThePolicy) {
  const fs::path dir = test::tempDir("hostile_urdf");
  const auto urdf = [&](const std::string& origin, const std::string& size,
                        const std::string& upper) {
    const fs::path p = dir / "r.urdf";
    writeText(p,
              "<robot name=\"r\"><link name=\"base\"/>\n<link "
              "name=\"l1\"><collision><geometry><box size=\"" +
                  size +
                  "\"/></geometry></collision></link>\n<joint name=\"j1\" type=\"revolute\">"
                  "<parent link=\"base\"/><child link=\"l1\"/><origin xyz=\"" +
                  origin + "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"" + upper +
                  "\" effort=\"1\" velocity=\"1\"/></joint></robot>\n");
    return p;
  };
  EXPECT_NO_THROW(RobotModel::loadUrdf(urdf("0 0 0.1", "0.1 0.1 0.1", "1")));
  EXPECT_THROW_MSG(
      RobotModel::loadUrdf(urdf("1e20 0 0", "0.1 0.1 0.1", "1")), InputError,
      "joint 'j1': <origin xyz>: 1e+20 is outside [-1000, 1000] (coordinates are bounded by 1 km)");
  EXPECT_THROW_MSG(
      RobotModel::loadUrdf(urdf("0 0 0", "0.1 1e5 0.1", "1")), InputError,
      "link 'l1': <box size>: 100000 is outside [0, 1000] (lengths are bounded by 1 km)");
  EXPECT_THROW_MSG(
      RobotModel::loadUrdf(urdf("0 0 0", "0.1 0.1 0.1", "1e9")), InputError,
      "joint 'j1': <limit upper>: 1e+09 is outside [-100, 100] (angles are bounded by 100 rad)");
  fs::remove_all(dir);
}

TEST(HostileUnits, Item12_WriteFailureSaysWhy) {
  const fs::path dir = test::tempDir("hostile_write");
  fs::create_directory(dir / "taken");
  try {
    writeFileAtomically(dir / "taken", "x");
    ADD_FAILURE() << "writing over a directory succeeded";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(
        e.what(),
        (dir / "taken").string() + ": cannot rename the temporary file into place: Is a directory"))
        << e.what();
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"taken"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
