/**
 * @file mapper_node.h
 * @brief physics_mapper_node: hypotheses in, the physically consistent map out (Fig. 2 of the
 * report: pose estimation -> physics simulation -> map).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/Pose.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <boost/thread/recursive_mutex.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "physics_mapper/ConfigurationResult.h"
#include "physics_mapper/ObjectHypotheses.h"
#include "physics_mapper/PhysicsMapperConfig.h"
#include "physics_mapper/SceneHypotheses.h"
#include "physics_mapper/ValidateConfiguration.h"
#include "physics_mapper/core/scene.h"
#include "physics_mapper/core/search_result.h"
#include "physics_mapper/ros/marker_builder.h"
#include "physics_mapper/ros/parameters.h"
#include "physics_mapper/ros/rate_limiter.h"
#include "physics_mapper/ros/scene_assembler.h"

namespace physics_mapper
{
/** @brief Topic and service names, relative to the node's private namespace. */
namespace names
{
constexpr char kSceneHypotheses[] = "scene_hypotheses";
constexpr char kResult[] = "result";
constexpr char kMapMarkers[] = "map_markers";
constexpr char kHypothesisMarkers[] = "hypothesis_markers";
constexpr char kValidateConfiguration[] = "validate_configuration";
constexpr char kRenderedDepth[] = "rendered_depth";
}  // namespace names

/** @brief Queue of ~scene_hypotheses: a whole scene supersedes the previous one. */
constexpr uint32_t kSceneQueueSize = 1;
/** @brief Queue of each object topic: a few arrays per estimator between two callbacks. */
constexpr uint32_t kObjectQueueSize = 5;
/** @brief Queue of the latched outputs (~result, the marker arrays): only the latest counts. */
constexpr uint32_t kOutputQueueSize = 1;
/** @brief Period of the diagnostics poll (s). Updater::update() publishes once per
 *  ~diagnostic_period (1 s); polling at that same period would skip every other publication. */
constexpr double kDiagnosticsPollSec = 0.1;
/** @brief How much later than the last stamp sent a changed pose of a frame goes out on tf when
 *  its result's stamp was sent already (ns). Not 1 ns: tf2's Python binding converts stamps
 *  through a double (to_sec()), which resolves about 0.24 us at today's epoch, so its listeners
 *  would still see a repeated stamp. */
constexpr int32_t kRepeatedStampStepNsec = 1000;
/** @brief Throttle of the per-search warning on NO_VALID_CONFIGURATION (s): a scene that has
 *  none gives one per search, several a second. */
constexpr double kNoValidWarningPeriodSec = 10.0;

/**
 * @brief Applies the per-call overrides of a ValidateConfiguration request (a number <= 0 or an
 * empty string means "the node's parameter") to `parameters`.
 * @return empty on success, else a message naming the request field and the allowed values
 */
std::string applyOverrides(const ValidateConfiguration::Request& request, NodeParameters* parameters);

/**
 * @brief The ROS node. It owns a core::ConfigurationSearch per search (Algorithm 1) and only
 * converts, checks and publishes; every decision is the core's.
 *
 * Topic input is assembled per object (SceneAssembler) and searched at most max_rate_hz times
 * per second: the latest input wins, and an input superseded before its search ran is counted
 * as skipped in the diagnostics. Every failure, on topics or the service, becomes a
 * ConfigurationResult with a status and a message naming the object, hypothesis and field; no
 * exception leaves a callback.
 */
