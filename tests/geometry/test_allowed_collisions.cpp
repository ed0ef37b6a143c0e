// The allowed-collision matrix (geometry/allowed_collisions.h) and how the
// collision world applies it, one test per contact case of the validity rule
// (DESIGN.md "Validity"): a carry, an approach within 2 mm, an approach
// deeper, other links, other objects; plus the scene's standing entries.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "test_support.h"

namespace rsc {
namespace {

// The test arm of tests/data/collision: a tool box (x 0.005..0.045 in the
// tool frame) with two fingers (x 0.04..0.10, inner faces at y = +-0.035,
// z +-0.015). The block is replaced by a 6 cm cube that fits between the
// fingers with 5 mm a side.
class Contact : public ::testing::Test {
 protected:
  static const Scene& scene() {
    static const Scene s = [] {
      Scene sc = loadScene(test::dataDir() / "collision");
      sc.movables[0].mesh = makeBox({0.06, 0.06, 0.06});
      return sc;
    }();
    return s;
  }
  void SetUp() override {
    world_ = std::make_unique<CollisionWorld>(scene(), 0.0);
    q_ = scene().robot.start;
    scene().robot_model.forwardKinematics(q_, X_WL_);
    X_WE_ = scene().robot_model.endEffectorPose(q_);
    gripper_ = gripperLinks(scene());
    // The wedge far away, so that only the cube is near the gripper.
    world_->setObjectPose(1, poseFromXyzRpy({5, 5, 5}, {0, 0, 0}));
  }
  int link(const std::string& name) const { return scene().robot_model.linkIndex(name); }
  // The cube centred between the fingers, shifted by dy towards finger_l.
  Pose cubeAt(double dx, double dy) const {
    return X_WE_ * poseFromXyzRpy({0.09 + dx, dy, 0}, {0, 0, 0});
  }
  bool collides(const AllowedCollisions& acm, CollisionReport* report) const {
    RobotQuery q;
    q.movables = {0, 1};
    q.all_contacts = true;
    q.allowed = &acm;
    return world_->robotInCollision(q_, q, report);
  }

