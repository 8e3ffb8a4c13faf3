// loadParameters() against the parameter server (rostest: parameters_loading.test).
#include <dirent.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "physics_mapper/ros/parameters.h"

namespace physics_mapper
{
namespace
{
std::string loadError(const std::string& ns)
{
  try
  {
    loadParameters(ros::NodeHandle("~" + ns));
  }
  catch (const ParameterError& error)
  {
    return error.what();
  }
  return "";
}

TEST(ParametersLoading, EveryShippedConfigurationLoadsAndValidates)
{
  std::vector<std::string> namespaces;
  ASSERT_TRUE(ros::param::get("~config_namespaces", namespaces));
  ASSERT_FALSE(namespaces.empty());
  for (const std::string& ns : namespaces)
  {
    NodeParameters p;
    EXPECT_NO_THROW(p = loadParameters(ros::NodeHandle("~" + ns))) << ns << ": " << loadError(ns);
    EXPECT_EQ(p.validate(), "") << ns;
    EXPECT_TRUE(p.unknown_keys.empty()) << ns << ": " << ::testing::PrintToString(p.unknown_keys);
  }
}

/** @brief The *.yaml files of `dir`, sorted. */
std::vector<std::string> yamlFiles(const std::string& dir)
{
  std::vector<std::string> files;
  DIR* handle = opendir(dir.c_str());
  if (handle == nullptr)
  {
    return files;
  }
  while (const dirent* entry = readdir(handle))
  {
    const std::string name = entry->d_name;
    if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0)
    {
      files.push_back(name);
    }
  }
  closedir(handle);
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ParametersLoading, EveryShippedSceneOverlayLoadsAndValidates)
{
  // As demo.launch does: default.yaml, then the scene file, into one private namespace.
  std::string default_yaml;
  std::string scenes_dir;
  ASSERT_TRUE(ros::param::get("~default_yaml", default_yaml));
  ASSERT_TRUE(ros::param::get("~scenes_dir", scenes_dir));
  const std::vector<std::string> scenes = yamlFiles(scenes_dir);
  ASSERT_FALSE(scenes.empty()) << "no *.yaml in " << scenes_dir;
  for (const std::string& file : scenes)
  {
    const std::string ns = "scene_" + file.substr(0, file.size() - 5);
    const std::string target = ros::this_node::getName() + "/" + ns;
    for (const std::string& yaml : {default_yaml, scenes_dir + "/" + file})
    {
      const std::string command = "rosparam load '" + yaml + "' '" + target + "'";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
    NodeParameters p;
    EXPECT_NO_THROW(p = loadParameters(ros::NodeHandle("~" + ns))) << file << ": " << loadError(ns);
    EXPECT_EQ(p.validate(), "") << file;
    EXPECT_FALSE(p.object_topics.empty()) << file << ": a demo scene names its hypothesis topics";
    // A scene's keys are the node's, or ground_truth (read by the simulated perception).
    EXPECT_TRUE(p.unknown_keys.empty()) << file << ": " << ::testing::PrintToString(p.unknown_keys);
  }
}

TEST(ParametersLoading, DefaultYamlMatchesTheStructDefaults)
{
  const NodeParameters loaded = loadParameters(ros::NodeHandle("~default"));
  const NodeParameters defaults;
  EXPECT_EQ(loaded.world_frame, defaults.world_frame);
  EXPECT_DOUBLE_EQ(loaded.search.probability_threshold, defaults.search.probability_threshold);
  EXPECT_DOUBLE_EQ(loaded.search.time_budget_sec, defaults.search.time_budget_sec);
  EXPECT_EQ(loaded.search.max_configurations, defaults.search.max_configurations);
  EXPECT_EQ(loaded.search.selection, defaults.search.selection);
  EXPECT_EQ(loaded.search.strategy, defaults.search.strategy);
  EXPECT_DOUBLE_EQ(loaded.physics.penetration_threshold_m, defaults.physics.penetration_threshold_m);
  EXPECT_DOUBLE_EQ(loaded.physics.jitter_threshold, defaults.physics.jitter_threshold);
  EXPECT_DOUBLE_EQ(loaded.physics.settle_time_sec, defaults.physics.settle_time_sec);
  EXPECT_DOUBLE_EQ(loaded.physics.time_step_sec, defaults.physics.time_step_sec);
  EXPECT_DOUBLE_EQ(loaded.max_hypothesis_age_sec, defaults.max_hypothesis_age_sec);
  EXPECT_DOUBLE_EQ(loaded.max_rate_hz, defaults.max_rate_hz);
  EXPECT_DOUBLE_EQ(loaded.transform_timeout_sec, defaults.transform_timeout_sec);
  EXPECT_EQ(loaded.ground_plane, defaults.ground_plane);
  EXPECT_FALSE(loaded.search.propose.mean || loaded.search.propose.settled);
  EXPECT_EQ(loaded.search.refine.use_estimate, defaults.search.refine.use_estimate);
  EXPECT_TRUE(loaded.search.refine.use_estimate);
  // The shipped models, including the two generated static compounds.
  for (const char* name : {"cube_20cm", "cube_10cm", "sphere_5cm", "peg", "can", "square_hole_block", "v_groove"})
  {
    EXPECT_EQ(loaded.object_models.count(name), 1U) << name;
  }
  EXPECT_EQ(loaded.object_models.at("square_hole_block").primitives.size(), 4U);
  EXPECT_EQ(loaded.object_models.at("v_groove").primitives.size(), 2U);
}

TEST(ParametersLoading, ConfiguredStaticWorld)
{
  const NodeParameters p = loadParameters(ros::NodeHandle("~report_scenes"));
  ASSERT_EQ(p.static_world.size(), 1U);
  EXPECT_EQ(p.static_world[0].id, "hole_block");
  EXPECT_DOUBLE_EQ(p.static_world[0].pose.position.x(), 1.0);
  EXPECT_EQ(p.staticWorld().objects.size(), 1U);
}

TEST(ParametersLoading, UnknownTopLevelKeysAreReportedWithASuggestion)
{
  // A misspelt key used to be ignored silently: the node ran with the default threshold.
  const NodeParameters p = loadParameters(ros::NodeHandle("~typo"));
  const NodeParameters defaults;
  EXPECT_DOUBLE_EQ(p.physics.penetration_threshold_m, defaults.physics.penetration_threshold_m);
  EXPECT_DOUBLE_EQ(p.physics.jitter_threshold, 0.03);
  const std::string ns = ros::this_node::getName() + "/typo/";
  const std::vector<std::string> expected{ns + "frobnicate",
                                          ns + "penetration_treshold_m (did you mean penetration_threshold_m?)"};
  EXPECT_EQ(p.unknown_keys, expected);
}

TEST(ParametersLoading, UnknownKeysIgnoreKnownAndForeignKeys)
{
  ros::param::set("~foreign/max_rate_hz", 1.0);
  ros::param::set("~foreign/ground_truth/description", "demo");
  ros::param::set("~foreign/diagnostic_period", 1.0);
  EXPECT_TRUE(unknownParameterKeys(ros::NodeHandle("~foreign"), {"max_rate_hz"}).empty());
  const std::vector<std::string> unknown = unknownParameterKeys(ros::NodeHandle("~foreign"), {});
  ASSERT_EQ(unknown.size(), 1U);
  EXPECT_EQ(unknown[0], ros::this_node::getName() + "/foreign/max_rate_hz");
  // An empty namespace has no unknown keys.
  EXPECT_TRUE(unknownParameterKeys(ros::NodeHandle("~nothing_here"), {"max_rate_hz"}).empty());
}

TEST(ParametersLoading, BadValuesNameTheirFullKey)
{
  const std::string ns = ros::this_node::getName();
  std::string error = loadError("bad_model");
  EXPECT_NE(error.find(ns + "/bad_model/object_models/cube/primitives[0]/dimensions"), std::string::npos) << error;
  error = loadError("bad_static");
  EXPECT_NE(error.find(ns + "/bad_static/static_world[0]/model"), std::string::npos) << error;
  error = loadError("bad_type");
  EXPECT_NE(error.find(ns + "/bad_type/time_budget_sec"), std::string::npos) << error;

  ros::param::set("~bad_range/max_rate_hz", -2.0);
  error = loadError("bad_range");
  EXPECT_NE(error.find(ns + "/bad_range/max_rate_hz"), std::string::npos) << error;
  ros::param::set("~bad_selection/selection", "best");
  error = loadError("bad_selection");
  EXPECT_NE(error.find(ns + "/bad_selection/selection"), std::string::npos) << error;
  ros::param::set("~bad_threshold/jitter_threshold", 0.0);
  error = loadError("bad_threshold");
  EXPECT_NE(error.find(ns + "/bad_threshold/jitter_threshold"), std::string::npos) << error;
  ros::param::set("~bad_propose/propose_hypotheses", std::vector<std::string>{"mean", "median"});
  error = loadError("bad_propose");
  EXPECT_NE(error.find(ns + "/bad_propose/propose_hypotheses"), std::string::npos) << error;
  EXPECT_NE(error.find("median"), std::string::npos) << error;
  ros::param::set("~good_propose/propose_hypotheses", std::vector<std::string>{"mean", "settled"});
  const NodeParameters proposing = loadParameters(ros::NodeHandle("~good_propose"));
  EXPECT_TRUE(proposing.search.propose.mean && proposing.search.propose.settled);
}

}  // namespace
}  // namespace physics_mapper

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "parameters_loading");
  return RUN_ALL_TESTS();
}
