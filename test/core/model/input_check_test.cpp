/**
 * @file input_check_test.cpp
 * @brief InputCheck and InputError: every bad value is caught before ODE (whose debug build
 * aborts on it) and the error names the object, the hypothesis and the field.
 */
#include "physics_mapper/core/model/input_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/** @brief An estimate at `mean` with 1 cm and 0.01 rad standard deviations, no correlation. */
PoseEstimate estimateAt(const Pose& mean)
{
  PoseEstimate e;
  e.mean = mean;
  e.covariance.diagonal() << 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4;
  return e;
}

/** @brief A valid scene: cube_a (3 hypotheses), cube_b (2, and an estimate) and the hole block. */
Scene baseScene()
{
  Scene scene;
  scene.static_world.objects.push_back(test::holeBlock());
  scene.objects.push_back(test::cubeObject(
      "cube_a", {Hypothesis(at(1, 0, 0.1), 0.5), Hypothesis(at(1, 0.5, 0.1), 0.3), Hypothesis(at(1, 1, 0.1), 0.2)}));
  scene.objects.push_back(test::cubeObject("cube_b", {Hypothesis(at(2, 0, 0.1), 0.6), Hypothesis(at(2, 1, 0.1), 0.4)}));
  scene.objects.back().estimate.push_back(estimateAt(at(2, 0.4, 0.1)));
  return scene;
}

struct BadInput
{
  std::string what;
  std::function<void(Scene*)> spoil;
  std::string object;      ///< expected InputError::object(); "*": any (no object to name)
  int hypothesis;          ///< expected InputError::hypothesis()
  std::string field_part;  ///< expected to appear in InputError::field()
};

