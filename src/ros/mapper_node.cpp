#include "physics_mapper/ros/mapper_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "physics_mapper/core/configuration_search.h"
#include "physics_mapper/core/input_error.h"
#include "physics_mapper/ros/conversions.h"
#include "physics_mapper/ros/scene_converter.h"

namespace physics_mapper
{
namespace
{
/** @brief Override of a positive number: <= 0 means "the node's parameter"; NaN/Inf rejected. */
std::string overridePositive(double value, const char* field, double* target)
{
  if (!std::isfinite(value))
  {
    std::ostringstream out;
    out << "request field '" << field << "' is " << value << ": must be finite (<= 0: the node's parameter)";
    return out.str();
  }
  if (value > 0.0)
  {
    *target = value;
  }
  return "";
}

bool samePose(const geometry_msgs::Pose& a, const geometry_msgs::Pose& b)
{
  return a.position.x == b.position.x && a.position.y == b.position.y && a.position.z == b.position.z &&
         a.orientation.x == b.orientation.x && a.orientation.y == b.orientation.y &&
         a.orientation.z == b.orientation.z && a.orientation.w == b.orientation.w;
}

void toConfig(const NodeParameters& p, PhysicsMapperConfig* config)
{
  config->probability_threshold = p.search.probability_threshold;
  config->time_budget_sec = p.search.time_budget_sec;
  config->max_configurations = static_cast<int>(p.search.max_configurations);
  config->penetration_threshold_m = p.physics.penetration_threshold_m;
  config->jitter_threshold = p.physics.jitter_threshold;
  config->settle_time_sec = p.physics.settle_time_sec;
  config->selection = core::toString(p.search.selection);
  config->strategy = core::toString(p.search.strategy);
}

/** @return empty when the configuration is valid, else what is wrong */
std::string fromConfig(const PhysicsMapperConfig& config, NodeParameters* p)
{
  p->search.probability_threshold = config.probability_threshold;
  p->search.time_budget_sec = config.time_budget_sec;
  if (config.max_configurations < 0)
  {
    return "max_configurations must be >= 0";
  }
  p->search.max_configurations = static_cast<std::size_t>(config.max_configurations);
  p->physics.penetration_threshold_m = config.penetration_threshold_m;
  p->physics.jitter_threshold = config.jitter_threshold;
  p->physics.settle_time_sec = config.settle_time_sec;
  if (!core::parseSelection(config.selection, &p->search.selection))
  {
    return "selection '" + config.selection + "' must be min_jitter or max_probability";
  }
  if (!core::parseStrategy(config.strategy, &p->search.strategy))
  {
    return "strategy '" + config.strategy + "' must be fast or paper";
  }
  return p->validate("");
}
}  // namespace

std::string applyOverrides(const ValidateConfiguration::Request& request, NodeParameters* parameters)
{
  std::string error;
  core::SearchParameters& search = parameters->search;
  core::PhysicsParameters& physics = parameters->physics;
  if (error.empty())
    error = overridePositive(request.time_budget_sec, "time_budget_sec", &search.time_budget_sec);
  if (error.empty())
    error = overridePositive(request.probability_threshold, "probability_threshold", &search.probability_threshold);
  if (error.empty())
    error =
        overridePositive(request.penetration_threshold_m, "penetration_threshold_m", &physics.penetration_threshold_m);
  if (error.empty())
    error = overridePositive(request.jitter_threshold, "jitter_threshold", &physics.jitter_threshold);
  if (error.empty())
    error = overridePositive(request.settle_time_sec, "settle_time_sec", &physics.settle_time_sec);
  if (!error.empty())
  {
    return error;
  }
  if (request.max_configurations > 0)
  {
    search.max_configurations = static_cast<std::size_t>(request.max_configurations);
  }
  if (!request.selection.empty() && !core::parseSelection(request.selection, &search.selection))
  {
    return "request field 'selection' is '" + request.selection +
           "': must be min_jitter, max_probability or empty (the node's parameter)";
  }
  if (!request.strategy.empty() && !core::parseStrategy(request.strategy, &search.strategy))
  {
    return "request field 'strategy' is '" + request.strategy +
           "': must be fast, paper or empty (the node's parameter)";
  }
  const std::string invalid = parameters->validate("request field ");
  return invalid;
}

MapperNode::MapperNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
    : nh_(nh),
      private_nh_(private_nh),
      parameters_(loadParameters(private_nh)),
      tf_listener_(tf_buffer_),
      diagnostics_(nh, private_nh)
{
  const NodeParameters p = parameters_;
  assembler_.setMaxAge(p.max_hypothesis_age_sec);

  result_pub_ = private_nh_.advertise<ConfigurationResult>(names::kResult, kOutputQueueSize, true);
  map_markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>(names::kMapMarkers, kOutputQueueSize, true);
  hypothesis_markers_pub_ =
      private_nh_.advertise<visualization_msgs::MarkerArray>(names::kHypothesisMarkers, kOutputQueueSize, true);

  // dynamic_reconfigure: seed the server with the validated parameters so that the callback's
  // first call (level ~0) sees them rather than values clamped to the .cfg ranges.
  reconfigure_server_.reset(new dynamic_reconfigure::Server<PhysicsMapperConfig>(reconfigure_mutex_, private_nh_));
  PhysicsMapperConfig initial;
  toConfig(p, &initial);
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    reconfigure_server_->updateConfig(initial);
  }
  reconfigure_server_->setCallback([this](PhysicsMapperConfig& config, uint32_t level)
                                   { onReconfigure(config, level); });

