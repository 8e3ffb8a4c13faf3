#include "physics_mapper/ros/parameters.h"

#include <ros/console.h>
#include <ros/names.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "physics_mapper/core/common/schema_error.h"
#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/model/model_schema.h"
#include "physics_mapper/ros/conversions.h"
#include "physics_mapper/ros/xmlrpc_value.h"

namespace physics_mapper
{
namespace
{
using core::InputCheck;
using XmlRpc::XmlRpcValue;

/** @brief Runs a parse of the core's schema, re-throwing its errors as ParameterError. */
template <class Parse>
auto schema(Parse parse) -> decltype(parse())
{
  try
  {
    return parse();
  }
  catch (const core::SchemaError& error)
  {
    throw ParameterError(error.key(), error.problem());
  }
}

double toNumber(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return valueFromXmlRpc(value, key).asNumber(); });
}

int toInt(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return static_cast<int>(valueFromXmlRpc(value, key).asInt()); });
}

bool toBool(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return valueFromXmlRpc(value, key).asBool(); });
}

std::string toString(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return valueFromXmlRpc(value, key).asString(); });
}

/** @brief Levenshtein distance, for "did you mean" suggestions of misspelt keys. */
std::size_t editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
  {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

const std::set<std::string>& acceptedForeignParameterKeys()
{
  static const std::set<std::string> keys{"diagnostic_period", "ground_truth"};
  return keys;
}

std::vector<std::string> unknownParameterKeys(const ros::NodeHandle& private_nh, const std::set<std::string>& known)
{
  constexpr std::size_t kMaxSuggestionEdits = 3;
  std::vector<std::string> unknown;
  XmlRpcValue all;
  if (!private_nh.getParam(private_nh.getNamespace(), all) || all.getType() != XmlRpcValue::TypeStruct)
  {
    return unknown;  // nothing set, or the namespace holds a single value
  }
  for (auto it = all.begin(); it != all.end(); ++it)
  {
    const std::string& key = it->first;
    if (known.count(key) != 0 || acceptedForeignParameterKeys().count(key) != 0)
    {
      continue;
    }
    std::string entry = private_nh.getNamespace() + "/" + key;
    std::size_t best = kMaxSuggestionEdits + 1;
    std::string suggestion;
    for (const std::string& candidate : known)
    {
      const std::size_t distance = editDistance(key, candidate);
      if (distance < best)
      {
        best = distance;
        suggestion = candidate;
      }
    }
    if (!suggestion.empty())
    {
      entry += " (did you mean " + suggestion + "?)";
    }
    unknown.push_back(entry);
  }
  std::sort(unknown.begin(), unknown.end());
  return unknown;
}

core::Pose parsePose(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return core::ModelSchema::parsePose(valueFromXmlRpc(value, key)); });
}

core::Primitive parsePrimitive(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return core::ModelSchema::parsePrimitive(valueFromXmlRpc(value, key)); });
}

core::ObjectModel parseObjectModel(const std::string& name, const XmlRpcValue& value, const std::string& key)
{
  return schema([&]
                { return core::ModelSchema::parseObjectModel(name, valueFromXmlRpc(value, key), rosMeshSource()); });
}

ModelLibrary parseObjectModels(const XmlRpcValue& value, const std::string& key)
{
  return schema([&] { return core::ModelSchema::parseObjectModels(valueFromXmlRpc(value, key), rosMeshSource()); });
}

std::vector<core::StaticObject> parseStaticWorld(const XmlRpcValue& value, const std::string& key,
                                                 const ModelLibrary& models)
{
  return schema([&]
                { return core::ModelSchema::parseStaticWorld(valueFromXmlRpc(value, key), models, rosMeshSource()); });
}