std::vector<BadInput> badInputs()
{
  return {
      {"NaN position", [](Scene* s) { s->objects[1].hypotheses[1].pose.position.x() = kNan; }, "cube_b", 1, "position"},
      {"Inf position", [](Scene* s) { s->objects[0].hypotheses[2].pose.position.z() = kInf; }, "cube_a", 2, "position"},
      {"-Inf position", [](Scene* s) { s->objects[0].hypotheses[0].pose.position.y() = -kInf; }, "cube_a", 0,
       "position"},
      {"zero quaternion",
       [](Scene* s) { s->objects[0].hypotheses[2].pose.orientation = Eigen::Quaterniond(0, 0, 0, 0); }, "cube_a", 2,
       "orientation"},
      {"NaN quaternion",
       [](Scene* s) { s->objects[1].hypotheses[0].pose.orientation = Eigen::Quaterniond(kNan, 0, 0, 0); }, "cube_b", 0,
       "orientation"},
      {"quaternion 2% long",
       [](Scene* s) { s->objects[1].hypotheses[1].pose.orientation = Eigen::Quaterniond(1.02, 0, 0, 0); }, "cube_b", 1,
       "orientation"},
      {"quaternion 2% short",
       [](Scene* s)
       {
         Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()));
         q.coeffs() *= 0.98;
         s->objects[0].hypotheses[1].pose.orientation = q;
       },
       "cube_a", 1, "orientation"},
      {"x beyond 1 km", [](Scene* s) { s->objects[0].hypotheses[1].pose.position.x() = 1000.5; }, "cube_a", 1,
       "position"},
      {"z beyond -1 km", [](Scene* s) { s->objects[1].hypotheses[0].pose.position.z() = -2000.0; }, "cube_b", 0,
       "position"},
      {"zero box size", [](Scene* s) { s->objects[0].model.primitives[0].dimensions.y() = 0.0; }, "cube_a", -1,
       "dimensions"},
      {"negative box size", [](Scene* s) { s->objects[1].model.primitives[0].dimensions.x() = -0.2; }, "cube_b", -1,
       "dimensions"},
      {"box size below 1e-4", [](Scene* s) { s->objects[1].model.primitives[0].dimensions.z() = 5e-5; }, "cube_b", -1,
       "dimensions"},
      {"box size above 100 m", [](Scene* s) { s->objects[0].model.primitives[0].dimensions.x() = 150.0; }, "cube_a", -1,
       "dimensions"},
      {"NaN box size", [](Scene* s) { s->objects[0].model.primitives[0].dimensions.z() = kNan; }, "cube_a", -1,
       "dimensions"},
      {"zero sphere radius", [](Scene* s) { s->objects[1].model.primitives[0] = Primitive::sphere(0.0); }, "cube_b", -1,
       "dimensions"},
      {"negative cylinder length",
       [](Scene* s) { s->objects[0].model.primitives[0] = Primitive::cylinder(0.05, -0.1); }, "cube_a", -1,
       "dimensions"},
      {"NaN primitive pose", [](Scene* s) { s->objects[1].model.primitives[0].pose.position.x() = kNan; }, "cube_b", -1,
       "primitives"},
      {"no primitives", [](Scene* s) { s->objects[1].model.primitives.clear(); }, "cube_b", -1, "primitives"},
      {"zero mass", [](Scene* s) { s->objects[0].model.mass = 0.0; }, "cube_a", -1, "mass"},
      {"negative mass", [](Scene* s) { s->objects[1].model.mass = -1.0; }, "cube_b", -1, "mass"},
      {"NaN mass", [](Scene* s) { s->objects[1].model.mass = kNan; }, "cube_b", -1, "mass"},
      {"negative friction", [](Scene* s) { s->objects[0].model.friction = -0.5; }, "cube_a", -1, "friction"},
      {"negative probability", [](Scene* s) { s->objects[0].hypotheses[1].probability = -0.1; }, "cube_a", 1,
       "probability"},
      {"NaN probability", [](Scene* s) { s->objects[1].hypotheses[0].probability = kNan; }, "cube_b", 0, "probability"},
      {"Inf probability", [](Scene* s) { s->objects[1].hypotheses[1].probability = kInf; }, "cube_b", 1, "probability"},
      {"empty hypothesis list", [](Scene* s) { s->objects[1].hypotheses.clear(); }, "cube_b", -1, "hypotheses"},
      {"duplicate id", [](Scene* s) { s->objects[1].id = "cube_a"; }, "cube_a", -1, "id"},
      {"empty id", [](Scene* s) { s->objects[1].id = ""; }, "*", -1, "id"},
      {"bad static primitive", [](Scene* s) { s->static_world.objects[0].primitives[2].dimensions.x() = -0.01; },
       "hole_block", -1, "primitives"},
      {"NaN static pose", [](Scene* s) { s->static_world.objects[0].pose.position.y() = kNan; }, "hole_block", -1,
       "pose"},
      {"static object beyond 1 km", [](Scene* s) { s->static_world.objects[0].pose.position.x() = 5000.0; },
       "hole_block", -1, "pose"},
      {"NaN ground height", [](Scene* s) { s->static_world.ground_height = kNan; }, "*", -1, "ground"},
      // The estimator's own distribution (SceneObject::estimate).
      {"two estimates",
       [](Scene* s) { s->objects[1].estimate.assign(2, estimateAt(s->objects[1].hypotheses[0].pose)); }, "cube_b", -1,
       "estimate"},
      {"NaN estimate position", [](Scene* s) { s->objects[1].estimate.front().mean.position.x() = kNan; }, "cube_b", -1,
       "estimate[0].pose.position.x"},
      {"zero estimate quaternion",
       [](Scene* s) { s->objects[1].estimate.front().mean.orientation = Eigen::Quaterniond(0, 0, 0, 0); }, "cube_b", -1,
       "estimate[0].pose.orientation"},
      {"NaN estimate covariance", [](Scene* s) { s->objects[1].estimate.front().covariance(4, 4) = kNan; }, "cube_b",
       -1, "estimate[0].covariance[28]"},
      {"Inf estimate covariance", [](Scene* s) { s->objects[1].estimate.front().covariance(0, 1) = kInf; }, "cube_b",
       -1, "estimate[0].covariance[1]"},
      {"asymmetric estimate covariance", [](Scene* s) { s->objects[1].estimate.front().covariance(0, 1) = 1e-4; },
       "cube_b", -1, "estimate[0].covariance"},
      {"indefinite estimate covariance",
       [](Scene* s)
       {
         Eigen::Matrix<double, 6, 6>& c = s->objects[1].estimate.front().covariance;
         c(0, 1) = c(1, 0) = 2e-4;  // |off-diagonal| above sqrt(1e-4 * 1e-4)
       },
       "cube_b", -1, "estimate[0].covariance"},
      {"negative estimate variance", [](Scene* s) { s->objects[1].estimate.front().covariance(2, 2) = -1e-3; },
       "cube_b", -1, "estimate[0].covariance"},
  };
}