  diagnostics_.setHardwareID("none");
  if (p.expected_input_rate_hz > 0.0)
  {
    // Warns below 90 % of the expected rate over the last 10 diagnostic periods (~10 s); no upper bound,
    // since inputs faster than max_rate_hz are merged (latest wins), not a fault.
    min_input_hz_ = p.expected_input_rate_hz;
    max_input_hz_ = std::numeric_limits<double>::infinity();
    input_frequency_.reset(new diagnostic_updater::FrequencyStatus(
        diagnostic_updater::FrequencyStatusParam(&min_input_hz_, &max_input_hz_, 0.1, 10), "input rate"));
    diagnostics_.add(*input_frequency_);
  }
  diagnostics_.add("input", this, &MapperNode::diagnoseInput);
  diagnostics_.add("search", this, &MapperNode::diagnoseSearch);
  diagnostics_timer_ = private_nh_.createTimer(ros::Duration(kDiagnosticsPollSec),
                                               [this](const ros::TimerEvent&) { diagnostics_.update(); });

  scene_sub_ = private_nh_.subscribe(names::kSceneHypotheses, kSceneQueueSize, &MapperNode::onSceneHypotheses, this);
  for (const std::string& topic : p.object_topics)
  {
    object_subs_.push_back(nh_.subscribe(topic, kObjectQueueSize, &MapperNode::onObjectHypotheses, this));
  }
  validate_service_ =
      private_nh_.advertiseService(names::kValidateConfiguration, &MapperNode::onValidateConfiguration, this);
  deferred_timer_ = private_nh_.createTimer(ros::Duration(1.0), &MapperNode::onDeferredSearch, this, true, false);

  ROS_INFO_STREAM("physics_mapper: world frame '" << p.world_frame << "', " << p.object_models.size()
                                                  << " object models, " << p.static_world.size() << " static objects, "
                                                  << p.object_topics.size() << " object topics");
}

NodeParameters MapperNode::parameters() const
{
  std::lock_guard<std::mutex> lock(parameters_mutex_);
  return parameters_;
}

void MapperNode::onReconfigure(PhysicsMapperConfig& config, uint32_t /*level*/)
{
  // Exceptions here would only be logged by dynamic_reconfigure: validate, and on a bad value
  // hand the current configuration back so the server shows what is in force.
  std::lock_guard<std::mutex> lock(parameters_mutex_);
  NodeParameters candidate = parameters_;
  const std::string error = fromConfig(config, &candidate);
  if (!error.empty())
  {
    ROS_WARN_STREAM("physics_mapper: rejected reconfiguration: " << error);
    toConfig(parameters_, &config);
    return;
  }
  parameters_ = candidate;
}

void MapperNode::onSceneHypotheses(const SceneHypotheses::ConstPtr& msg)
{
  try
  {
    if (input_frequency_)
    {
      input_frequency_->tick();
    }
    ++counters_.inputs;
    const ros::Time receipt = ros::Time::now();
    SceneAssembler trial = assembler_;
    trial.addScene(*msg, receipt);
    if (!acceptInput(&trial, msg->header, "scene_hypotheses"))
    {
      return;
    }
    if (assembler_.addScene(*msg, receipt))
    {
      onTimeJump("scene_hypotheses");
    }
    scheduleSearch();
  }
  catch (const std::exception& error)
  {
    // process() reports every failure in a result; this guards the code around it.
    ROS_ERROR_STREAM_THROTTLE(2.0, "physics_mapper: scene_hypotheses input: " << error.what());
  }
}

