// A fallback map (no valid configuration) is drawn apart from a valid one: a warning colour
// instead of the model's, "FALLBACK" in each label and its status line (no roscore needed); a
// fallback whose refined poses pass both tests, shown by shownResult, is drawn as a valid map.
// Every map has a status line: what is shown, its jitter and the search time.
#include <gtest/gtest.h>

#include <string>

#include "physics_mapper/ros/conversions.h"
#include "physics_mapper/ros/marker_builder.h"

namespace physics_mapper
{
namespace
{
using visualization_msgs::Marker;

struct Maps
{
  visualization_msgs::MarkerArray valid;
  visualization_msgs::MarkerArray fallback;
  visualization_msgs::MarkerArray refined_fallback;  ///< a fallback whose refined poses are valid
};

Maps build()
{
  core::SceneObject cube;
  cube.id = "cube";
  cube.model = core::ObjectModel::cube("cube", 0.2, 1.0);
  cube.model.color = {{0.1F, 0.2F, 0.3F, 1.0F}};
  cube.hypotheses = {core::Hypothesis(core::Pose::fromXyzRpy(1.0, 2.0, 0.1, 0, 0, 0), 1.0)};
  core::Scene scene;
  scene.objects = {cube};
  core::SearchResult result;
  result.valid = true;
  result.selected = {0};
  result.selected_ranks = {0};
  result.poses = {cube.hypotheses[0].pose};
  result.settled_poses = result.poses;
  result.jitter = 0.0125;
  result.elapsed_sec = 0.42;
  const MarkerBuilder builder("map");
  Maps maps;
  maps.valid = builder.mapMarkers(scene, result, {"cube"}, ros::Time(1.0));
  result.valid = false;
  result.fallback = true;
  maps.fallback = builder.mapMarkers(scene, result, {"cube"}, ros::Time(1.0));
  // What shownResult hands over for it: the refined poses, flagged valid.
  result.refined_poses = {core::Pose::fromXyzRpy(1.0, 2.0, 0.1, 0, 0, 0)};
  result.refined_valid = true;
  maps.refined_fallback = builder.mapMarkers(scene, shownResult(result, true), {"cube"}, ros::Time(1.0));
  return maps;
}

const Marker* find(const visualization_msgs::MarkerArray& array, const std::string& ns)
{
  for (const Marker& m : array.markers)
    if (m.ns == ns && m.action != Marker::DELETEALL)
      return &m;
  return nullptr;
}

TEST(MarkerFallbackTest, AValidMapHasModelColoursAndAValidStatus)
{
  const Maps maps = build();
  ASSERT_NE(find(maps.valid, "cube"), nullptr);
  EXPECT_FLOAT_EQ(find(maps.valid, "cube")->color.b, 0.3F);
  EXPECT_EQ(find(maps.valid, "cube/label")->text.find("FALLBACK"), std::string::npos);
  const Marker* status = find(maps.valid, "status");
  ASSERT_NE(status, nullptr) << "a valid map says so too";
  EXPECT_EQ(status->text, "VALID MAP\njitter 12.5 mm, search 0.420 s");
  EXPECT_GT(status->pose.position.z, find(maps.valid, "cube/label")->pose.position.z);
}

TEST(MarkerFallbackTest, TheStatusSaysWhenTheBudgetEndedTheSearch)
{
  core::SearchResult result;
  result.valid = false;
  result.fallback = true;
  result.jitter = 0.0;
  result.elapsed_sec = 1.0004;
  result.timed_out = true;
  EXPECT_EQ(MarkerBuilder::statusText(result),
            "NO VALID CONFIGURATION: fallback shown (most probable collision-free one tested)\n"
            "jitter 0.0 mm, search 1.000 s, timed out");
}

TEST(MarkerFallbackTest, AFallbackIsDrawnApartAndSaidInTheLabelAndAStatusText)
{
  const Maps maps = build();
  const Marker* cube = find(maps.fallback, "cube");
  ASSERT_NE(cube, nullptr);
  EXPECT_NE(cube->color.b, 0.3F);  // not the model's colour
  EXPECT_NE(find(maps.fallback, "cube/label")->text.find("FALLBACK"), std::string::npos);
  const Marker* status = find(maps.fallback, "status");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->type, Marker::TEXT_VIEW_FACING);
  EXPECT_NE(status->text.find("NO VALID CONFIGURATION"), std::string::npos);
  EXPECT_NEAR(status->pose.position.x, 1.0, 1e-9);
  EXPECT_NEAR(status->pose.position.y, 2.0, 1e-9);
  EXPECT_GT(status->pose.position.z, 0.2 + 0.1);
  EXPECT_DOUBLE_EQ(status->pose.orientation.w, 1.0);
}

TEST(MarkerFallbackTest, AFallbackWithValidRefinedPosesIsDrawnAsAValidMap)
{
  const Maps maps = build();
  const Marker* cube = find(maps.refined_fallback, "cube");
  ASSERT_NE(cube, nullptr);
  EXPECT_FLOAT_EQ(cube->color.b, 0.3F);  // the model's colour
  const std::string label = find(maps.refined_fallback, "cube/label")->text;
  EXPECT_EQ(label.find("FALLBACK"), std::string::npos) << label;
  EXPECT_NE(label.find("refined"), std::string::npos) << label;
  const Marker* status = find(maps.refined_fallback, "status");
  ASSERT_NE(status, nullptr);
  EXPECT_NE(status->text.find("refined poses shown"), std::string::npos) << status->text;
  // Without show_refined_poses the same result is the fallback as before.
  core::SearchResult result;
  result.valid = false;
  result.fallback = true;
  result.refined_valid = true;
  result.selected = {0};
  result.poses = {core::Pose::fromXyzRpy(1.0, 2.0, 0.1, 0, 0, 0)};
  result.refined_poses = result.poses;
  EXPECT_FALSE(shownResult(result, false).refined_valid);
  EXPECT_TRUE(shownResult(result, true).refined_valid);
  // The status line's figures reach the markers.
  result.jitter = 0.004;
  result.elapsed_sec = 0.75;
  result.timed_out = true;
  EXPECT_EQ(MarkerBuilder::statusText(shownResult(result, true)),
            "NO VALID HYPOTHESIS COMBINATION: refined poses shown (they pass both tests)\n"
            "jitter 4.0 mm, search 0.750 s, timed out");
}

}  // namespace
}  // namespace physics_mapper