TEST(InputErrorTest, CarriesItsPartsAndAReadableMessage)
{
  const InputError error("cube_2", 4, "pose.orientation", "quaternion norm 0");
  EXPECT_EQ(error.object(), "cube_2");
  EXPECT_EQ(error.hypothesis(), 4);
  EXPECT_EQ(error.field(), "pose.orientation");
  EXPECT_EQ(error.problem(), "quaternion norm 0");
  const std::string message = error.what();
  EXPECT_NE(message.find("cube_2"), std::string::npos) << message;
  EXPECT_NE(message.find("4"), std::string::npos) << message;
  EXPECT_NE(message.find("pose.orientation"), std::string::npos) << message;
  EXPECT_NE(message.find("quaternion norm 0"), std::string::npos) << message;
  const std::runtime_error& base = error;  // catchable as a standard exception
  EXPECT_STREQ(base.what(), error.what());
}

TEST(InputCheckTest, BaseSceneIsAccepted)
{
  EXPECT_NO_THROW(InputCheck::sanitise(baseScene()));
  EXPECT_NO_THROW(PhysicsValidator(baseScene(), PhysicsParameters()));
}

TEST(InputCheckTest, EstimateIsSanitised)
{
  // A nearly unit quaternion is normalised, a covariance symmetric to rounding is made exactly
  // symmetric, a zero (degenerate) covariance is positive semi-definite.
  Scene scene = baseScene();
  scene.objects[1].estimate.front().mean.orientation = Eigen::Quaterniond(1.004, 0, 0, 0);
  scene.objects[1].estimate.front().covariance(0, 1) = 1e-6;
  scene.objects[1].estimate.front().covariance(1, 0) = 1e-6 + 1e-15;
  const Scene out = InputCheck::sanitise(scene);
  ASSERT_EQ(out.objects[1].estimate.size(), 1u);
  EXPECT_NEAR(out.objects[1].estimate.front().mean.orientation.norm(), 1.0, 1e-12);
  const Eigen::Matrix<double, 6, 6>& c = out.objects[1].estimate.front().covariance;
  EXPECT_EQ(c(0, 1), c(1, 0));
  scene.objects[1].estimate.front().covariance.setZero();
  EXPECT_NO_THROW(InputCheck::sanitise(scene));
  scene.objects[1].estimate.clear();
  EXPECT_NO_THROW(InputCheck::sanitise(scene));
}

TEST(InputCheckTest, EveryBadValueIsNamed)
{
  for (const BadInput& bad : badInputs())
  {
    Scene scene = baseScene();
    bad.spoil(&scene);
    try
    {
      InputCheck::sanitise(scene);
      ADD_FAILURE() << bad.what << ": accepted";
    }
    catch (const InputError& e)
    {
      if (bad.object != "*")
      {
        EXPECT_EQ(e.object(), bad.object) << bad.what << ": " << e.what();
      }
      EXPECT_EQ(e.hypothesis(), bad.hypothesis) << bad.what << ": " << e.what();
      EXPECT_NE(e.field().find(bad.field_part), std::string::npos)
          << bad.what << ": field '" << e.field() << "' should mention " << bad.field_part;
      EXPECT_FALSE(e.problem().empty()) << bad.what;
    }
    catch (const std::exception& e)
    {
      ADD_FAILURE() << bad.what << ": threw something other than InputError: " << e.what();
    }
  }
}

