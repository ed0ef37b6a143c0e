// SRDF reader: the shipped Panda SRDF parses to its groups, states and pairs,
// its pairs cover every adjacent link pair of the URDF, and each bad file
// gives the file, line and element.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "rsc/common/error.h"
#include "rsc/model/robot.h"
#include "rsc/model/srdf.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

fs::path pandaDir() { return test::scenesDir() / "common" / "panda_description"; }
fs::path pandaSrdf() { return pandaDir() / "config" / "panda.srdf"; }

bool hasPair(const SrdfModel& srdf, const std::string& a, const std::string& b) {
  return std::any_of(srdf.disable_collisions.begin(), srdf.disable_collisions.end(),
                     [&](const SrdfDisabledPair& p) {
                       return (p.link1 == a && p.link2 == b) || (p.link1 == b && p.link2 == a);
                     });
}

fs::path writeSrdf(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(Srdf, ShippedPandaGroupsAndStates) {
  const SrdfModel srdf = readSrdf(pandaSrdf());
  EXPECT_TRUE(srdf.file.is_absolute());
  EXPECT_EQ(srdf.robot_name, "panda");
  ASSERT_EQ(srdf.groups.size(), 2u);
  EXPECT_EQ(srdf.groups[0].name, "panda_arm");
  ASSERT_EQ(srdf.groups[0].chains.size(), 1u);
  EXPECT_EQ(srdf.groups[0].chains[0],
            std::make_pair(std::string("panda_link0"), std::string("panda_link8")));
  EXPECT_EQ(srdf.groups[1].name, "hand");
  EXPECT_EQ(srdf.groups[1].links,
            (std::vector<std::string>{"panda_hand", "panda_leftfinger", "panda_rightfinger"}));
  EXPECT_EQ(srdf.groups[1].joints, (std::vector<std::string>{"panda_finger_joint1"}));

  EXPECT_EQ(srdf.groupStateNames(), "ready, open, close");
  const SrdfGroupState* ready = srdf.groupState("ready");
  ASSERT_NE(ready, nullptr);
  EXPECT_EQ(ready->group, "panda_arm");
  ASSERT_EQ(ready->joint_values.size(), 7u);
  EXPECT_EQ(ready->joint_values[3], std::make_pair(std::string("panda_joint4"), -2.356));
  const SrdfGroupState* open = srdf.groupState("open");
  ASSERT_NE(open, nullptr);
  EXPECT_EQ(open->group, "hand");
  EXPECT_EQ(open->joint_values.front(), std::make_pair(std::string("panda_finger_joint1"), 0.035));
  EXPECT_EQ(srdf.groupState("close")->joint_values.front().second, 0.0);
  EXPECT_EQ(srdf.groupState("half_open"), nullptr);
  EXPECT_GT(open->line, ready->line);
}

TEST(Srdf, ShippedPandaPairsCoverAdjacentLinks) {
  const SrdfModel srdf = readSrdf(pandaSrdf());
  EXPECT_EQ(srdf.disable_collisions.size(), 33u);
  for (const char* link : {"panda_link1", "panda_link2", "panda_link3", "panda_link4"}) {
    EXPECT_TRUE(hasPair(srdf, "panda_link0", link)) << link;
  }
  EXPECT_FALSE(hasPair(srdf, "panda_link0", "panda_link5"));
  EXPECT_FALSE(hasPair(srdf, "panda_link0", "panda_hand"));
  // Every pair once, never a link with itself.
  for (std::size_t i = 0; i < srdf.disable_collisions.size(); ++i) {
    const SrdfDisabledPair& p = srdf.disable_collisions[i];
    EXPECT_NE(p.link1, p.link2);
    EXPECT_FALSE(p.reason.empty());
    for (std::size_t k = i + 1; k < srdf.disable_collisions.size(); ++k) {
      const SrdfDisabledPair& o = srdf.disable_collisions[k];
      EXPECT_FALSE((o.link1 == p.link1 && o.link2 == p.link2) ||
                   (o.link1 == p.link2 && o.link2 == p.link1))
          << p.link1 << " " << p.link2 << " twice";
    }
  }
  // Its names are the URDF's, and each adjacent pair of links with geometry is listed.
  RobotModel robot = RobotModel::loadUrdf(pandaDir() / "urdf/panda.urdf");
  EXPECT_NO_THROW(checkSrdfAgainstRobot(srdf, robot));
  for (int a = 0; a < robot.numLinks(); ++a) {
    for (int b = a + 1; b < robot.numLinks(); ++b) {
      if (robot.link(a).collision.empty() || robot.link(b).collision.empty()) continue;
      if (!robot.adjacent(a, b)) continue;
      EXPECT_TRUE(hasPair(srdf, robot.link(a).name, robot.link(b).name))
          << robot.link(a).name << " - " << robot.link(b).name;
    }
  }
}

TEST(Srdf, BadFiles) {
  const fs::path tmp = test::tempDir("srdf_bad");
  EXPECT_THROW_MSG(readSrdf(tmp / "none.srdf"), InputError, "none.srdf: SRDF file does not exist");
  EXPECT_THROW_MSG(readSrdf(tmp), InputError, "SRDF file is a directory, not a regular file");
  const fs::path malformed = writeSrdf(tmp, "malformed.srdf",
                                       "<robot name=\"r\">\n  <group name=\"a\">\n"
                                       "    <link name=\"x\"/>\n</robot>\n");
  // tinyxml2 names the element left open, on its line.
  EXPECT_THROW_MSG(readSrdf(malformed), InputError, "malformed.srdf:2: malformed XML: ");
  EXPECT_THROW_MSG(readSrdf(malformed), InputError, "XML_ERROR_MISMATCHED_ELEMENT");
  const fs::path not_robot =
      writeSrdf(tmp, "not_robot.srdf", "<?xml version=\"1.0\"?>\n<model/>\n");
  EXPECT_THROW_MSG(readSrdf(not_robot), InputError,
                   "not_robot.srdf:2: the root element must be <robot>");
  const fs::path no_link2 =
      writeSrdf(tmp, "no_link2.srdf",
                "<robot name=\"r\">\n\n  <disable_collisions link1=\"a\"/>\n</robot>\n");
  EXPECT_THROW_MSG(readSrdf(no_link2), InputError,
                   "no_link2.srdf:3: disable_collisions: <disable_collisions> needs a non-empty "
                   "'link2' attribute");
  const fs::path bad_value =
      writeSrdf(tmp, "bad_value.srdf",
                "<robot name=\"r\">\n  <group_state name=\"s\" group=\"g\">\n"
                "    <joint name=\"j\" value=\"wide\"/>\n  </group_state>\n</robot>\n");
  EXPECT_THROW_MSG(
      readSrdf(bad_value), InputError,
      "bad_value.srdf:3: group_state 's': joint 'j' value 'wide' is not one finite number");
  const fs::path no_group = writeSrdf(
      tmp, "no_group.srdf", "<robot name=\"r\">\n  <group_state name=\"s\"/>\n</robot>\n");
  EXPECT_THROW_MSG(
      readSrdf(no_group), InputError,
      "no_group.srdf:2: group_state 's': <group_state> needs a non-empty 'group' attribute");
  fs::remove_all(tmp);
}

TEST(Srdf, NamesCheckedAgainstTheRobot) {
  const fs::path tmp = test::tempDir("srdf_names");
  const RobotModel robot = RobotModel::loadUrdf(pandaDir() / "urdf/panda.urdf");
  const fs::path bad_link = writeSrdf(
      tmp, "bad_link.srdf",
      "<robot name=\"panda\">\n"
      "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link1\" reason=\"Adjacent\"/>\n"
      "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link9\" reason=\"Never\"/>\n"
      "</robot>\n");
  EXPECT_THROW_MSG(checkSrdfAgainstRobot(readSrdf(bad_link), robot), InputError,
                   "bad_link.srdf:3: disable_collisions: link 'panda_link9' is not in the URDF");
  const fs::path bad_joint = writeSrdf(
      tmp, "bad_joint.srdf",
      "<robot name=\"panda\">\n  <group name=\"hand\"><link name=\"panda_hand\"/></group>\n"
      "  <group_state name=\"open\" group=\"hand\">\n"
      "    <joint name=\"panda_finger_joint3\" value=\"0.01\"/>\n  </group_state>\n</robot>\n");
  EXPECT_THROW_MSG(
      checkSrdfAgainstRobot(readSrdf(bad_joint), robot), InputError,
      "bad_joint.srdf:3: group_state 'open': joint 'panda_finger_joint3' is not in the URDF");
  const fs::path bad_group = writeSrdf(
      tmp, "bad_group.srdf",
      "<robot name=\"panda\">\n  <group_state name=\"open\" group=\"gripper\"/>\n</robot>\n");
  EXPECT_THROW_MSG(
      checkSrdfAgainstRobot(readSrdf(bad_group), robot), InputError,
      "bad_group.srdf:2: group_state 'open': group 'gripper' is not defined in this SRDF");
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace rsc