void MapperNode::onObjectHypotheses(const ObjectHypotheses::ConstPtr& msg)
{
  try
  {
    if (input_frequency_)
    {
      input_frequency_->tick();
    }
    ++counters_.inputs;
    const ros::Time receipt = ros::Time::now();
    const std::string what = "hypotheses of '" + msg->object_id + "'";
    SceneAssembler trial = assembler_;
    trial.addObject(*msg, receipt);
    if (!acceptInput(&trial, msg->header, what))
    {
      return;
    }
    if (assembler_.addObject(*msg, receipt))
    {
      onTimeJump(what);
    }
    scheduleSearch();
  }
  catch (const std::exception& error)
  {
    ROS_ERROR_STREAM_THROTTLE(2.0, "physics_mapper: object hypotheses input: " << error.what());
  }
}

bool MapperNode::acceptInput(SceneAssembler* trial, const std_msgs::Header& input, const std::string& what)
{
  const NodeParameters p = parameters();
  trial->setMaxAge(p.max_hypothesis_age_sec);
  const SceneHypotheses scene = trial->assemble();
  if (scene.objects.empty())
  {
    return true;  // the input is stale already: the search drops and counts it
  }
  // Frames as world_frame: local coordinates are bounded as world ones (1000 m), so this
  // rejects nothing a search with the real transforms would accept for its values.
  const TransformLookup identity = [](const std::string&, const std::string&, const ros::Time&)
  { return core::Pose(); };
  try
  {
    SceneConverter(p.object_models, p.staticWorld(), p.world_frame).convert(scene, identity);
    return true;
  }
  catch (const core::InputError& error)
  {
    ++counters_.rejected_inputs;
    const std::string message = "rejected " + what + " (the previous input is kept): " + error.what();
    ROS_WARN_STREAM_THROTTLE(2.0, "physics_mapper: " << message);
    std_msgs::Header header;
    header.frame_id = p.world_frame;
    header.stamp = input.stamp.isZero() ? ros::Time::now() : input.stamp;
    report(failureResult(ConfigurationResult::INVALID_INPUT, message, header));
    return false;
  }
}

void MapperNode::onTimeJump(const std::string& what)
{
  last_tf_.clear();
  ROS_WARN_STREAM("physics_mapper: the clock jumped back by more than "
                  << SceneAssembler::kTimeJumpSec << " s at the " << what
                  << " (rosbag play --loop, a restarted simulation?): forgot every stored hypothesis array and "
                     "static object and started again from this input");
}

void MapperNode::scheduleSearch()
{
  rate_limiter_.setRate(parameters().max_rate_hz);
  ros::Duration delay;
  switch (rate_limiter_.onInput(ros::Time::now(), &delay))
  {
    case RateLimiter::Action::kSearchNow:
      searchAssembled();
      break;
    case RateLimiter::Action::kDefer:
      deferred_timer_.stop();
      deferred_timer_.setPeriod(delay);
      deferred_timer_.start();
      break;
    case RateLimiter::Action::kSupersede:
      break;  // the waiting search will see this input too (latest wins)
  }
}

void MapperNode::onDeferredSearch(const ros::TimerEvent& /*event*/)
{
  try
  {
    if (rate_limiter_.onTimer(ros::Time::now()))
    {
      searchAssembled();
    }
  }
  catch (const std::exception& error)
  {
    ROS_ERROR_STREAM_THROTTLE(2.0, "physics_mapper: deferred search: " << error.what());
  }
}

void MapperNode::searchAssembled()
{
  std::vector<std::string> dropped;
  const NodeParameters p = parameters();
  assembler_.setMaxAge(p.max_hypothesis_age_sec);
  const SceneHypotheses scene = assembler_.assemble(&dropped);
  counters_.dropped_stale += dropped.size();
  for (const std::string& id : dropped)
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "physics_mapper: dropped the hypotheses of '"
                                      << id << "', older than max_hypothesis_age_sec " << p.max_hypothesis_age_sec
                                      << " s against the newest input");
  }
  const ConfigurationResult result = process(scene, p);
  // Separate call sites, hence separate throttles: frequent NO_VALID_CONFIGURATION warnings
  // must not hide a rarer failure.
  if (result.status == ConfigurationResult::NO_VALID_CONFIGURATION)
  {
    ROS_WARN_STREAM_THROTTLE(kNoValidWarningPeriodSec,
                             "physics_mapper: " << statusName(result.status) << ": " << result.message);
  }
  else if (result.status != ConfigurationResult::SUCCESS)
  {
    ROS_WARN_STREAM_THROTTLE(2.0, "physics_mapper: " << statusName(result.status) << ": " << result.message);
  }
}

