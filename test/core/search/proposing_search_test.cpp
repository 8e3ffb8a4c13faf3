/**
 * @file proposing_search_test.cpp
 * @brief ProposingSearch: the mean proposal is added with its stated probability and can be
 * selected; the settled proposals of an unstable sphere on a groove face give a valid
 * configuration at the pose it settles to.
 */
#include "physics_mapper/core/search/proposing_search.h"

#include <gtest/gtest.h>

#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

SearchParameters proposing(bool mean, bool settled)
{
  SearchParameters s;
  s.time_budget_sec = 30.0;
  s.max_configurations = 0;
  s.normalise_probabilities = true;
  s.refine.enabled = false;
  s.propose.mean = mean;
  s.propose.settled = settled;
  return s;
}

TEST(ProposingSearchTest, TheMeanIsAddedAndCanBeSelected)
{
  // A cube whose two hypotheses are 2 cm too low (sunk into the ground beyond the 5 mm
  // threshold) and 2 cm too high (it falls: unstable): their mean rests exactly on the ground.
  const Scene scene = test::cubesScene({at(0, 0, 0.08)});
  Scene two = scene;
  two.objects[0].hypotheses = {Hypothesis(at(0, 0, 0.08), 0.6), Hypothesis(at(0, 0, 0.12), 0.4)};
  const SearchResult without = ConfigurationSearch(two, PhysicsParameters(), proposing(false, false)).run();
  EXPECT_FALSE(without.valid);

  const Scene with = ProposingSearch::withMeans(two, ProposalParameters());
  ASSERT_EQ(with.objects[0].hypotheses.size(), 3u);
  EXPECT_NEAR(with.objects[0].hypotheses[2].pose.position.z(), 0.6 * 0.08 + 0.4 * 0.12, 1e-9);
  EXPECT_DOUBLE_EQ(with.objects[0].hypotheses[2].probability, 0.6);  // mean_share 1 x the largest

  ProposingSearch search(two, PhysicsParameters(), proposing(true, false));
  const SearchResult r = search.run();
  ASSERT_TRUE(r.valid) << "the mean (z = 0.096 m, 4 mm into the ground) is within the threshold";
  ASSERT_EQ(r.selected.size(), 1u);
  EXPECT_EQ(r.selected[0], 2);
  ASSERT_EQ(r.proposed_hypotheses, std::vector<int>{1});
  EXPECT_EQ(search.scene().objects[0].hypotheses.size(), 3u);
  ASSERT_EQ(r.posterior_probabilities[0].size(), 3u);
  EXPECT_NEAR(r.posterior_probabilities[0][2], 1.0, 1e-12);
}

TEST(ProposingSearchTest, SettledProposalsOfTheSphereOnTheGrooveFaceAreValid)
{
  // The report's sphere, hypothesised on a face of the groove (Sec. IV-C): it rolls down, so no
  // hypothesis is valid. Its settled pose, proposed, is: at the bottom line of the groove.
  const Eigen::Vector3d origin(0, 0, 0.3);
  const Scene scene = test::grooveScene(origin, test::sphereOnGrooveFace(origin, 0.1, test::kSphereRadius));
  const SearchResult plain = ConfigurationSearch(scene, PhysicsParameters(), proposing(false, false)).run();
  ASSERT_FALSE(plain.valid);
  ASSERT_EQ(plain.settled_poses.size(), 1u);

  ProposingSearch search(scene, PhysicsParameters(), proposing(false, true));
  const SearchResult r = search.run();
  ASSERT_EQ(r.proposed_hypotheses.size(), 1u);
  ASSERT_GE(r.proposed_hypotheses[0], 1);
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.selected.size(), 1u);
  EXPECT_GE(r.selected[0], 1) << "a proposal, not the hypothesis sent";
  const Hypothesis& chosen = search.scene().objects[0].hypotheses[r.selected[0]];
  EXPECT_DOUBLE_EQ(chosen.probability, 0.5);  // settled_share x its origin's 1.0
  // Near where the sphere settles: on the groove's bottom line, and where the plain search's
  // simulation left it.
  EXPECT_LE((r.poses[0].position - plain.settled_poses[0].position).norm(), 0.005);
  EXPECT_NEAR(r.poses[0].position.y(), origin.y(), 0.01);
}

TEST(ProposingSearchTest, UnknownNamesAndBadSharesAreRefused)
{
  ProposalParameters p;
  std::string bad;
  EXPECT_TRUE(parseProposals({"mean", "settled"}, &p, &bad));
  EXPECT_TRUE(p.mean && p.settled);
  EXPECT_FALSE(parseProposals({"mean", "median"}, &p, &bad));
  EXPECT_EQ(bad, "median");
  SearchParameters s;
  s.propose.mean_share = 0.0;
  EXPECT_NE(s.validate().find("propose_mean_share"), std::string::npos);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