  std::unique_ptr<CollisionWorld> world_;
  Eigen::VectorXd q_;
  std::vector<Pose> X_WL_;
  Pose X_WE_;
  std::vector<int> gripper_;
};

TEST_F(Contact, SceneEntriesIgnoreAdjacentAndDisabledLinksOnly) {
  const AllowedCollisions& acm = world_->allowed();
  const auto L = [&](const char* n) { return BodyRef{BodyRef::Kind::RobotLink, link(n)}; };
  EXPECT_TRUE(AllowedCollisions::ignored(acm.get(L("tool"), L("finger_l"))));  // welded
  EXPECT_TRUE(
      AllowedCollisions::ignored(acm.get(L("base_link"), L("forearm"))));  // disable_collisions
  EXPECT_TRUE(AllowedCollisions::forbidden(acm.get(L("finger_l"), L("base_link"))));
  EXPECT_TRUE(AllowedCollisions::forbidden(acm.get(L("finger_l"), {BodyRef::Kind::Movable, 0})));
  // The base never moves: it is never tested against statics.
  EXPECT_TRUE(acm.ignoresAllStatics(link("base_link")));
  EXPECT_FALSE(acm.ignoresAllStatics(link("finger_l")));
  EXPECT_THROW(acm.get(L("tool"), {BodyRef::Kind::Movable, 7}), std::out_of_range);
}

TEST_F(Contact, ClearCubeBetweenOpenFingersTouchesNothing) {
  world_->setObjectPose(0, cubeAt(0, 0));
  CollisionReport report;
  EXPECT_FALSE(collides(world_->allowed(), &report)) << world_->describe(report);
}

TEST_F(Contact, ApproachWithin2mmIsAllowedToTheGripperOnly) {
  world_->setObjectPose(0, cubeAt(0, 0.0065));  // 1.5 mm into finger_l
  CollisionReport report;
  // Forbidden by default: any overlap is a collision.
  ASSERT_TRUE(collides(world_->allowed(), &report));
  EXPECT_EQ(world_->describe(report), "link 'finger_l' vs movable 'block'");
  const double depth = world_->overlapDepth({BodyRef::Kind::RobotLink, link("finger_l")},
                                            {BodyRef::Kind::Movable, 0}, X_WL_);
  EXPECT_NEAR(depth, 0.0015, 1e-6);
  AllowedCollisions approach = world_->allowed();
  approach.allowApproach(gripper_, 0);
  EXPECT_FALSE(collides(approach, &report)) << world_->describe(report);
}

TEST_F(Contact, ApproachDeeperThan2mmIsACollisionReportingTheDepth) {
  world_->setObjectPose(0, cubeAt(0, 0.008));  // 3 mm into finger_l
  AllowedCollisions approach = world_->allowed();
  approach.allowApproach(gripper_, 0);
  CollisionReport report;
  ASSERT_TRUE(collides(approach, &report));
  ASSERT_EQ(report.pairs.size(), 1u) << world_->describe(report);
  EXPECT_EQ(report.pairs[0].first, (BodyRef{BodyRef::Kind::RobotLink, link("finger_l")}));
  EXPECT_NEAR(report.depths[0], 0.003, 1e-6);
  EXPECT_EQ(world_->describe(report), "link 'finger_l' vs movable 'block' (overlap 3.0 mm)");
}

TEST_F(Contact, CarryIgnoresTheGripperButNotTheOtherLinks) {
  // The cube held 3 mm into finger_l: a grasp, not a collision.
  RobotQuery q;
  q.movables = {1};
  q.held = 0;
  q.X_EO = poseFromXyzRpy({0.09, 0.008, 0}, {0, 0, 0});
  q.all_contacts = true;
  AllowedCollisions carry = world_->allowed();
  q.allowed = &carry;
  CollisionReport report;
  EXPECT_TRUE(world_->robotInCollision(q_, q, &report)) << "without the carry entries";
  carry.allowCarry(gripper_, 0);
  EXPECT_FALSE(world_->robotInCollision(q_, q, &report)) << world_->describe(report);
  // Held back into the tool's wrist (the forearm is not a gripper link).
  q.X_EO = poseFromXyzRpy({-0.05, 0, 0}, {0, 0, 0});
  ASSERT_TRUE(world_->robotInCollision(q_, q, &report));
  EXPECT_EQ(world_->describe(report), "link 'forearm' vs movable 'block'");
}

TEST_F(Contact, OtherLinksMayNotTouchTheApproachedObject) {
  // The cube against the forearm, behind the tool: the approach allowance
  // covers the gripper links only.
  world_->setObjectPose(0, X_WE_ * poseFromXyzRpy({-0.0305, 0, 0}, {0, 0, 0}));
  AllowedCollisions approach = world_->allowed();
  approach.allowApproach(gripper_, 0);
  CollisionReport report;
  ASSERT_TRUE(collides(approach, &report));
  bool forearm = false;
  for (const auto& [a, b] : report.pairs) forearm |= a.index == link("forearm");
  EXPECT_TRUE(forearm) << world_->describe(report);
}

TEST_F(Contact, OtherObjectsMayNotBeTouched) {
  // The wedge, not the approached cube, 1 mm into finger_r.
  world_->setObjectPose(0, cubeAt(0, 0));
  Pose X = X_WE_ * poseFromXyzRpy({0.08, -0.045 + 0.001 - 0.03, 0}, {0, 0, 0});
  Scene s = scene();
  s.movables[1].mesh = makeBox({0.06, 0.06, 0.06});
  CollisionWorld world(s, 0.0);
  world.setObjectPose(0, cubeAt(0, 0));
  world.setObjectPose(1, X);
  AllowedCollisions approach = world.allowed();
  approach.allowApproach(gripper_, 0);
  RobotQuery q;
  q.movables = {0, 1};
  q.all_contacts = true;
  q.allowed = &approach;
  CollisionReport report;
  ASSERT_TRUE(world.robotInCollision(q_, q, &report));
  EXPECT_EQ(world.describe(report), "link 'finger_r' vs movable 'wedge'");
}

TEST_F(Contact, AnObjectInsideALinkIsInfinitelyDeep) {
  // The 1 cm cube wholly inside the tool's box: no surfaces cross.
  Scene s = scene();
  s.movables[0].mesh = makeBox({0.01, 0.01, 0.01});
  CollisionWorld world(s, 0.0);
  world.setObjectPose(0, X_WE_ * poseFromXyzRpy({0.025, 0, 0}, {0, 0, 0}));
  const double depth = world.overlapDepth({BodyRef::Kind::RobotLink, link("tool")},
                                          {BodyRef::Kind::Movable, 0}, X_WL_);
  EXPECT_GE(depth, 0.005);
}

}  // namespace
}  // namespace rsc
