#pragma once
// MoveIt SRDF reader (tinyxml2 stays in srdf.cpp): planning groups, named
// group states and the disable_collisions pairs. readSrdf checks the file on
// its own; checkSrdfAgainstRobot checks its names against a URDF's.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rsc/model/robot.h"

namespace rsc {

// <group name=...>: its <link>, <joint>, <chain base_link tip_link> and
// sub-<group> entries, as written (not expanded).
struct SrdfGroup {
  std::string name;
  std::vector<std::string> links;
  std::vector<std::string> joints;
  std::vector<std::pair<std::string, std::string>> chains;  // (base_link, tip_link)
  std::vector<std::string> subgroups;
  int line = -1;
};

// <group_state name= group=> <joint name= value=/> ... </group_state>.
struct SrdfGroupState {
  std::string name;
  std::string group;
  std::vector<std::pair<std::string, double>> joint_values;  // in document order
  int line = -1;
};

// <disable_collisions link1= link2= reason=/>.
struct SrdfDisabledPair {
  std::string link1, link2, reason;
  int line = -1;
};

struct SrdfModel {
  std::filesystem::path file;  // absolute
  std::string robot_name;      // <robot name=...>
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledPair> disable_collisions;

  // nullptr when absent; the first of that name otherwise.
  const SrdfGroupState* groupState(const std::string& name) const;
  // "ready, open, close": every group state's name, in document order.
  std::string groupStateNames() const;
};

// Throws InputError naming the file (and line, element) when it is missing or
// unreadable, is not well-formed XML (tinyxml2's line), has no <robot> root,
// or an element lacks a required attribute or has a non-numeric joint value.
// Other MoveIt elements (virtual_joint, end_effector, passive_joint, ...) are
// skipped.
SrdfModel readSrdf(const std::filesystem::path& path);

// Throws InputError naming the SRDF, the line and the element when a
// disable_collisions link or a group_state joint is not in `robot`, or a
// group_state names a group the SRDF does not define.
void checkSrdfAgainstRobot(const SrdfModel& srdf, const RobotModel& robot);

}  // namespace rsc
