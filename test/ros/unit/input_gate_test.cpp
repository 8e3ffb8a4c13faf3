// Arrival checks of topic input (no roscore needed).
#include "physics_mapper/ros/input_gate.h"

#include <gtest/gtest.h>

#include <limits>

#include "physics_mapper/ConfigurationResult.h"

namespace physics_mapper
{
namespace
{
ObjectHypotheses object(const std::string& id, const std::string& frame, double stamp_sec)
{
  ObjectHypotheses o;
  o.header.frame_id = frame;
  o.header.stamp = ros::Time(stamp_sec);
  o.object_id = id;
  o.model = "cube";
  PoseHypothesis h;
  h.pose.position.z = 0.1;
  h.pose.orientation.w = 1.0;
  h.probability = 1.0;
  o.hypotheses.push_back(h);
  return o;
}

class InputGateTest : public ::testing::Test
{
 protected:
  InputGateTest()
  {
    parameters_.object_models["cube"] = core::ObjectModel::cube("cube", 0.2, 1.0);
    parameters_.max_stamp_lead_sec = 1.0;
  }

  InputGate gate() const
  {
    return InputGate(parameters_, [](const std::string& frame)
                     { return frame == "camera" ? std::string() : "frame '" + frame + "' does not exist"; });
  }

  NodeParameters parameters_;
  const ros::Time now_ = ros::Time(1000.0);
};

TEST_F(InputGateTest, AcceptsKnownFramesAndPresentStamps)
{
  InputGate::Rejection rejection;
  EXPECT_TRUE(gate().checkObject(object("a", "map", 999.0), now_, &rejection)) << rejection.message;
  EXPECT_TRUE(gate().checkObject(object("a", "camera", 1000.9), now_, &rejection)) << rejection.message;
  EXPECT_TRUE(gate().checkObject(object("a", "camera", 0.0), now_, &rejection)) << rejection.message;
  // No clock yet (simulated time before the first /clock): no stamp check.
  EXPECT_TRUE(gate().checkObject(object("a", "map", 5000.0), ros::Time(), &rejection)) << rejection.message;
}

TEST_F(InputGateTest, RejectsAnUnknownFrameOnArrival)
{
  // Stored, it made every topic search TRANSFORM_FAILED until it aged out (never with 0).
  InputGate::Rejection rejection;
  EXPECT_FALSE(gate().checkObject(object("a", "nowhere", 1000.0), now_, &rejection));
  EXPECT_EQ(rejection.status, ConfigurationResult::TRANSFORM_FAILED);
  EXPECT_NE(rejection.message.find("'a'"), std::string::npos) << rejection.message;
  EXPECT_NE(rejection.message.find("header.frame_id"), std::string::npos) << rejection.message;
  EXPECT_NE(rejection.message.find("nowhere"), std::string::npos) << rejection.message;
}

TEST_F(InputGateTest, RejectsAStampFarAheadOfTheClock)
{
  // Stored, a stamp 1e6 s ahead made every real object stale against it.
  InputGate::Rejection rejection;
  EXPECT_FALSE(gate().checkObject(object("a", "map", 1000.0 + 1e6), now_, &rejection));
  EXPECT_EQ(rejection.status, ConfigurationResult::INVALID_INPUT);
  EXPECT_NE(rejection.message.find("header.stamp"), std::string::npos) << rejection.message;
  EXPECT_NE(rejection.message.find("max_stamp_lead_sec"), std::string::npos) << rejection.message;
}

TEST_F(InputGateTest, RejectsStampsTf2CannotHold)
{
  InputGate::Rejection rejection;
  ObjectHypotheses bad = object("a", "map", 0.0);
  bad.header.stamp.sec = 4294967295U;
  EXPECT_FALSE(gate().checkObject(bad, ros::Time(), &rejection));  // even without a clock
  EXPECT_EQ(rejection.status, ConfigurationResult::INVALID_INPUT);
  EXPECT_NE(rejection.message.find("header.stamp"), std::string::npos) << rejection.message;
}

TEST_F(InputGateTest, SceneMessageLosesTheBadObjectAlone)
{
  SceneHypotheses scene;
  scene.header.frame_id = "map";
  scene.header.stamp = ros::Time(1000.0);
  scene.objects = {object("a", "", 0.0), object("b", "nowhere", 1000.0), object("c", "", 1000.0 + 1e6),
                   object("d", "camera", 0.0)};
  std::vector<InputGate::Rejection> rejections;
  ASSERT_TRUE(gate().checkScene(&scene, now_, &rejections));
  ASSERT_EQ(scene.objects.size(), 2U);
  EXPECT_EQ(scene.objects[0].object_id, "a");
  EXPECT_EQ(scene.objects[1].object_id, "d");
  ASSERT_EQ(rejections.size(), 2U);
  EXPECT_EQ(rejections[0].status, ConfigurationResult::TRANSFORM_FAILED);
  EXPECT_NE(rejections[0].message.find("'b' (objects[1])"), std::string::npos) << rejections[0].message;
  EXPECT_NE(rejections[1].message.find("'c' (objects[2])"), std::string::npos) << rejections[1].message;
}

TEST_F(InputGateTest, SceneMessageWithDuplicateIdsIsRefusedAsTheServiceDoes)
{
  // The assembler keys arrays by id: a NaN copy of an id placed first simply vanished.
  SceneHypotheses scene;
  scene.header.frame_id = "map";
  scene.objects = {object("cube_left", "", 0.0), object("cube_right", "", 0.0), object("cube_left", "", 0.0)};
  scene.objects[0].hypotheses[0].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  std::vector<InputGate::Rejection> rejections;
  EXPECT_FALSE(gate().checkScene(&scene, now_, &rejections));
  ASSERT_EQ(rejections.size(), 1U);
  EXPECT_EQ(rejections[0].status, ConfigurationResult::INVALID_INPUT);
  EXPECT_NE(rejections[0].message.find("duplicated"), std::string::npos) << rejections[0].message;
  EXPECT_NE(rejections[0].message.find("objects[0] and objects[2]"), std::string::npos) << rejections[0].message;
}

TEST_F(InputGateTest, ErrorsCountObjectsInTheOrderSent)
{
  // The assembler orders by id; objects[k] must be k as sent.
  SceneHypotheses scene;
  scene.header.frame_id = "map";
  scene.objects = {object("z", "", 0.0), object("y", "", 0.0), object("", "", 0.0)};
  std::vector<InputGate::Rejection> rejections;
  EXPECT_FALSE(gate().checkScene(&scene, now_, &rejections));
  ASSERT_EQ(rejections.size(), 1U);
  EXPECT_NE(rejections[0].message.find("objects[2]"), std::string::npos) << rejections[0].message;
}

TEST_F(InputGateTest, SceneWhoseObjectsAllFailIsNotStored)
{
  SceneHypotheses scene;
  scene.header.frame_id = "nowhere";
  scene.objects = {object("a", "", 0.0)};
  std::vector<InputGate::Rejection> rejections;
  EXPECT_FALSE(gate().checkScene(&scene, now_, &rejections));
  EXPECT_EQ(rejections.size(), 1U);
}

}  // namespace
}  // namespace physics_mapper