bool MapperNode::onValidateConfiguration(ValidateConfiguration::Request& request,
                                         ValidateConfiguration::Response& response)
{
  ++counters_.service_calls;
  NodeParameters p = parameters();
  std_msgs::Header header;
  header.frame_id = p.world_frame;
  header.stamp = request.scene.header.stamp.isZero() ? ros::Time::now() : request.scene.header.stamp;
  try
  {
    const std::string error = applyOverrides(request, &p);
    if (!error.empty())
    {
      response.result = report(failureResult(ConfigurationResult::INVALID_INPUT, error, header));
      return true;
    }
    if (!request.scene.objects.empty())
    {
      response.result = process(request.scene, p);
      return true;
    }
    // No objects: the latest scene assembled from the topics, plus the request's statics.
    SceneHypotheses scene = assembler_.assemble();
    if (scene.objects.empty())
    {
      response.result = report(failureResult(ConfigurationResult::INVALID_INPUT,
                                             "field 'scene.objects' is empty and no hypotheses have arrived on the "
                                             "topics (~scene_hypotheses, object_topics)",
                                             header));
      return true;
    }
    if (!request.scene.static_objects.empty())
    {
      if (!scene.static_objects.empty() && scene.header.frame_id != request.scene.header.frame_id)
      {
        response.result = report(failureResult(
            ConfigurationResult::INVALID_INPUT,
            "field 'scene.static_objects': the request's frame '" + request.scene.header.frame_id +
                "' differs from that of the assembled scene's static objects '" + scene.header.frame_id + "'",
            header));
        return true;
      }
      scene.header.frame_id = request.scene.header.frame_id;
      scene.static_objects.insert(scene.static_objects.end(), request.scene.static_objects.begin(),
                                  request.scene.static_objects.end());
    }
    response.result = process(scene, p);
  }
  catch (const std::exception& error)
  {
    // process() catches everything itself; this guards the code around it.
    response.result =
        failureResult(ConfigurationResult::INTERNAL_ERROR, std::string("internal error: ") + error.what(), header);
  }
  return true;
}

ConfigurationResult MapperNode::report(const ConfigurationResult& result)
{
  ++counters_.by_status[result.status];
  last_result_ = result;
  have_result_ = true;
  result_pub_.publish(result);
  if (result.status != ConfigurationResult::SUCCESS && result.status != ConfigurationResult::NO_VALID_CONFIGURATION)
  {
    diagnostics_.force_update();
  }
  return result;
}

core::Pose MapperNode::lookupTransform(const std::string& target, const std::string& source, const ros::Time& stamp,
                                       double timeout_sec)
{
  try
  {
    const geometry_msgs::TransformStamped transform =
        tf_buffer_.lookupTransform(target, source, stamp, ros::Duration(timeout_sec));
    const Eigen::Isometry3d isometry = tf2::transformToEigen(transform);
    core::Pose pose(isometry.translation(), Eigen::Quaterniond(isometry.rotation()));
    pose.orientation.normalize();
    return pose;
  }
  catch (const tf2::TransformException& error)
  {
    std::ostringstream out;
    out << "no transform from frame '" << source << "' to world_frame '" << target << "' at t = " << stamp.toSec()
        << ": " << error.what();
    throw TransformError(out.str());
  }
}

