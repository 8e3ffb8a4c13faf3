/**
 * @file search_parameters_test.cpp
 * @brief SearchParameters: defaults, validate() and the text forms of the enums.
 */
#include "physics_mapper/core/search/search_parameters.h"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(SearchParametersTest, DefaultsAreValidAndDocumented)
{
  const SearchParameters p;
  EXPECT_EQ(p.validate(), "");
  EXPECT_DOUBLE_EQ(p.probability_threshold, 0.0);
  EXPECT_DOUBLE_EQ(p.time_budget_sec, 1.0);
  EXPECT_EQ(p.max_configurations, 10000u);
  EXPECT_EQ(p.selection, Selection::kMinJitter);
  EXPECT_EQ(p.strategy, Strategy::kFast);
  EXPECT_FALSE(p.normalise_probabilities);
}

TEST(SearchParametersTest, BadValuesAreNamed)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case
  {
    const char* name;
    double threshold;
    double budget;
  };
  for (const Case& c :
       {Case{"probability_threshold", -0.1, 1.0}, Case{"probability_threshold", nan, 1.0},
        Case{"time_budget_sec", 0.0, 0.0}, Case{"time_budget_sec", 0.0, -1.0}, Case{"time_budget_sec", 0.0, nan}})
  {
    SearchParameters p;
    p.probability_threshold = c.threshold;
    p.time_budget_sec = c.budget;
    const std::string message = p.validate();
    EXPECT_NE(message.find(c.name), std::string::npos) << "'" << message << "' should name " << c.name;
  }
}

TEST(SearchParametersTest, TheListHasEveryParameterOnceWithItsDefault)
{
  const ParameterList<SearchParameters>& fields = SearchParameters::fields();
  std::set<std::string> names;
  for (const auto& field : fields.fields())
    EXPECT_TRUE(names.insert(field.name()).second) << field.name() << " listed twice";
  for (const char* name :
       {"probability_threshold", "time_budget_sec", "max_configurations", "jitter_bound", "min_depth_fit", "refine",
        "refine_max_iterations", "propose_hypotheses", "propose_mean_share"})
    EXPECT_EQ(names.count(name), 1u) << name;
  const SearchParameters defaults;
  EXPECT_EQ(fields.get("jitter_bound").get(defaults), Value::boolean(false)) << "off in the core";
  EXPECT_EQ(fields.get("selection").get(defaults), Value::string("min_jitter"));
  EXPECT_EQ(fields.get("refine_max_iterations").get(defaults), Value::integer(40));
  EXPECT_EQ(fields.get("propose_hypotheses").get(defaults), Value::list());
}

TEST(SearchParametersTest, LoadsByNameIncludingRefineAndProposals)
{
  Value values = Value::map("search", '.');
  values.set("time_budget_sec", Value::number(2.0));
  values.set("selection", Value::string("max_probability"));
  values.set("refine_max_iterations", Value::integer(5));
  values.set("propose_hypotheses", Value::list()).append(Value::string("settled"));
  SearchParameters p;
  SearchParameters::fields().load(values, &p);
  EXPECT_EQ(p.time_budget_sec, 2.0);
  EXPECT_EQ(p.selection, Selection::kMaxProbability);
  EXPECT_EQ(p.refine.max_iterations, 5u);
  EXPECT_TRUE(p.propose.settled);
  EXPECT_FALSE(p.propose.mean);
  values.set("strategy", Value::string("slow"));
  try
  {
    SearchParameters::fields().load(values, &p);
    ADD_FAILURE() << "an unknown strategy was accepted";
  }
  catch (const SchemaError& error)
  {
    EXPECT_STREQ(error.what(), "search.strategy: is 'slow', must be fast or paper");
  }
}

TEST(SearchParametersTest, MessagesNameValueAndRange)
{
  SearchParameters p;
  p.time_budget_sec = 0.0;
  EXPECT_EQ(p.validate(), "time_budget_sec is 0, must be in (0, 3600] s");
  p = SearchParameters();
  p.refine.step_fraction = 2.0;
  EXPECT_EQ(p.validate(), "refine_step_fraction is 2, must be in [0.001, 1]");
  p = SearchParameters();
  p.propose.max_settled_configurations = 1001;
  EXPECT_EQ(p.validate(), "propose_max_settled is 1001, must be in [0, 1000]");
}

TEST(SearchParametersTest, NoNodeLimitIsValid)
{
  SearchParameters p;
  p.max_configurations = 0;
  EXPECT_EQ(p.validate(), "");
}

TEST(SearchParametersTest, EnumsRoundTripThroughText)
{
  EXPECT_EQ(toString(Selection::kMinJitter), "min_jitter");
  EXPECT_EQ(toString(Selection::kMaxProbability), "max_probability");
  EXPECT_EQ(toString(Strategy::kPaper), "paper");
  EXPECT_EQ(toString(Strategy::kFast), "fast");
  for (Selection s : {Selection::kMinJitter, Selection::kMaxProbability})
  {
    Selection parsed = s == Selection::kMinJitter ? Selection::kMaxProbability : Selection::kMinJitter;
    ASSERT_TRUE(parseSelection(toString(s), &parsed));
    EXPECT_EQ(parsed, s);
  }
  for (Strategy s : {Strategy::kPaper, Strategy::kFast})
  {
    Strategy parsed = s == Strategy::kPaper ? Strategy::kFast : Strategy::kPaper;
    ASSERT_TRUE(parseStrategy(toString(s), &parsed));
    EXPECT_EQ(parsed, s);
  }
}

TEST(SearchParametersTest, UnknownTextIsRejected)
{
  Selection selection = Selection::kMaxProbability;
  Strategy strategy = Strategy::kPaper;
  EXPECT_FALSE(parseSelection("best", &selection));
  EXPECT_FALSE(parseSelection("", &selection));
  EXPECT_FALSE(parseStrategy("slow", &strategy));
  EXPECT_EQ(selection, Selection::kMaxProbability);
  EXPECT_EQ(strategy, Strategy::kPaper);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
