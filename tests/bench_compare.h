#pragma once
// Comparing rsc-bench results of two runs of the same sweep (sharded or not,
// local or on Slurm): everything but timings and host fields must be equal.
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace rsc::test {

// `j` without the fields that differ between two runs of one sweep: wall and
// component times (and what is computed from them), the command, the start
// time, the machine, the process count and the scene folders' paths.
inline nlohmann::json withoutTimings(const nlohmann::json& j) {
  static const std::set<std::string> varying = {"command",
                                                "started",
                                                "wall_seconds",
                                                "jobs",
                                                "machine",
                                                "dir",
                                                "preprocess_seconds",
                                                "wall_plan",
                                                "wall_validate",
                                                "t_total",
                                                "t_rrt",
                                                "t_sv",
                                                "t_place",
                                                "t_M",
                                                "t_N",
                                                "t_grasp",
                                                "components_mean",
                                                "proportions",
                                                "median_all",
                                                "ratio_vs_fast"};
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!varying.count(it.key())) out[it.key()] = withoutTimings(it.value());
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(withoutTimings(v));
    return out;
  }
  return j;
}

}  // namespace rsc::test
