// Latest hypotheses per object and age filtering (no roscore needed).
#include "physics_mapper/ros/scene_assembler.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace
{
ObjectHypotheses object(const std::string& id, double stamp_sec, const std::string& frame = "map", double z = 0.1)
{
  ObjectHypotheses o;
  o.header.frame_id = frame;
  o.header.stamp = ros::Time(stamp_sec);
  o.object_id = id;
  o.model = "cube";
  PoseHypothesis h;
  h.pose.position.z = z;
  h.pose.orientation.w = 1.0;
  h.probability = 1.0;
  o.hypotheses.push_back(h);
  return o;
}

TEST(SceneAssembler, KeepsTheLatestArrayPerObject)
{
  SceneAssembler assembler(5.0);
  EXPECT_TRUE(assembler.empty());
  assembler.addObject(object("b", 100.0), ros::Time(100.0));
  assembler.addObject(object("a", 100.5, "map", 0.1), ros::Time(100.5));
  assembler.addObject(object("a", 101.0, "map", 0.3), ros::Time(101.0));
  const SceneHypotheses scene = assembler.assemble();
  ASSERT_EQ(scene.objects.size(), 2U);
  EXPECT_EQ(scene.objects[0].object_id, "a");  // ordered by id
  EXPECT_DOUBLE_EQ(scene.objects[0].hypotheses[0].pose.position.z, 0.3);
  EXPECT_EQ(scene.header.stamp, ros::Time(101.0));
}

TEST(SceneAssembler, DropsArraysOlderThanTheMaximumAge)
{
  SceneAssembler assembler(5.0);
  assembler.addObject(object("old", 100.0), ros::Time(100.0));
  assembler.addObject(object("fresh", 104.0), ros::Time(104.0));
  std::vector<std::string> dropped;
  EXPECT_EQ(assembler.assemble(&dropped).objects.size(), 2U);  // 4 s apart: both kept
  EXPECT_TRUE(dropped.empty());
  assembler.addObject(object("newest", 106.0), ros::Time(106.0));
  const SceneHypotheses scene = assembler.assemble(&dropped);
  ASSERT_EQ(dropped.size(), 1U);
  EXPECT_EQ(dropped[0], "old");
  EXPECT_EQ(scene.objects.size(), 2U);
  EXPECT_EQ(assembler.size(), 2U);
}

TEST(SceneAssembler, ZeroAgeKeepsEverything)
{
  SceneAssembler assembler(0.0);
  assembler.addObject(object("old", 1.0), ros::Time(1.0));
  assembler.addObject(object("new", 1000.0), ros::Time(1000.0));
  EXPECT_EQ(assembler.assemble().objects.size(), 2U);
}

TEST(SceneAssembler, SceneMessagesFillFrameAndStampAndBringStatics)
{
  SceneAssembler assembler(5.0);
  SceneHypotheses scene;
  scene.header.frame_id = "camera";
  scene.header.stamp = ros::Time(50.0);
  scene.objects = {object("a", 0.0, ""), object("b", 49.0, "map")};
  StaticObject table;
  table.object_id = "table";
  scene.static_objects = {table};
  assembler.addScene(scene, ros::Time(60.0));
  const SceneHypotheses assembled = assembler.assemble();
  ASSERT_EQ(assembled.objects.size(), 2U);
  EXPECT_EQ(assembled.objects[0].header.frame_id, "camera");
  EXPECT_EQ(assembled.objects[0].header.stamp, ros::Time(50.0));
  EXPECT_EQ(assembled.objects[1].header.frame_id, "map");
  EXPECT_EQ(assembled.header.frame_id, "camera");
  ASSERT_EQ(assembled.static_objects.size(), 1U);
  EXPECT_EQ(assembled.static_objects[0].object_id, "table");
}

TEST(SceneAssembler, AClockJumpBackStartsAgainFromTheNewInput)
{
  // rosbag play --loop: the second pass restarts at the bag's first stamp.
  SceneAssembler assembler(5.0);
  EXPECT_FALSE(assembler.addObject(object("a", 104.0, "map", 0.1), ros::Time(104.0)));
  EXPECT_FALSE(assembler.addObject(object("b", 105.0), ros::Time(105.0)));
  EXPECT_TRUE(assembler.addObject(object("a", 100.0, "map", 0.2), ros::Time(100.0)));
  EXPECT_EQ(assembler.timeJumps(), 1U);
  std::vector<std::string> dropped;
  SceneHypotheses scene = assembler.assemble(&dropped);
  EXPECT_TRUE(dropped.empty());         // the fresh array is not dropped as stale against 105
  ASSERT_EQ(scene.objects.size(), 1U);  // b's array from before the jump is gone
  EXPECT_EQ(scene.objects[0].object_id, "a");
  EXPECT_DOUBLE_EQ(scene.objects[0].hypotheses[0].pose.position.z, 0.2);
  EXPECT_EQ(scene.header.stamp, ros::Time(100.0));
  EXPECT_FALSE(assembler.addObject(object("b", 100.5), ros::Time(100.5)));
  scene = assembler.assemble(&dropped);
  EXPECT_TRUE(dropped.empty());
  EXPECT_EQ(scene.objects.size(), 2U);
}

TEST(SceneAssembler, AReceiptClockJumpBackClearsEvenForNewObjects)
{
  // A restarted simulation: new ids only, but ros::Time::now() went back.
  SceneAssembler assembler(5.0);
  assembler.addObject(object("before", 500.0), ros::Time(500.0));
  EXPECT_TRUE(assembler.addObject(object("after", 3.0), ros::Time(3.0)));
  std::vector<std::string> dropped;
  const SceneHypotheses scene = assembler.assemble(&dropped);
  EXPECT_TRUE(dropped.empty());
  ASSERT_EQ(scene.objects.size(), 1U);
  EXPECT_EQ(scene.objects[0].object_id, "after");
}

TEST(SceneAssembler, ALaggingEstimatorIsStaleNotAClockJump)
{
  // Its own stamps increase: its arrays are dropped as stale, the others are kept.
  SceneAssembler assembler(5.0);
  assembler.addObject(object("lagging", 90.0), ros::Time(100.0));
  assembler.addObject(object("fresh", 100.0), ros::Time(100.0));
  EXPECT_FALSE(assembler.addObject(object("lagging", 90.5), ros::Time(100.5)));
  EXPECT_FALSE(assembler.addObject(object("fresh", 99.5), ros::Time(100.6)));  // reordered by < 1 s
  std::vector<std::string> dropped;
  const SceneHypotheses scene = assembler.assemble(&dropped);
  EXPECT_EQ(assembler.timeJumps(), 0U);
  ASSERT_EQ(dropped.size(), 1U);
  EXPECT_EQ(dropped[0], "lagging");
  ASSERT_EQ(scene.objects.size(), 1U);
  EXPECT_EQ(scene.objects[0].object_id, "fresh");
}

TEST(SceneAssembler, AClockJumpInASceneMessageKeepsAllOfIt)
{
  SceneAssembler assembler(5.0);
  SceneHypotheses first;
  first.header.frame_id = "map";
  first.header.stamp = ros::Time(200.0);
  first.objects = {object("a", 0.0, ""), object("b", 0.0, "")};
  StaticObject table;
  table.object_id = "table";
  first.static_objects = {table};
  assembler.addScene(first, ros::Time(200.0));
  SceneHypotheses second = first;
  second.header.stamp = ros::Time(10.0);
  second.objects = {object("c", 0.0, ""), object("b", 0.0, "")};  // b went back
  second.static_objects.clear();
  EXPECT_TRUE(assembler.addScene(second, ros::Time(10.0)));
  const SceneHypotheses scene = assembler.assemble();
  ASSERT_EQ(scene.objects.size(), 2U);
  EXPECT_EQ(scene.objects[0].object_id, "b");
  EXPECT_EQ(scene.objects[1].object_id, "c");
  EXPECT_TRUE(scene.static_objects.empty());
}

TEST(SceneAssembler, ZeroStampBecomesTheReceiptTime)
{
  SceneAssembler assembler(5.0);
  assembler.addObject(object("a", 0.0), ros::Time(7.0));
  EXPECT_EQ(assembler.assemble().objects[0].header.stamp, ros::Time(7.0));
}

}  // namespace
}  // namespace physics_mapper
