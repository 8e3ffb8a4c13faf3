// SceneHypotheses -> core::Scene with checks and frame transforms (no roscore needed).
#include "physics_mapper/ros/scene_converter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
namespace
{
geometry_msgs::Pose at(double x, double y, double z)
{
  geometry_msgs::Pose pose;
  pose.position.x = x;
  pose.position.y = y;
  pose.position.z = z;
  pose.orientation.w = 1.0;
  return pose;
}

ObjectHypotheses object(const std::string& id, const std::string& model, std::vector<double> heights,
                        const std::string& frame = "")
{
  ObjectHypotheses o;
  o.header.frame_id = frame;
  o.object_id = id;
  o.model = model;
  for (double z : heights)
  {
    PoseHypothesis h;
    h.pose = at(0, 0, z);
    h.probability = 1.0 / heights.size();
    o.hypotheses.push_back(h);
  }
  return o;
}

class SceneConverterTest : public ::testing::Test
{
 protected:
  SceneConverterTest()
  {
    models_["cube"] = core::ObjectModel::cube("cube", 0.2, 1.0);
    models_["cube"].color = {{1.0F, 0.0F, 0.0F, 1.0F}};
    core::StaticObject shelf;
    shelf.id = "shelf";
    shelf.primitives = {core::Primitive::box(1, 1, 0.1)};
    world_.objects = {shelf};
    scene_.header.frame_id = "map";
    scene_.objects = {object("a", "cube", {0.1, 0.2}), object("b", "cube", {0.3})};
  }

  /** @brief Throws unless the converter asks for camera -> map, which is 1 m up. */
  TransformLookup cameraLookup()
  {
    return [this](const std::string& target, const std::string& source, const ros::Time& stamp)
    {
      ++lookups_;
      last_stamp_ = stamp;
      if (target == "map" && source == "camera")
      {
        return core::Pose::fromXyzRpy(0, 0, 1.0, 0, 0, M_PI / 2);
      }
      throw TransformError("no transform from '" + source + "' to '" + target + "'");
    };
  }

  core::InputError errorOf(const SceneHypotheses& scene)
  {
    try
    {
      SceneConverter(models_, world_, "map").convert(scene, cameraLookup());
    }
    catch (const core::InputError& error)
    {
      return error;
    }
    ADD_FAILURE() << "no InputError";
    return core::InputError("", -1, "", "");
  }