ConfigurationResult MapperNode::process(const SceneHypotheses& msg, const NodeParameters& p)
{
  std_msgs::Header header;
  header.frame_id = p.world_frame;
  header.stamp = msg.header.stamp.isZero() ? ros::Time::now() : msg.header.stamp;
  ConfigurationResult result;
  try
  {
    const SceneConverter converter(p.object_models, p.staticWorld(), p.world_frame);
    const TransformLookup lookup =
        [this, &p](const std::string& target, const std::string& source, const ros::Time& stamp)
    { return lookupTransform(target, source, stamp, p.transform_timeout_sec); };
    const core::Scene scene = converter.convert(msg, lookup);
    core::ConfigurationSearch search(scene, p.physics, p.search);
    const core::SearchResult found = search.run();
    ++counters_.searches;
    result = toMsg(found, SceneConverter::objectIds(msg), header);
    publishMap(scene, found, result);
  }
  catch (const TransformError& error)
  {
    result = failureResult(ConfigurationResult::TRANSFORM_FAILED, error.what(), header);
  }
  catch (const core::InputError& error)
  {
    result = failureResult(ConfigurationResult::INVALID_INPUT, error.what(), header);
  }
  catch (const std::exception& error)
  {
    result = failureResult(ConfigurationResult::INTERNAL_ERROR, std::string("internal error: ") + error.what(), header);
  }
  return report(result);
}

void MapperNode::publishMap(const core::Scene& scene, const core::SearchResult& found, const ConfigurationResult& msg)
{
  const MarkerBuilder markers(msg.header.frame_id);
  const core::SearchResult shown = shownResult(found, parameters().show_refined_poses);
  map_markers_pub_.publish(markers.mapMarkers(scene, shown, msg.object_ids, msg.header.stamp));
  hypothesis_markers_pub_.publish(markers.hypothesisMarkers(scene, found, msg.header.stamp));

  std::vector<geometry_msgs::TransformStamped> transforms;
  for (std::size_t i = 0; i < msg.object_ids.size() && i < shown.poses.size(); ++i)
  {
    const geometry_msgs::Pose pose = toMsg(shown.poses[i]);
    ros::Time stamp = msg.header.stamp;
    SentTransform& last = last_tf_[msg.object_ids[i]];
    // A stamp already sent (a second search of the same input stamp, e.g. the assembled scene
    // when only an older object changed) would be dropped by tf2 as TF_REPEATED_DATA, leaving
    // the frame at the old pose: the same pose needs nothing, a new one goes out a step later.
    if (!last.sent_stamp.isZero() && stamp >= last.input_stamp && stamp <= last.sent_stamp)
    {
      if (samePose(pose, last.pose))
      {
        continue;
      }
      stamp = last.sent_stamp + ros::Duration(0, kRepeatedStampStepNsec);
    }
    else
    {
      last.input_stamp = stamp;
    }
    last.sent_stamp = stamp;
    last.pose = pose;
    geometry_msgs::TransformStamped transform;
    transform.header = msg.header;
    transform.header.stamp = stamp;
    transform.child_frame_id = msg.object_ids[i];
    transform.transform.translation.x = pose.position.x;
    transform.transform.translation.y = pose.position.y;
    transform.transform.translation.z = pose.position.z;
    transform.transform.rotation = pose.orientation;
    transforms.push_back(transform);
  }
  if (!transforms.empty())
  {
    tf_broadcaster_.sendTransform(transforms);
  }
}

void MapperNode::diagnoseInput(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "receiving");
  status.add("inputs received", counters_.inputs);
  status.add("inputs skipped (superseded, latest wins)", rate_limiter_.skipped());
  status.add("inputs rejected (bad values)", counters_.rejected_inputs);
  status.add("hypothesis arrays dropped as stale", counters_.dropped_stale);
  status.add("clock jumps back (stored input cleared)", assembler_.timeJumps());
  status.add("objects assembled", assembler_.size());
  status.add("service calls", counters_.service_calls);
}

void MapperNode::diagnoseSearch(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  if (!have_result_)
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "no search yet");
    return;
  }
  const ConfigurationResult& r = last_result_;
  switch (r.status)
  {
    case ConfigurationResult::SUCCESS:
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "last search found a valid configuration");
      break;
    case ConfigurationResult::NO_VALID_CONFIGURATION:
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "last search found no valid configuration");
      break;
    default:
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, statusName(r.status) + ": " + r.message);
      break;
  }
  status.add("last status", statusName(r.status));
  status.add("last message", r.message);
  status.add("last search time (s)", r.elapsed_sec);
  status.add("configurations tested", r.configurations_tested);
  status.add("configurations simulated", r.configurations_simulated);
  status.add("rejected by collision", r.rejected_collision);
  status.add("rejected as unstable", r.rejected_unstable);
  status.add("timed out", r.timed_out ? "true" : "false");
  status.add("searches run", counters_.searches);
  for (const auto& entry : counters_.by_status)
  {
    status.add("results " + statusName(entry.first), entry.second);
  }
}

}  // namespace physics_mapper
