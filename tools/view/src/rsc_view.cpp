// rsc-view SCENE_DIR PLAN -o FILE.html [--frames DIR [--view overview|step]
// [--sheet [--sheet-width W]]] [--size WxH]: a self-contained HTML replay of
// a plan (three.js inlined; opens offline), and optionally PNG key frames at
// the start and end of every step and a contact sheet of them.
// Exit codes: 0 success, 2 bad input or usage, 1 internal error.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/view/view.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{
      "Replay a plan: writes one HTML file that opens offline in any browser (robot, objects,\n"
      "play/pause, time scrubber, step list, swept volume of the current step, placements), and\n"
      "with --frames PNG still frames at the start and end of every step (Embree, CPU).\n"
      "Exit codes: 0 success, 2 bad input or usage, 1 internal error."};
  std::string scene_dir, plan_path, out_path, frames_dir, size = "960x720", viewer_js;
  std::string view = "step";
  bool quiet = false, sheet = false;
  int sheet_width = 1200;
  app.add_option("SCENE_DIR", scene_dir, "scene directory (with scene.yaml)")->required();
  app.add_option("PLAN", plan_path, "plan file (rsc-plan -o)")->required();
  app.add_option("-o,--out", out_path, "HTML file to write")
      ->required()
      ->check(rsc::cli::nonEmptyPath());
  app.add_option("--frames", frames_dir, "also write PNG key frames into this folder")
      ->check(rsc::cli::nonEmptyPath());
  app.add_option("--size", size, "key frame size WxH")->capture_default_str();
  app.add_option(
         "--view", view,
         "key frames' camera: 'step' frames each step's work area (the robot's motion and the "
         "objects involved), 'overview' the whole scene; the same direction either way")
      ->check(CLI::IsMember({"overview", "step"}))
      ->capture_default_str();
  app.add_flag("--sheet", sheet,
               "with --frames: also DIR/sheet.png, every step's end frame in a captioned grid");
  app.add_option("--sheet-width", sheet_width, "contact sheet width in pixels")
      ->check(CLI::Range(200, 8192))
      ->capture_default_str();
  app.add_option("--viewer-js", viewer_js,
                 "bundled viewer script (default: $RSC_VIEWER_JS or the build tree's)");
  app.add_flag("-q,--quiet", quiet, "print nothing on success");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;

  rsc::FrameOptions frames;
  {
    std::smatch m;
    const std::regex re("^([0-9]{1,5})x([0-9]{1,5})$");
    if (!std::regex_match(size, m, re) || std::stoi(m[1]) < 16 || std::stoi(m[2]) < 16 ||
        std::stoi(m[1]) > 8192 || std::stoi(m[2]) > 8192) {
      std::fprintf(stderr, "rsc-view: --size: expected WxH with 16..8192 pixels each, got '%s'\n",
                   size.c_str());
      return rsc::kExitBadInput;
    }
    frames.width = std::stoi(m[1]);
    frames.height = std::stoi(m[2]);
  }
  if (sheet && frames_dir.empty()) {
    std::fprintf(stderr, "rsc-view: --sheet: needs --frames DIR (the sheet is DIR/sheet.png)\n");
    return rsc::kExitBadInput;
  }
  frames.view = view == "overview" ? rsc::FrameView::Overview : rsc::FrameView::Step;
  frames.sheet = sheet;
  frames.sheet_width = sheet_width;

  return rsc::cli::run("rsc-view", [&]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&t0] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const rsc::Scene scene = rsc::loadScene(scene_dir);
    const rsc::Plan plan = rsc::readPlan(plan_path);
    const double t_read = seconds();
    rsc::ReplayOptions options;
    options.viewer_script = viewer_js;
    rsc::ReplayStats stats;
    const std::string html = rsc::replayHtml(scene, plan, plan_path, options, &stats);
    // The page and the frames stand or fall together: a failing exit leaves
    // neither, and the earlier ones as they were (renamed into place at commit).
    rsc::OutputFiles outputs;
    outputs.write(out_path, html);
    const double t_html = seconds();
    std::vector<fs::path> files;
    if (!frames_dir.empty())
      files = rsc::writePlanFrames(scene, plan, plan_path, frames_dir, frames, &outputs);
    outputs.commit();
    // Said once everything is written.
    if (!quiet) {
      std::printf(
          "rsc-view: wrote %s (%.2f MB: %d steps, %.1f s of motion, %d meshes for %d bodies, "
          "%d waypoints) in %.2f s (%.2f s reading scene and plan, %.2f s making the page)\n",
          out_path.c_str(), stats.html_bytes / 1e6, static_cast<int>(plan.steps.size()),
          stats.duration, stats.meshes, stats.bodies, stats.waypoints, t_html, t_read,
          t_html - t_read);
      if (!frames_dir.empty()) {
        std::printf("rsc-view: wrote %zu frames (%dx%d) to %s in %.2f s\n", files.size(),
                    frames.width, frames.height, frames_dir.c_str(), seconds() - t_html);
      }
    }
    return rsc::kExitOk;
  });
}
