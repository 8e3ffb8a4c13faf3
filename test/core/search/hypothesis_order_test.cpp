/**
 * @file hypothesis_order_test.cpp
 * @brief HypothesisOrder: ranks by decreasing probability (Algorithm 1, first line), log p(C).
 */
#include "physics_mapper/core/search/hypothesis_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::farApartScene;

TEST(HypothesisOrderTest, RanksByDecreasingProbability)
{
  const Scene scene = farApartScene({{0.1, 0.5, 0.3, 0.05}, {0.2, 0.7}});
  const HypothesisOrder order(scene, false);
  ASSERT_EQ(order.objectCount(), 2);
  ASSERT_EQ(order.hypothesisCount(0), 4);
  ASSERT_EQ(order.hypothesisCount(1), 2);
  EXPECT_EQ(order.index(0, 0), 1);
  EXPECT_EQ(order.index(0, 1), 2);
  EXPECT_EQ(order.index(0, 2), 0);
  EXPECT_EQ(order.index(0, 3), 3);
  EXPECT_EQ(order.index(1, 0), 1);
  EXPECT_EQ(order.index(1, 1), 0);
  EXPECT_DOUBLE_EQ(order.probability(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(order.probability(0, 3), 0.05);
  EXPECT_DOUBLE_EQ(order.probability(1, 1), 0.2);
}

TEST(HypothesisOrderTest, TiesKeepTheGivenOrder)
{
  const Scene scene = farApartScene({{0.2, 0.4, 0.2, 0.4, 0.2}});
  const HypothesisOrder order(scene, false);
  const std::vector<int> expected{1, 3, 0, 2, 4};
  for (int r = 0; r < 5; ++r)
  {
    EXPECT_EQ(order.index(0, r), expected[r]) << "rank " << r;
  }
}

TEST(HypothesisOrderTest, MatchesAStableSortOnRandomInput)
{
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coarse(1, 5);  // many ties
  std::vector<std::vector<double>> p(4);
  for (auto& object : p)
  {
    for (int k = 0; k < 9; ++k)
    {
      object.push_back(0.1 * coarse(rng));
    }
  }
  const Scene scene = farApartScene(p);
  const HypothesisOrder order(scene, false);
  const test::ReferenceOrder reference(scene);
  for (int i = 0; i < 4; ++i)
  {
    for (int r = 0; r < 9; ++r)
    {
      EXPECT_EQ(order.index(i, r), reference.index[i][r]);
      EXPECT_DOUBLE_EQ(order.probability(i, r), reference.probability[i][r]);
    }
  }
}

TEST(HypothesisOrderTest, ProbabilitiesAreUsedAsGivenUnlessNormalised)
{
  // Particle weights need not sum to one.
  const Scene scene = farApartScene({{2.0, 6.0}, {0.5, 0.25, 0.25}});
  const HypothesisOrder raw(scene, false);
  EXPECT_DOUBLE_EQ(raw.probability(0, 0), 6.0);
  EXPECT_DOUBLE_EQ(raw.probability(0, 1), 2.0);
  const HypothesisOrder normalised(scene, true);
  EXPECT_DOUBLE_EQ(normalised.probability(0, 0), 0.75);
  EXPECT_DOUBLE_EQ(normalised.probability(0, 1), 0.25);
  EXPECT_DOUBLE_EQ(normalised.probability(1, 0), 0.5);
  EXPECT_NEAR(normalised.logProbability({0, 0}), std::log(0.75 * 0.5), 1e-12);
  EXPECT_NEAR(raw.logProbability({1, 2}), std::log(2.0 * 0.25), 1e-12);
}

TEST(HypothesisOrderTest, LogProbabilityAndIndicesOfAConfiguration)
{
  const Scene scene = farApartScene({{0.1, 0.5, 0.3}, {0.2, 0.7}, {0.9}});
  const HypothesisOrder order(scene, false);
  EXPECT_NEAR(order.logProbability({0, 0, 0}), std::log(0.5 * 0.7 * 0.9), 1e-12);
  EXPECT_NEAR(order.logProbability({2, 1, 0}), std::log(0.1 * 0.2 * 0.9), 1e-12);
  EXPECT_EQ(order.indices({0, 0, 0}), (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(order.indices({2, 1, 0}), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(order.indices({1, 0, 0}), (std::vector<int>{2, 1, 0}));
}

TEST(HypothesisOrderTest, LongProductsDoNotUnderflow)
{
  // 400 objects at p = 1e-3 each: p(C) = 1e-1200 is 0 as a double, its log is not.
  std::vector<std::vector<double>> p(400, std::vector<double>{1e-3, 5e-4});
  const Scene scene = farApartScene(p);
  const HypothesisOrder order(scene, false);
  std::vector<int> root(400, 0);
  std::vector<int> child = root;
  child[123] = 1;
  const double log_root = order.logProbability(root);
  EXPECT_TRUE(std::isfinite(log_root));
  EXPECT_NEAR(log_root, 400 * std::log(1e-3), 1e-9);
  EXPECT_LT(order.logProbability(child), log_root) << "still ordered where the product is 0";
  EXPECT_NEAR(log_root - order.logProbability(child), std::log(2.0), 1e-9);
}

TEST(HypothesisOrderTest, ConfigurationProbabilityIsTheSortedProductBitForBit)
{
  // The reference: the factors sorted, multiplied one by one from 1 = 0.5 * 2^1, each product
  // of mantissas renormalised with std::frexp (the definition the search's order relies on).
  std::mt19937 rng(21);
  for (int trial = 0; trial < 300; ++trial)
  {
    const int n = 1 + static_cast<int>(rng() % 40);  // over and under the small-buffer size
    Scene scene;
    for (int i = 0; i < n; ++i)
    {
      SceneObject o;
      o.id = "o" + std::to_string(i);
      const int m = 1 + static_cast<int>(rng() % 6);
      for (int k = 0; k < m; ++k)
      {
        // Few distinct values (many ties), random ones, tiny ones and zeros.
        const int kind = static_cast<int>(rng() % 4);
        double p = kind == 0   ? 0.25 * static_cast<double>(1 + rng() % 4)
                   : kind == 1 ? std::uniform_real_distribution<double>(0.0, 1.0)(rng)
                   : kind == 2 ? std::ldexp(1.0 + 1e-3 * static_cast<double>(rng() % 1000), -300)
                               : (trial % 10 == 0 ? 0.0 : 0.5);
        o.hypotheses.emplace_back(Pose(), p);
      }
      scene.objects.push_back(o);
    }
    const bool normalise = trial % 2 == 0;
    const HypothesisOrder order(scene, normalise);
    for (int c = 0; c < 20; ++c)
    {
      std::vector<int> ranks(n);
      std::vector<double> factors(n);
      for (int i = 0; i < n; ++i)
      {
        ranks[i] = static_cast<int>(rng() % static_cast<unsigned>(order.hypothesisCount(i)));
        factors[i] = order.probability(i, ranks[i]);
      }
      std::sort(factors.begin(), factors.end());
      double mantissa = 0.5;
      long exponent = 1;
      for (double f : factors)
      {
        int fe = 0;
        const double fm = std::frexp(f, &fe);
        int e = 0;
        mantissa = std::frexp(mantissa * fm, &e);
        exponent = mantissa == 0.0 ? 0 : exponent + fe + e;
      }
      const ScaledProbability got = order.configurationProbability(ranks);
      const double expected_log = mantissa == 0.0 ? -std::numeric_limits<double>::infinity()
                                                  : std::log(mantissa) + static_cast<double>(exponent) * std::log(2.0);
      ASSERT_EQ(got.log(), expected_log) << "trial " << trial;
      ASSERT_EQ(got.isZero(), mantissa == 0.0);
      if (exponent > -1000)
      {
        ASSERT_EQ(got.value(), std::ldexp(mantissa, static_cast<int>(exponent))) << "trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