std::string NodeParameters::validate(const std::string& ns) const
{
  std::ostringstream error;
  if (world_frame.empty() || world_frame[0] == '/')
  {
    error << ns << "world_frame is '" << world_frame << "': must be a non-empty frame id without a leading '/'";
  }
  else if (!(max_rate_hz > 0.0 && std::isfinite(max_rate_hz)))
  {
    error << ns << "max_rate_hz is " << max_rate_hz << ": must be > 0";
  }
  else if (!(max_hypothesis_age_sec >= 0.0 && std::isfinite(max_hypothesis_age_sec)))
  {
    error << ns << "max_hypothesis_age_sec is " << max_hypothesis_age_sec << ": must be >= 0 (0 keeps all)";
  }
  else if (!(transform_timeout_sec >= 0.0 && transform_timeout_sec <= 60.0))
  {
    error << ns << "transform_timeout_sec is " << transform_timeout_sec << ": must be in [0, 60]";
  }
  else if (!(std::abs(ground_height_m) <= InputCheck::kMaxCoordinate))
  {
    error << ns << "ground_height_m is " << ground_height_m << ": |value| must be <= " << InputCheck::kMaxCoordinate;
  }
  else if (!(expected_input_rate_hz >= 0.0 && expected_input_rate_hz <= kMaxExpectedInputRateHz))
  {
    error << ns << "expected_input_rate_hz is " << expected_input_rate_hz << ": must be in [0, "
          << kMaxExpectedInputRateHz << "] (0: no rate check)";
  }
  else if (sync != "latest" && sync != "stamp")
  {
    error << ns << "sync is '" << sync << "': must be latest or stamp";
  }
  else if (!(sync_slop_sec >= 0.0 && sync_slop_sec <= 10.0))
  {
    error << ns << "sync_slop_sec is " << sync_slop_sec << ": must be in [0, 10] s";
  }
  else if (!(prefer_previous_distance_m >= 0.0 && prefer_previous_distance_m <= 10.0))
  {
    error << ns << "prefer_previous_distance_m is " << prefer_previous_distance_m << ": must be in [0, 10] m";
  }
  else if (!(prefer_previous_jitter_margin_m >= 0.0 && std::isfinite(prefer_previous_jitter_margin_m)))
  {
    error << ns << "prefer_previous_jitter_margin_m is " << prefer_previous_jitter_margin_m << ": must be >= 0 m";
  }
  else if (!(prefer_previous_probability_ratio >= 0.0 && prefer_previous_probability_ratio <= 1.0))
  {
    error << ns << "prefer_previous_probability_ratio is " << prefer_previous_probability_ratio
          << ": must be in [0, 1]";
  }
  else if (!(tf_rate_hz >= 0.0 && tf_rate_hz <= 1000.0))
  {
    error << ns << "tf_rate_hz is " << tf_rate_hz << ": must be in [0, 1000] Hz (0: once per search)";
  }
  else if (!(max_stamp_lead_sec >= 0.0 && max_stamp_lead_sec <= kMaxStampLeadSec))
  {
    error << ns << "max_stamp_lead_sec is " << max_stamp_lead_sec << ": must be in [0, " << kMaxStampLeadSec << "]";
  }
  else if (!(forget_frames_after_sec >= kMinForgetFramesAfterSec && forget_frames_after_sec <= 1e9))
  {
    error << ns << "forget_frames_after_sec is " << forget_frames_after_sec << ": must be in ["
          << kMinForgetFramesAfterSec << ", 1e9]";
  }
  else if (!(object_queue_size >= 1 && object_queue_size <= kMaxObjectQueueSize))
  {
    error << ns << "object_queue_size is " << object_queue_size << ": must be in [1, " << kMaxObjectQueueSize << "]";
  }
  else if (!(max_depth_age_sec >= 0.0 && max_depth_age_sec <= kMaxDepthAgeSec))
  {
    error << ns << "max_depth_age_sec is " << max_depth_age_sec << ": must be in [0, " << kMaxDepthAgeSec << "] s";
  }
  else if (depth_topic.empty() != camera_info_topic.empty())
  {
    error << ns << (depth_topic.empty() ? "depth_topic" : "camera_info_topic") << " is empty but "
          << (depth_topic.empty() ? "camera_info_topic" : "depth_topic")
          << " is set: give both (the depth term needs the image and its camera info) or neither";
  }
  if (!error.str().empty())
  {
    return error.str();
  }
  std::set<std::string> topics;
  for (std::size_t k = 0; k < object_topics.size(); ++k)
  {
    const std::string& topic = object_topics[k];
    const std::string key = ns + "object_topics[" + std::to_string(k) + "] is '" + topic + "': ";
    if (topic.empty() || !topics.insert(topic).second)
    {
      return key + "topics must be non-empty and distinct";
    }
    // What NodeHandle::subscribe() would otherwise throw (ros::InvalidNameException) when the
    // node starts; the topics are resolved in the node's namespace, where '~' is not allowed.
    std::string invalid;
    if (!ros::names::validate(topic, invalid))
    {
      return key + "not a valid graph resource name (" + invalid + ")";
    }
    if (topic[0] == '~')
    {
      return key + "a private name ('~'), but object_topics are resolved in the node's namespace";
    }
  }
  for (const std::string* topic : {&depth_topic, &camera_info_topic})
  {
    std::string invalid;
    if (!topic->empty() && !ros::names::validate(*topic, invalid))
    {
      return ns + (topic == &depth_topic ? "depth_topic" : "camera_info_topic") + " is '" + *topic +
             "': not a valid graph resource name (" + invalid + ")";
    }
  }
  const std::string search_error = search.validate();
  if (!search_error.empty())
  {
    return ns + search_error;
  }
  const std::string physics_error = physics.validate();
  if (!physics_error.empty())
  {
    return ns + physics_error;
  }
  return "";
}