  ModelLibrary models_;
  core::StaticWorld world_;
  SceneHypotheses scene_;
  int lookups_ = 0;
  ros::Time last_stamp_;
};

TEST_F(SceneConverterTest, ConvertsInTheWorldFrameWithoutLookups)
{
  const core::Scene scene = SceneConverter(models_, world_, "map").convert(scene_, cameraLookup());
  EXPECT_EQ(lookups_, 0);
  ASSERT_EQ(scene.objects.size(), 2U);
  EXPECT_EQ(scene.objects[0].id, "a");
  EXPECT_EQ(scene.objects[0].model.name, "cube");
  EXPECT_FLOAT_EQ(scene.objects[0].model.color[0], 1.0F);
  ASSERT_EQ(scene.objects[0].hypotheses.size(), 2U);
  EXPECT_DOUBLE_EQ(scene.objects[0].hypotheses[1].pose.position.z(), 0.2);
  EXPECT_DOUBLE_EQ(scene.objects[0].hypotheses[1].probability, 0.5);
  ASSERT_EQ(scene.static_world.objects.size(), 1U);  // the configured shelf
  EXPECT_TRUE(scene.static_world.ground_plane);
  EXPECT_EQ(SceneConverter::objectIds(scene_), (std::vector<std::string>{"a", "b"}));
}

TEST_F(SceneConverterTest, TransformsObjectsAndStaticObjects)
{
  scene_.header.frame_id = "camera";
  scene_.header.stamp = ros::Time(42, 0);
  scene_.objects[1].header.frame_id = "map";  // its own frame wins over the scene's
  scene_.objects[0].hypotheses[0].pose = at(1.0, 0.0, -0.9);
  StaticObject table;
  table.object_id = "table";
  table.model = "cube";
  table.pose = at(2.0, 0.0, -1.0);
  scene_.static_objects = {table};
  const core::Scene scene = SceneConverter(models_, world_, "map").convert(scene_, cameraLookup());
  EXPECT_EQ(last_stamp_, ros::Time(42, 0));
  // camera x is map y (yaw 90 degrees), camera z + 1 is map z.
  const core::Pose& h = scene.objects[0].hypotheses[0].pose;
  EXPECT_NEAR(h.position.x(), 0.0, 1e-12);
  EXPECT_NEAR(h.position.y(), 1.0, 1e-12);
  EXPECT_NEAR(h.position.z(), 0.1, 1e-12);
  EXPECT_NEAR(std::abs(h.orientation.z()), std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(scene.objects[1].hypotheses[0].pose.position.z(), 0.3);
  ASSERT_EQ(scene.static_world.objects.size(), 2U);
  EXPECT_EQ(scene.static_world.objects[1].id, "table");
  EXPECT_NEAR(scene.static_world.objects[1].pose.position.y(), 2.0, 1e-12);
  EXPECT_NEAR(scene.static_world.objects[1].pose.position.z(), 0.0, 1e-12);
}

TEST_F(SceneConverterTest, FailedLookupIsATransformError)
{
  scene_.objects[1].header.frame_id = "nowhere";
  EXPECT_THROW(SceneConverter(models_, world_, "map").convert(scene_, cameraLookup()), TransformError);
  try
  {
    SceneConverter(models_, world_, "map").convert(scene_, cameraLookup());
  }
  catch (const TransformError& error)
  {
    // The object and field, as for every other bad input, and the frames.
    EXPECT_NE(std::string(error.what()).find("object 'b' field 'header.frame_id'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("nowhere"), std::string::npos) << error.what();
  }
}

TEST_F(SceneConverterTest, InlineShapesAndMass)
{
  ObjectHypotheses o = object("ball", "", {0.05});
  shape_msgs::SolidPrimitive sphere;
  sphere.type = shape_msgs::SolidPrimitive::SPHERE;
  sphere.dimensions = {0.05};
  o.shapes = {sphere};
  o.shape_poses = {at(0, 0, 0)};
  o.mass = 0.25;
  scene_.objects.push_back(o);
  const core::Scene scene = SceneConverter(models_, world_, "map").convert(scene_, cameraLookup());
  EXPECT_EQ(scene.objects[2].model.primitives.size(), 1U);
  EXPECT_DOUBLE_EQ(scene.objects[2].model.mass, 0.25);
}

/** @brief An estimate at `pose` with 1 cm and 0.01 rad standard deviations, no correlation. */
geometry_msgs::PoseWithCovariance estimateAt(const geometry_msgs::Pose& pose)
{
  geometry_msgs::PoseWithCovariance e;
  e.pose = pose;
  for (int k = 0; k < 6; ++k)
  {
    e.covariance[7 * k] = 1e-4;
  }
  return e;
}

TEST_F(SceneConverterTest, EstimateIsCarriedIntoTheWorldFrame)
{
  // In the camera frame (yaw 90 degrees, 1 m up): x variance 4e-4 becomes the world's y variance,
  // roll's becomes pitch's.
  scene_.header.frame_id = "camera";
  geometry_msgs::PoseWithCovariance e = estimateAt(at(1.0, 0.0, -0.9));
  e.covariance[0] = 4e-4;
  e.covariance[21] = 9e-4;
  scene_.objects[0].estimate = {e};
  const core::Scene scene = SceneConverter(models_, world_, "map").convert(scene_, cameraLookup());
  ASSERT_EQ(scene.objects[0].estimate.size(), 1U);
  EXPECT_TRUE(scene.objects[1].estimate.empty());
  const core::PoseEstimate& w = scene.objects[0].estimate[0];
  EXPECT_NEAR(w.mean.position.y(), 1.0, 1e-12);
  EXPECT_NEAR(w.mean.position.z(), 0.1, 1e-12);
  EXPECT_NEAR(w.covariance(1, 1), 4e-4, 1e-12);
  EXPECT_NEAR(w.covariance(0, 0), 1e-4, 1e-12);
  EXPECT_NEAR(w.covariance(4, 4), 9e-4, 1e-12);
  EXPECT_NEAR(w.covariance(3, 3), 1e-4, 1e-12);
}

TEST_F(SceneConverterTest, RejectsABadEstimateNamingObjectAndField)
{
  SceneHypotheses s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3)), estimateAt(at(0, 0, 0.3))};
  core::InputError e = errorOf(s);
  EXPECT_EQ(e.object(), "b");
  EXPECT_EQ(e.field(), "estimate");

  s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3))};
  s.objects[1].estimate[0].pose.position.x = std::numeric_limits<double>::quiet_NaN();
  e = errorOf(s);
  EXPECT_EQ(e.object(), "b");
  EXPECT_EQ(e.field(), "estimate[0].pose.position.x");

  s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3))};
  s.objects[1].estimate[0].pose.orientation.w = 0.0;
  EXPECT_EQ(errorOf(s).field(), "estimate[0].pose.orientation");

  s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3))};
  s.objects[1].estimate[0].covariance[35] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(errorOf(s).field(), "estimate[0].covariance[35]");

  s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3))};
  s.objects[1].estimate[0].covariance[1] = 5e-5;  // [6] stays 0
  e = errorOf(s);
  EXPECT_EQ(e.field(), "estimate[0].covariance");
  EXPECT_NE(std::string(e.what()).find("symmetric"), std::string::npos);

  s = scene_;
  s.objects[1].estimate = {estimateAt(at(0, 0, 0.3))};
  s.objects[1].estimate[0].covariance[14] = -1e-3;  // z variance
  e = errorOf(s);
  EXPECT_EQ(e.field(), "estimate[0].covariance");
  EXPECT_NE(std::string(e.what()).find("positive semi-definite"), std::string::npos);
}

