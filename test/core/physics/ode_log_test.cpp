// Tests of OdeLog: ODE's messages reach the installed sink.
#include "physics_mapper/core/physics/ode_log.h"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(OdeLogTest, MessagesReachTheSinkAndStderrOtherwise)
{
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());  // initialises ODE
  int code = 0;
  std::string text;
  OdeLog::setSink(
      [&](int c, const std::string& m)
      {
        code = c;
        text = m;
      });
  dMessage(7, "LCP internal error, s <= 0 (s=%.4e)", -1.5);
  EXPECT_EQ(code, 7);
  EXPECT_EQ(text, "LCP internal error, s <= 0 (s=-1.5000e+00)");
  OdeLog::setSink(OdeLog::Sink());
  code = 0;
  dMessage(8, "to stderr");
  EXPECT_EQ(code, 0) << "the removed sink is not called";
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