core::StaticWorld NodeParameters::staticWorld() const
{
  core::StaticWorld world;
  world.ground_plane = ground_plane;
  world.ground_height = ground_height_m;
  world.objects = static_world;
  return world;
}

core::MapperParameters NodeParameters::mapper() const
{
  core::MapperParameters m;
  m.physics = physics;
  m.search = search;
  m.prefer_previous = prefer_previous;
  m.hysteresis.distance_m = prefer_previous_distance_m;
  m.hysteresis.jitter_margin_m = prefer_previous_jitter_margin_m;
  m.hysteresis.probability_ratio = prefer_previous_probability_ratio;
  return m;
}

NodeParameters loadParameters(const ros::NodeHandle& private_nh)
{
  NodeParameters p;
  const std::string ns = private_nh.getNamespace() + "/";
  XmlRpcValue value;
  // Every key asked for is known, so a key added here is never reported as unknown.
  std::set<std::string> known;
  auto get = [&](const std::string& name)
  {
    known.insert(name);
    return private_nh.getParam(name, value);
  };

  if (get("world_frame"))
    p.world_frame = toString(value, ns + "world_frame");
  if (get("probability_threshold"))
    p.search.probability_threshold = toNumber(value, ns + "probability_threshold");
  if (get("time_budget_sec"))
    p.search.time_budget_sec = toNumber(value, ns + "time_budget_sec");
  if (get("max_configurations"))
  {
    const int count = toInt(value, ns + "max_configurations");
    if (count < 0)
    {
      throw ParameterError(ns + "max_configurations", "is " + std::to_string(count) + ", must be >= 0 (0: no limit)");
    }
    p.search.max_configurations = static_cast<std::size_t>(count);
  }
  if (get("max_search_memory_mb"))
    p.search.max_search_memory_mb = toNumber(value, ns + "max_search_memory_mb");
  if (get("threads"))
    p.search.threads = toInt(value, ns + "threads");
  if (get("selection"))
  {
    const std::string text = toString(value, ns + "selection");
    if (!core::parseSelection(text, &p.search.selection))
    {
      throw ParameterError(ns + "selection", "is '" + text + "', must be min_jitter, max_probability or best_fit");
    }
  }
  if (get("strategy"))
  {
    const std::string text = toString(value, ns + "strategy");
    if (!core::parseStrategy(text, &p.search.strategy))
    {
      throw ParameterError(ns + "strategy", "is '" + text + "', must be fast or paper");
    }
  }
  if (get("normalise_probabilities"))
    p.search.normalise_probabilities = toBool(value, ns + "normalise_probabilities");
  // The node bounds jitter by default (docs/performance.md, "The jitter bound"): same selection,
  // far fewer integration steps; MapperNode turns it off for a search under prefer_previous.
  p.search.jitter_bound = true;
  if (get("jitter_bound"))
    p.search.jitter_bound = toBool(value, ns + "jitter_bound");
  // Refinement after the search (core PoseRefiner).
  if (get("refine"))
    p.search.refine.enabled = toBool(value, ns + "refine");
  if (get("refine_target"))
  {
    const std::string text = toString(value, ns + "refine_target");
    if (!core::parseRefineTarget(text, &p.search.refine.target))
      throw ParameterError(ns + "refine_target", "is '" + text + "', must be prior or posterior");
  }
  if (get("refine_use_estimate"))
    p.search.refine.use_estimate = toBool(value, ns + "refine_use_estimate");
  if (get("refine_max_iterations"))
  {
    const int count = toInt(value, ns + "refine_max_iterations");
    if (count < 0)
      throw ParameterError(ns + "refine_max_iterations", "is " + std::to_string(count) + ", must be >= 0");
    p.search.refine.max_iterations = static_cast<std::size_t>(count);
  }
  if (get("refine_time_limit_sec"))
    p.search.refine.time_limit_sec = toNumber(value, ns + "refine_time_limit_sec");
  if (get("show_refined_poses"))
    p.show_refined_poses = toBool(value, ns + "show_refined_poses");
  if (get("propose_hypotheses"))
  {
    // Hypotheses the search proposes itself (core ProposingSearch): a list of mean, settled.
    const core::Value list = schema([&] { return valueFromXmlRpc(value, ns + "propose_hypotheses"); });
    if (!list.isList())
      throw ParameterError(ns + "propose_hypotheses", "must be a list of mean, settled; got " + list.typeName());
    std::vector<std::string> names;
    for (const core::Value& name : list.elements())
      names.push_back(schema([&] { return name.asString(); }));
    std::string bad;
    if (!core::parseProposals(names, &p.search.propose, &bad))
      throw ParameterError(ns + "propose_hypotheses", "has '" + bad + "', allowed: mean, settled");
  }
  if (get("penetration_threshold_m"))
    p.physics.penetration_threshold_m = toNumber(value, ns + "penetration_threshold_m");
  if (get("jitter_threshold"))
    p.physics.jitter_threshold = toNumber(value, ns + "jitter_threshold");
  if (get("settle_time_sec"))
    p.physics.settle_time_sec = toNumber(value, ns + "settle_time_sec");
  if (get("time_step_sec"))
    p.physics.time_step_sec = toNumber(value, ns + "time_step_sec");
  if (get("ground_plane"))
    p.ground_plane = toBool(value, ns + "ground_plane");
  if (get("ground_height_m"))
    p.ground_height_m = toNumber(value, ns + "ground_height_m");
  if (get("max_hypothesis_age_sec"))
    p.max_hypothesis_age_sec = toNumber(value, ns + "max_hypothesis_age_sec");
  if (get("max_rate_hz"))
    p.max_rate_hz = toNumber(value, ns + "max_rate_hz");
  if (get("transform_timeout_sec"))
    p.transform_timeout_sec = toNumber(value, ns + "transform_timeout_sec");
  if (get("expected_input_rate_hz"))
    p.expected_input_rate_hz = toNumber(value, ns + "expected_input_rate_hz");
  if (get("sync"))
    p.sync = toString(value, ns + "sync");
  if (get("sync_slop_sec"))
    p.sync_slop_sec = toNumber(value, ns + "sync_slop_sec");
  if (get("prefer_previous"))
    p.prefer_previous = toBool(value, ns + "prefer_previous");
  if (get("prefer_previous_distance_m"))
    p.prefer_previous_distance_m = toNumber(value, ns + "prefer_previous_distance_m");
  if (get("prefer_previous_jitter_margin_m"))
    p.prefer_previous_jitter_margin_m = toNumber(value, ns + "prefer_previous_jitter_margin_m");
  if (get("prefer_previous_probability_ratio"))
    p.prefer_previous_probability_ratio = toNumber(value, ns + "prefer_previous_probability_ratio");
  if (get("tf_rate_hz"))
    p.tf_rate_hz = toNumber(value, ns + "tf_rate_hz");
  if (get("publish_trace"))
    p.publish_trace = toBool(value, ns + "publish_trace");
  if (get("max_stamp_lead_sec"))
    p.max_stamp_lead_sec = toNumber(value, ns + "max_stamp_lead_sec");
  if (get("forget_frames_after_sec"))
    p.forget_frames_after_sec = toNumber(value, ns + "forget_frames_after_sec");
  if (get("object_queue_size"))
    p.object_queue_size = toInt(value, ns + "object_queue_size");
  if (get("depth_topic"))
    p.depth_topic = toString(value, ns + "depth_topic");
  if (get("camera_info_topic"))
    p.camera_info_topic = toString(value, ns + "camera_info_topic");
  if (get("max_depth_age_sec"))
    p.max_depth_age_sec = toNumber(value, ns + "max_depth_age_sec");
  if (get("min_depth_fit"))
    p.search.min_depth_fit = toNumber(value, ns + "min_depth_fit");
  if (get("object_topics"))
  {
    if (value.getType() != XmlRpcValue::TypeArray)
    {
      throw ParameterError(ns + "object_topics",
                           "must be a list of topic names, got " + valueFromXmlRpc(value, "").typeName());
    }
    for (int k = 0; k < value.size(); ++k)
    {
      p.object_topics.push_back(toString(value[k], ns + "object_topics[" + std::to_string(k) + "]"));
    }
  }
  if (get("object_models"))
    p.object_models = parseObjectModels(value, ns + "object_models");
  if (get("static_world"))
    p.static_world = parseStaticWorld(value, ns + "static_world", p.object_models);

  const std::string error = p.validate(ns);
  if (!error.empty())
  {
    throw ParameterError(error);
  }
  p.unknown_keys = unknownParameterKeys(private_nh, known);
  for (const std::string& key : p.unknown_keys)
  {
    ROS_WARN_STREAM("parameter " << key << ": unknown key, ignored (config/default.yaml lists the node's parameters)");
  }
  return p;
}

}  // namespace physics_mapper