TEST_F(SceneConverterTest, RejectsBadInputNamingObjectHypothesisAndField)
{
  SceneHypotheses s = scene_;
  s.objects[1].hypotheses[0].probability = -0.5;
  core::InputError e = errorOf(s);
  EXPECT_EQ(e.object(), "b");
  EXPECT_EQ(e.hypothesis(), 0);
  EXPECT_EQ(e.field(), "probability");

  s = scene_;
  s.objects[0].hypotheses[1].pose.orientation.w = 0.0;
  e = errorOf(s);
  EXPECT_EQ(e.object(), "a");
  EXPECT_EQ(e.hypothesis(), 1);
  EXPECT_EQ(e.field(), "pose.orientation");

  s = scene_;
  s.objects[0].hypotheses.clear();
  EXPECT_EQ(errorOf(s).field(), "hypotheses");

  s = scene_;
  s.objects[1].object_id = "a";
  e = errorOf(s);
  EXPECT_EQ(e.field(), "object_id");
  EXPECT_NE(std::string(e.what()).find("duplicated"), std::string::npos);

  s = scene_;
  s.objects[1].model = "sofa";
  e = errorOf(s);
  EXPECT_EQ(e.field(), "model");
  EXPECT_NE(std::string(e.what()).find("known: cube"), std::string::npos);

  s = scene_;
  s.header.frame_id = "";
  EXPECT_EQ(errorOf(s).field(), "header.frame_id (and the scene's)");

  s = scene_;
  s.objects.clear();
  EXPECT_EQ(errorOf(s).field(), "scene.objects");

  s = scene_;
  s.objects.assign(core::InputCheck::kMaxObjects + 1, s.objects[0]);
  EXPECT_EQ(errorOf(s).field(), "scene.objects");

  s = scene_;
  s.objects[0].mass = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf(s).field(), "mass");

  s = scene_;
  for (PoseHypothesis& h : s.objects[0].hypotheses)
  {
    h.probability = 0.0;
  }
  EXPECT_EQ(errorOf(s).field(), "hypotheses.probability");

  s = scene_;
  StaticObject clash;
  clash.object_id = "shelf";  // the configured static object's id
  clash.model = "cube";
  clash.pose = at(0, 0, 0);
  s.static_objects = {clash};
  EXPECT_EQ(errorOf(s).field(), "static_objects[0].object_id");
}

TEST_F(SceneConverterTest, RejectsWhatTheCoreWouldRejectInTheSearch)
{
  // These passed the converter and failed only in core::InputCheck::sanitise() inside the
  // search, so a stored topic array with them made every later search INVALID_INPUT.
  SceneHypotheses s = scene_;
  s.objects[1].object_id = "ground";
  core::InputError e = errorOf(s);
  EXPECT_EQ(e.object(), "ground");
  EXPECT_EQ(e.field(), "object_id");
  EXPECT_NE(std::string(e.what()).find("reserved"), std::string::npos) << e.what();

  s = scene_;
  s.objects[0].mass = 1e-7;  // below core::InputCheck::kMinMass
  e = errorOf(s);
  EXPECT_EQ(e.object(), "a");
  EXPECT_EQ(e.field(), "mass");

  s = scene_;
  s.objects[0].object_id = "shelf";  // the configured static object's id
  e = errorOf(s);
  EXPECT_EQ(e.field(), "object_id");
  EXPECT_NE(std::string(e.what()).find("static_world"), std::string::npos) << e.what();
}

