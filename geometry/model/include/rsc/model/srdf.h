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

// <virtual_joint name= type= parent_frame= child_link=>: how the URDF's root
// sits in the world (fixed, floating or planar).
struct SrdfVirtualJoint {
  std::string name, type, parent_frame, child_link;
  int line = -1;
};

// <end_effector name= parent_link= group= [parent_group=]>.
struct SrdfEndEffector {
  std::string name, parent_link, group, parent_group;
  int line = -1;
};

struct SrdfModel {
  std::filesystem::path file;  // absolute
  std::string robot_name;      // <robot name=...>
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfDisabledPair> disable_collisions;
  std::vector<SrdfVirtualJoint> virtual_joints;
  std::vector<SrdfEndEffector> end_effectors;

  // nullptr when absent.
  const SrdfGroup* group(const std::string& name) const;
  // "a, b": every group's name, in document order.
  std::string groupNames() const;
  // nullptr when absent; the first of that name otherwise.
  const SrdfGroupState* groupState(const std::string& name) const;
  // "ready, open, close": every group state's name, in document order.
  std::string groupStateNames() const;
};

// Throws InputError naming the file (and line, element) when it is missing or
// unreadable, is not well-formed XML (tinyxml2's line), has no <robot> root,
// or an element lacks a required attribute or has a non-numeric joint value.
// Other MoveIt elements (passive_joint, link_sphere_approximation, ...) are
// skipped.
SrdfModel readSrdf(const std::filesystem::path& path);

// A group expanded as MoveIt does: <joint> entries, the parent joint of each
// <link>, the joints of each <chain> (tip up to, not including, the base
// link's parent joint) and the subgroups' recursively.
struct SrdfGroupContents {
  std::vector<int> joints;  // URDF joints that can move (not fixed, not mimic), sorted, unique
  std::vector<int> links;   // the group's links, sorted, unique
  std::vector<std::string> virtual_joints;  // names of the SRDF virtual joints it includes
};

// Throws InputError naming the SRDF (line and element where known) for a
// group the SRDF does not define (listing those it does), a subgroup cycle,
// or a chain whose base_link is not an ancestor of its tip_link.
SrdfGroupContents expandSrdfGroup(const SrdfModel& srdf, const RobotModel& robot,
                                  const std::string& group);

// Throws InputError naming the SRDF, the line and the element when a
// disable_collisions link or a group_state joint is not in `robot`, or a
// group_state names a group the SRDF does not define; likewise for a group's
// link, joint, chain or subgroup and an end_effector's parent_link and groups
// (a virtual joint's name counts as a joint, its child_link must be a link).
void checkSrdfAgainstRobot(const SrdfModel& srdf, const RobotModel& robot);

}  // namespace rsc