class MapperNode
{
 public:
  /**
   * @param nh resolves object_topics
   * @param private_nh parameters, topics and the service
   * @throws ParameterError on a bad parameter (naming its full key)
   */
  MapperNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh);

 private:
  /** @brief Statistics shown in the diagnostics. */
  struct Counters
  {
    std::uint64_t inputs = 0;
    std::uint64_t rejected_inputs = 0;
    std::uint64_t dropped_stale = 0;
    std::uint64_t searches = 0;
    std::uint64_t service_calls = 0;
    std::map<std::uint8_t, std::uint64_t> by_status;
  };

  void onSceneHypotheses(const SceneHypotheses::ConstPtr& msg);
  void onObjectHypotheses(const ObjectHypotheses::ConstPtr& msg);
  /**
   * @brief Checks a topic input before it is stored: `trial` is a copy of the assembler with the
   * input added, and its assembled scene must pass the same checks as a search (SceneConverter,
   * which ends with core::InputCheck::sanitise), with frames taken as world_frame (they are
   * looked up when the stored scene is searched). A bad input is reported as INVALID_INPUT on
   * ~result, stamped with `input` (the input's header), and dropped: one bad array must not
   * replace an object's last good one and block every later search.
   */
  bool acceptInput(SceneAssembler* trial, const std_msgs::Header& input, const std::string& what);
  /** @brief After the assembler cleared itself on a clock jump back: forgets the tf stamps. */
  void onTimeJump(const std::string& what);
  /** @brief Latest-wins rate limiting (RateLimiter): search now, or once the period since the
   *  last search has passed. */
  void scheduleSearch();
  void onDeferredSearch(const ros::TimerEvent& event);
  void searchAssembled();

  bool onValidateConfiguration(ValidateConfiguration::Request& request, ValidateConfiguration::Response& response);

  /**
   * @brief Converts, searches and publishes. Never throws: every failure is in the returned
   * result's status and message (which is also published on ~result).
   */
  ConfigurationResult process(const SceneHypotheses& msg, const NodeParameters& parameters,
                              const ValidateConfiguration::Request* depth_request = nullptr);
  /** @brief Counts, keeps for the diagnostics and publishes on ~result; returns `result`. */
  ConfigurationResult report(const ConfigurationResult& result);
  void publishMap(const core::Scene& scene, const core::SearchResult& result, const ConfigurationResult& msg);
  core::Pose lookupTransform(const std::string& target, const std::string& source, const ros::Time& stamp,
                             double timeout_sec);

  void onReconfigure(PhysicsMapperConfig& config, uint32_t level);
  void diagnoseSearch(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseInput(diagnostic_updater::DiagnosticStatusWrapper& status);

  NodeParameters parameters() const;

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;

  mutable std::mutex parameters_mutex_;
  NodeParameters parameters_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  /** @brief What was last broadcast for one child frame. */
  struct SentTransform
  {
    ros::Time input_stamp;  ///< the result's stamp that started this run of sends
    ros::Time sent_stamp;   ///< the stamp last sent (input_stamp, or later by kRepeatedStampStepNsec steps)
    geometry_msgs::Pose pose;
  };
  /** Per child frame. tf2 drops a repeated stamp (TF_REPEATED_DATA), so a changed pose with a
   *  stamp already sent goes out kRepeatedStampStepNsec after the last one sent. */
  std::map<std::string, SentTransform> last_tf_;

  SceneAssembler assembler_;
  RateLimiter rate_limiter_;
  ros::Timer deferred_timer_;

  ros::Publisher result_pub_;
  ros::Publisher map_markers_pub_;
  ros::Publisher hypothesis_markers_pub_;
  ros::Publisher rendered_depth_pub_;  ///< the selection's rendering, in the depth image's camera
  ros::Subscriber scene_sub_;
  std::vector<ros::Subscriber> object_subs_;
  ros::ServiceServer validate_service_;

  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PhysicsMapperConfig>> reconfigure_server_;

  diagnostic_updater::Updater diagnostics_;
  /** Bounds of input_frequency_ (FrequencyStatus keeps pointers to them). */
  double min_input_hz_ = 0.0;
  double max_input_hz_ = 0.0;
  /** Only when expected_input_rate_hz > 0. */
  std::unique_ptr<diagnostic_updater::FrequencyStatus> input_frequency_;
  ros::Timer diagnostics_timer_;

  Counters counters_;
  ConfigurationResult last_result_;
  bool have_result_ = false;
};

}  // namespace physics_mapper
