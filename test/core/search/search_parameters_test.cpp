/**
 * @file search_parameters_test.cpp
 * @brief SearchParameters: defaults, validate() and the text forms of the enums.
 */
#include "physics_mapper/core/search/search_parameters.h"

#include <gtest/gtest.h>

#include <limits>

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