TEST(InputCheckTest, EmptySceneIsRejected)
{
  Scene scene;
  try
  {
    InputCheck::sanitise(scene);
    ADD_FAILURE() << "an empty scene was accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "");
    EXPECT_EQ(e.hypothesis(), -1);
    EXPECT_FALSE(e.field().empty());
  }
  EXPECT_THROW(PhysicsValidator(scene, PhysicsParameters()), InputError);
  EXPECT_THROW(ConfigurationSearch(scene, PhysicsParameters(), SearchParameters()), InputError);
}

// ODE's debug build aborts (exit 134) on zero quaternions, zero masses, bad sizes and huge
// coordinates. Each bad scene is handed to the validator and the search in a child process: the
// child must end normally with the InputError caught, never by a signal.
void constructOrExit(const Scene& scene)
{
  int code = 0;
  try
  {
    PhysicsValidator validator(scene, PhysicsParameters());
    code |= 1;  // accepted: wrong
  }
  catch (const InputError&)
  {
  }
  try
  {
    ConfigurationSearch search(scene, PhysicsParameters(), SearchParameters());
    search.run();
    code |= 2;
  }
  catch (const InputError&)
  {
  }
  std::exit(code);
}

TEST(InputCheckDeathTest, BadValuesNeverAbortTheProcess)
{
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  for (const BadInput& bad : badInputs())
  {
    Scene scene = baseScene();
    bad.spoil(&scene);
    EXPECT_EXIT(constructOrExit(scene), ::testing::ExitedWithCode(0), "") << bad.what;
  }
  EXPECT_EXIT(constructOrExit(Scene()), ::testing::ExitedWithCode(0), "") << "empty scene";
}

TEST(InputCheckDeathTest, MassTooSmallForOdeIsRejectedNotAborted)
{
  // A positive but subnormal mass passes "mass > 0" yet makes dBodySetMass abort (dMassCheck:
  // the inertia underflows). The check must stop it with an InputError naming the mass.
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  for (double mass : {1e-310, 5e-324})
  {
    Scene scene = baseScene();
    scene.objects[1].model.mass = mass;
    EXPECT_EXIT(constructOrExit(scene), ::testing::ExitedWithCode(0), "") << "mass " << mass;
    try
    {
      InputCheck::sanitise(scene);
      ADD_FAILURE() << "mass " << mass << " accepted";
    }
    catch (const InputError& e)
    {
      EXPECT_EQ(e.object(), "cube_b");
      EXPECT_NE(e.field().find("mass"), std::string::npos) << e.field();
    }
  }
}

TEST(InputCheckTest, NearlyUnitQuaternionIsNormalised)
{
  Scene scene = baseScene();
  Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()));
  const Eigen::Quaterniond unit = q;
  q.coeffs() *= 1.005;  // 0.5% long: accepted
  scene.objects[0].hypotheses[1].pose.orientation = q;
  Eigen::Quaterniond shorter(1.0, 0.0, 0.0, 0.0);
  shorter.coeffs() *= 0.995;
  scene.objects[1].hypotheses[0].pose.orientation = shorter;
  Scene clean;
  ASSERT_NO_THROW(clean = InputCheck::sanitise(scene));
  const Eigen::Quaterniond& q1 = clean.objects[0].hypotheses[1].pose.orientation;
  EXPECT_NEAR(q1.norm(), 1.0, 1e-12);
  EXPECT_NEAR(angularDistance(q1, unit), 0.0, 1e-7) << "normalising keeps the rotation";
  EXPECT_NEAR(clean.objects[1].hypotheses[0].pose.orientation.norm(), 1.0, 1e-12);
  // Everything else passes through unchanged.
  EXPECT_EQ(clean.objects.size(), scene.objects.size());
  EXPECT_EQ(clean.objects[0].id, "cube_a");
  EXPECT_EQ(clean.objects[0].hypotheses[2].pose.position, scene.objects[0].hypotheses[2].pose.position);
  EXPECT_EQ(clean.objects[1].hypotheses[1].probability, 0.4);
  // The validator works on the sanitised scene.
  PhysicsValidator validator(scene, PhysicsParameters());
  EXPECT_NEAR(validator.scene().objects[0].hypotheses[1].pose.orientation.norm(), 1.0, 1e-12);
}

