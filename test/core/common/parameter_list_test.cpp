/**
 * @file parameter_list_test.cpp
 * @brief ParameterList and ParameterField on a small settings struct: loading by name from a
 * Value map, type errors naming the key, validate() messages naming the parameter, its value
 * and its requirement, nested structs under their own names and checks.
 */
#include "physics_mapper/core/common/parameter_list.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
namespace
{
enum class Mode
{
  kSlow,
  kFast
};

std::string modeText(Mode mode)
{
  return mode == Mode::kSlow ? "slow" : "fast";
}

struct Inner
{
  double gain = 0.5;
  static const ParameterList<Inner>& fields()
  {
    static const ParameterList<Inner> list = []
    {
      ParameterList<Inner> f;
      f.add(numberParameter("gain", &Inner::gain).range(ParameterRange::closed(0.0, 1.0)));
      return f;
    }();
    return list;
  }
};

struct Settings
{
  double budget_sec = 1.0;
  double step_sec = 0.1;
  std::size_t count = 3;
  bool on = true;
  std::string frame = "map";
  Mode mode = Mode::kFast;
  std::vector<std::string> topics;
  Inner inner;
};

ParameterList<Settings> settingsFields()
{
  ParameterList<Settings> f(":");
  f.add(numberParameter("budget_sec", &Settings::budget_sec)
            .unit("s")
            .range(ParameterRange::aboveUpTo(0.0, 10.0))
            .note("the anytime budget"));
  f.add(numberParameter("step_sec", &Settings::step_sec)
            .unit("s")
            .range(ParameterRange::closed(0.0, 1.0))
            .also("<= budget_sec", [](const Settings& s) { return s.step_sec <= s.budget_sec; }));
  f.add(integerParameter("count", &Settings::count).range(ParameterRange::closed(0.0, 100.0)));
  f.add(boolParameter("on", &Settings::on));
  f.add(stringParameter("frame", &Settings::frame).choices({"map", "odom"}));
  f.add(enumParameter("mode", &Settings::mode, {Mode::kSlow, Mode::kFast}, modeText));
  f.add(stringListParameter("topics", &Settings::topics));
  f.check([](const Settings& s) { return s.topics.size() > 2 ? "topics: at most 2" : ""; });
  f.nest(&Settings::inner, Inner::fields());
  f.reconfigurable({"budget_sec", "gain"});
  return f;
}

Value map(const std::string& key = "/ns")
{
  return Value::map(key);
}

/** @brief The problem of the SchemaError that `load` throws, prefixed with its key. */
std::string loadError(const Value& values)
{
  Settings s;
  try
  {
    settingsFields().load(values, &s);
  }
  catch (const SchemaError& error)
  {
    return error.what();
  }
  return "";
}

TEST(ParameterListTest, DefaultsAreTheStructsOwn)
{
  const ParameterList<Settings> f = settingsFields();
  const Settings defaults;
  EXPECT_EQ(f.get("budget_sec").get(defaults), Value::number(1.0));
  EXPECT_EQ(f.get("count").get(defaults), Value::integer(3));
  EXPECT_EQ(f.get("mode").get(defaults), Value::string("fast"));
  EXPECT_EQ(f.get("gain").get(defaults), Value::number(0.5));
  EXPECT_EQ(f.validate(defaults), "");
}

TEST(ParameterListTest, LoadsWhatTheMapHasByName)
{
  Value values = map();
  values.set("budget_sec", Value::number(2.5));
  values.set("count", Value::integer(7));
  values.set("mode", Value::string("slow"));
  values.set("topics", Value::list()).append(Value::string("a"));
  values.set("gain", Value::number(0.25));
  values.set("unknown", Value::number(1.0));
  Settings s;
  settingsFields().load(values, &s);
  EXPECT_EQ(s.budget_sec, 2.5);
  EXPECT_EQ(s.count, 7u);
  EXPECT_EQ(s.mode, Mode::kSlow);
  EXPECT_EQ(s.topics, std::vector<std::string>{"a"});
  EXPECT_EQ(s.inner.gain, 0.25);
  EXPECT_EQ(s.step_sec, 0.1);  // absent: kept
  EXPECT_TRUE(s.on);
}

TEST(ParameterListTest, TypeErrorsNameTheKey)
{
  Value values = map();
  values.set("budget_sec", Value::string("long"));
  EXPECT_EQ(loadError(values), "/ns/budget_sec: must be a number, got a string");
  values = map();
  values.set("count", Value::number(2.5));
  EXPECT_EQ(loadError(values), "/ns/count: must be an integer, got 2.5");
  values = map();
  values.set("count", Value::integer(-1));
  EXPECT_EQ(loadError(values), "/ns/count: is -1, must be in [0, 100]");
  values = map();
  values.set("mode", Value::string("medium"));
  EXPECT_EQ(loadError(values), "/ns/mode: is 'medium', must be slow or fast");
  values = map();
  values.set("on", Value::integer(1));
  EXPECT_EQ(loadError(values), "/ns/on: must be true or false, got an integer");
  EXPECT_EQ(loadError(Value::number(1.0, "/ns")), "/ns: must be a dictionary, got a number");
  values = map();
  values.set("count", Value::number(4.0));  // an integral number is an integer
  EXPECT_EQ(loadError(values), "");
}

TEST(ParameterListTest, ValidateNamesTheValueAndTheRequirement)
{
  const ParameterList<Settings> f = settingsFields();
  Settings s;
  s.budget_sec = 0.0;
  EXPECT_EQ(f.validate(s), "budget_sec is 0: must be in (0, 10] s (the anytime budget)");
  s = Settings();
  s.step_sec = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.validate(s), "step_sec is nan: must be in [0, 1] s and <= budget_sec");
  s = Settings();
  s.budget_sec = 0.5;
  s.step_sec = 0.75;
  EXPECT_EQ(f.validate(s), "step_sec is 0.75: must be in [0, 1] s and <= budget_sec");
  s = Settings();
  s.count = 101;
  EXPECT_EQ(f.validate(s), "count is 101: must be in [0, 100]");
  s = Settings();
  s.frame = "world";
  EXPECT_EQ(f.validate(s), "frame is 'world': must be map or odom");
  s = Settings();
  s.topics = {"a", "b", "c"};
  EXPECT_EQ(f.validate(s), "topics: at most 2");
}

