/**
 * @file physics_parameters_test.cpp
 * @brief PhysicsParameters::validate names the bad parameter; the defaults are those documented.
 */
#include "physics_mapper/core/physics/physics_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(PhysicsParametersTest, DefaultsAreValidAndDocumented)
{
  const PhysicsParameters p;
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.penetration_threshold_m, 0.005);
  EXPECT_DOUBLE_EQ(p.jitter_threshold, 0.02);
  EXPECT_DOUBLE_EQ(p.settle_time_sec, 0.5);
  EXPECT_GT(p.time_step_sec, 0.0);
  EXPECT_LE(p.time_step_sec, p.settle_time_sec);
  EXPECT_DOUBLE_EQ(p.gravity, 9.81);
}

struct BadValue
{
  const char* name;
  std::function<void(PhysicsParameters*)> set;
};

TEST(PhysicsParametersTest, BadValuesAreNamed)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadValue> cases{
      {"penetration_threshold_m", [](PhysicsParameters* p) { p->penetration_threshold_m = 0.0; }},
      {"penetration_threshold_m", [](PhysicsParameters* p) { p->penetration_threshold_m = -0.01; }},
      {"penetration_threshold_m", [nan](PhysicsParameters* p) { p->penetration_threshold_m = nan; }},
      {"jitter_threshold", [](PhysicsParameters* p) { p->jitter_threshold = 0.0; }},
      {"jitter_threshold", [](PhysicsParameters* p) { p->jitter_threshold = -1.0; }},
      {"jitter_threshold", [inf](PhysicsParameters* p) { p->jitter_threshold = inf; }},
      {"settle_time_sec", [](PhysicsParameters* p) { p->settle_time_sec = 0.0; }},
      {"settle_time_sec", [nan](PhysicsParameters* p) { p->settle_time_sec = nan; }},
      {"time_step_sec", [](PhysicsParameters* p) { p->time_step_sec = 0.0; }},
      {"time_step_sec", [](PhysicsParameters* p) { p->time_step_sec = -0.001; }},
      {"time_step_sec", [](PhysicsParameters* p) { p->time_step_sec = 1.0; }},  // > settle_time_sec
      {"gravity", [nan](PhysicsParameters* p) { p->gravity = nan; }},
  };
  for (const auto& c : cases)
  {
    PhysicsParameters p;
    c.set(&p);
    const std::string message = p.validate();
    EXPECT_NE(message, "") << c.name;
    EXPECT_NE(message.find(c.name), std::string::npos) << "message '" << message << "' should name " << c.name;
  }
}

TEST(PhysicsParametersTest, CrossFieldConditionsAreNamed)
{
  PhysicsParameters p;
  p.rest_tolerance_m = 0.05;  // above jitter_threshold 0.02
  EXPECT_EQ(p.validate(), "rest_tolerance_m is 0.05, must be in [0, 10] m and <= jitter_threshold");
  p = PhysicsParameters();
  p.settle_time_sec = 60.0;
  p.time_step_sec = 1e-5;
  EXPECT_EQ(p.validate(), "settle_time_sec / time_step_sec is 6e+06, must be at most 1e6 steps");
}

TEST(PhysicsParametersTest, TheSeedIsAnUnsigned32BitInteger)
{
  Value values = Value::map("physics", '.');
  values.set("seed", Value::integer(-1));
  PhysicsParameters p;
  EXPECT_THROW(PhysicsParameters::fields().load(values, &p), SchemaError);
  values.set("seed", Value::integer(4294967296));
  PhysicsParameters::fields().load(values, &p);
  EXPECT_EQ(p.validate(), "seed is 4294967296, must be in [0, 4294967295]");
  values.set("seed", Value::number(7.0));
  PhysicsParameters::fields().load(values, &p);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.validate(), "");
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