TEST(InputCheckTest, LimitsThemselvesAreAccepted)
{
  Scene scene = baseScene();
  scene.objects[0].hypotheses[0].pose.position = Eigen::Vector3d(999.0, -999.0, 999.0);
  scene.objects[1].model.primitives[0].dimensions = Eigen::Vector3d(2e-4, 50.0, 0.2);
  EXPECT_NO_THROW(InputCheck::sanitise(scene));
}

TEST(InputCheckTest, ZeroProbabilityIsAccepted)
{
  // Only negative and non-finite probabilities are errors; a particle may carry weight 0.
  Scene scene = baseScene();
  scene.objects[1].hypotheses[0].probability = 0.0;
  EXPECT_NO_THROW(InputCheck::sanitise(scene));
}

TEST(InputCheckTest, CheckPoseAndCheckRangeNameTheirArguments)
{
  Pose bad;
  bad.position.x() = kNan;
  try
  {
    InputCheck::checkPose(bad, "thing", 7, "pose");
    ADD_FAILURE() << "NaN accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "thing");
    EXPECT_EQ(e.hypothesis(), 7);
    EXPECT_NE(e.field().find("pose"), std::string::npos);
  }
  Pose fine;
  fine.orientation = Eigen::Quaterniond(0.0, 0.0, 0.0, 1.004);
  const Pose clean = InputCheck::checkPose(fine, "thing", 0, "pose");
  EXPECT_NEAR(clean.orientation.norm(), 1.0, 1e-12);
  EXPECT_NEAR(clean.orientation.z(), 1.0, 1e-12);

  EXPECT_NO_THROW(InputCheck::checkRange(0.5, 0.0, 1.0, "o", 1, "f"));
  EXPECT_NO_THROW(InputCheck::checkRange(0.0, 0.0, 1.0, "o", 1, "f"));
  EXPECT_NO_THROW(InputCheck::checkRange(1.0, 0.0, 1.0, "o", 1, "f"));
  EXPECT_THROW(InputCheck::checkRange(1.5, 0.0, 1.0, "o", 1, "f"), InputError);
  EXPECT_THROW(InputCheck::checkRange(-0.1, 0.0, 1.0, "o", 1, "f"), InputError);
  EXPECT_THROW(InputCheck::checkRange(kNan, 0.0, 1.0, "o", 1, "f"), InputError);
  try
  {
    InputCheck::checkRange(2.0, 0.0, 1.0, "obj", 3, "mass");
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "obj");
    EXPECT_EQ(e.hypothesis(), 3);
    EXPECT_EQ(e.field(), "mass");
  }
}

TEST(InputCheckTest, BadStaticCompoundNeverReachesOde)
{
  // A hole as large as the block: either the factory refuses it or the check does.
  bool rejected = false;
  try
  {
    Scene scene = baseScene();
    scene.static_world.objects.push_back(StaticObject::squareHoleBlock("bad_block", 0.1, 0.1, 0.1));
    InputCheck::sanitise(scene);
  }
  catch (const InputError& e)
  {
    rejected = true;
  }
  EXPECT_TRUE(rejected);
}

TEST(InputCheckTest, StaticObjectMayNotBeCalledGround)
{
  Scene scene = baseScene();
  StaticObject block = StaticObject::squareHoleBlock("ground", 0.2, 0.05, 0.1);
  scene.static_world.objects.push_back(block);
  try
  {
    InputCheck::sanitise(scene);
    ADD_FAILURE() << "a static object named ground was accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "ground");
    EXPECT_EQ(e.field(), "id");
  }
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