TEST(ParameterListTest, ANestedStructIsCheckedByItsOwnList)
{
  const ParameterList<Settings> f = settingsFields();
  Settings s;
  s.inner.gain = 2.0;
  EXPECT_EQ(f.validate(s), "gain is 2, must be in [0, 1]");  // Inner's separator
  s.budget_sec = -1.0;
  EXPECT_EQ(f.validate(s).rfind("budget_sec", 0), 0u) << "the first failing check is reported";
}

TEST(ParameterListTest, SpecsDescribeTheParameters)
{
  const ParameterList<Settings> f = settingsFields();
  EXPECT_EQ(f.fields().size(), 8u);
  EXPECT_EQ(f.get("budget_sec").spec().rangeText(), "(0, 10]");
  EXPECT_EQ(f.get("step_sec").spec().rangeText(), "[0, 1] and <= budget_sec");
  EXPECT_EQ(f.get("mode").spec().rangeText(), "slow | fast");
  EXPECT_EQ(f.get("on").spec().rangeText(), "");
  EXPECT_EQ(toString(f.get("topics").spec().type), "string list");
  EXPECT_TRUE(f.get("budget_sec").spec().reconfigurable);
  EXPECT_TRUE(f.get("gain").spec().reconfigurable);
  EXPECT_FALSE(f.get("count").spec().reconfigurable);
  EXPECT_EQ(f.find("nothing"), nullptr);
  EXPECT_THROW(f.get("nothing"), std::logic_error);
  ParameterList<Settings> g;
  EXPECT_THROW(g.reconfigurable({"budget_sec"}), std::logic_error);
  EXPECT_THROW(g.nest(&Settings::inner, Inner::fields(), {"loss"}), std::logic_error);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