TEST_F(SceneConverterTest, RejectsAnObjectIdThatIsAFrameOfTheScene)
{
  // The node broadcasts world_frame -> object_id: that frame would get a second parent.
  SceneHypotheses s = scene_;
  s.objects[0].object_id = "camera";
  s.objects[0].header.frame_id = "camera";  // its own hypotheses' frame
  core::InputError e = errorOf(s);
  EXPECT_EQ(e.object(), "camera");
  EXPECT_EQ(e.field(), "object_id");
  EXPECT_NE(std::string(e.what()).find("second parent"), std::string::npos) << e.what();

  s = scene_;
  s.header.frame_id = "camera";
  s.objects[0].header.frame_id = "map";
  s.objects[1].header.frame_id = "map";
  s.objects[1].object_id = "camera";  // the scene's frame
  e = errorOf(s);
  EXPECT_EQ(e.object(), "camera");
  EXPECT_EQ(e.field(), "object_id");
  EXPECT_NE(std::string(e.what()).find("scene's header.frame_id"), std::string::npos) << e.what();

  s = scene_;
  s.objects[1].header.frame_id = "a";  // b's hypotheses in a's frame
  e = errorOf(s);
  EXPECT_EQ(e.object(), "a");
  EXPECT_NE(std::string(e.what()).find("objects[1].header.frame_id"), std::string::npos) << e.what();
  EXPECT_EQ(lookups_, 0);
}

TEST_F(SceneConverterTest, RejectsAStaticObjectNamedGround)
{
  SceneHypotheses s = scene_;
  StaticObject ground;
  ground.object_id = "ground";
  ground.model = "cube";
  ground.pose = at(3, 0, 0);
  s.static_objects = {ground};
  const core::InputError e = errorOf(s);
  EXPECT_EQ(e.object(), "ground");
  EXPECT_EQ(e.field(), "static_objects[0].object_id");
  EXPECT_NE(std::string(e.what()).find("reserved"), std::string::npos) << e.what();
}

TEST_F(SceneConverterTest, RejectsStampsTf2CannotHold)
{
  // tf2 throws past 2^32 - 1 s once it adds its cache length; 4294967295 was answered SUCCESS
  // and then aborted the node's own tf listener.
  for (const uint32_t sec : {4294967295U, 4294967286U, kMaxStampSec + 1})
  {
    SceneHypotheses scene = scene_;
    scene.header.stamp.sec = sec;
    const core::InputError error = errorOf(scene);
    EXPECT_EQ(error.field(), "scene.header.stamp") << sec;
    EXPECT_NE(std::string(error.what()).find(std::to_string(sec)), std::string::npos) << error.what();
  }
  SceneHypotheses scene = scene_;
  scene.objects[1].header.stamp.sec = 4294967295U;
  core::InputError error = errorOf(scene);
  EXPECT_EQ(error.object(), "b");
  EXPECT_EQ(error.field(), "header.stamp");
  scene = scene_;
  scene.objects[0].header.stamp.sec = 100;
  scene.objects[0].header.stamp.nsec = 4000000000U;  // not normalised by deserialisation
  error = errorOf(scene);
  EXPECT_EQ(error.object(), "a");
  EXPECT_EQ(error.field(), "header.stamp");
  scene = scene_;
  scene.header.stamp.sec = kMaxStampSec;  // the last stamp accepted
  EXPECT_NO_THROW(SceneConverter(models_, world_, "map").convert(scene, cameraLookup()));
}

TEST_F(SceneConverterTest, IdsWithControlCharactersAreRejectedAndEscaped)
{
  // A NUL byte truncated the message at what() (a C string).
  SceneHypotheses scene = scene_;
  scene.objects[1].object_id = std::string("cube\0_b", 7);
  core::InputError error = errorOf(scene);
  EXPECT_EQ(error.field(), "object_id");
  std::string message = error.what();
  EXPECT_EQ(message.find('\0'), std::string::npos);
  EXPECT_NE(message.find("cube\\x00_b"), std::string::npos) << message;
  EXPECT_NE(message.find("control character"), std::string::npos) << message;

  scene = scene_;
  scene.objects[0].header.frame_id = std::string("cam\0era", 7);
  error = errorOf(scene);
  EXPECT_EQ(error.field(), "header.frame_id");
  EXPECT_NE(std::string(error.what()).find("cam\\x00era"), std::string::npos) << error.what();

  scene = scene_;
  scene.objects[0].model = std::string("cu\0be", 5);
  message = errorOf(scene).what();
  EXPECT_NE(message.find("cu\\x00be"), std::string::npos) << message;
  EXPECT_NE(message.find("is unknown"), std::string::npos) << message;

  scene = scene_;
  scene.objects[0].object_id = scene.objects[1].object_id = std::string("d\0up", 4);
  message = errorOf(scene).what();
  EXPECT_NE(message.find("d\\x00up"), std::string::npos) << message;
}

TEST_F(SceneConverterTest, FrameOwnersAreNamedByIdAsWellAsIndex)
{
  // On topics the assembled order is not the order sent, so the index alone would mislead.
  scene_.objects[1].header.frame_id = "a";
  const std::string message = errorOf(scene_).what();
  EXPECT_NE(message.find("objects[1].header.frame_id (object 'b')"), std::string::npos) << message;
}

}  // namespace
}  // namespace physics_mapper
