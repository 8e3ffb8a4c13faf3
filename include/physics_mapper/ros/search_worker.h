/**
 * @file search_worker.h
 * @brief The node's search thread: one job at a time, the latest posted job wins.
 */
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

namespace physics_mapper
{
/**
 * @brief Runs the searches of topic input on a thread of its own, so that no callback waits
 * for a search.
 *
 * At most one job runs and at most one waits. Posting a job replaces the waiting one (counted as
 * superseded: the latest input wins) and asks the running one to stop with the post's reason; a
 * job polls its StopFlag at each configuration boundary (core::SearchHooks::should_stop)
 * and decides itself what a stop means (publish the anytime result or discard it). Plain C++,
 * no ROS.
 */
class SearchWorker
{
 public:
  /** @brief Why a running job was asked to stop. */
  enum class StopReason : int
  {
    kNone = 0,
    kNewerInput = 1,    ///< a newer input was posted: the job may still report what it found
    kReconfigured = 2,  ///< the parameters changed: the job's result is out of date
    kShutdown = 3       ///< the node ends
  };

  /** @brief What a job polls; the first reason given sticks. */
  class StopFlag
  {
   public:
    bool requested() const
    {
      return reason_.load() != static_cast<int>(StopReason::kNone);
    }
    StopReason reason() const
    {
      return static_cast<StopReason>(reason_.load());
    }
    void request(StopReason reason)
    {
      int none = static_cast<int>(StopReason::kNone);
      reason_.compare_exchange_strong(none, static_cast<int>(reason));
    }

   private:
    std::atomic<int> reason_{static_cast<int>(StopReason::kNone)};
  };

  using Job = std::function<void(const StopFlag& stop)>;

  /** @brief Starts the thread. */
  SearchWorker();
  /** @brief shutdown(). */
  ~SearchWorker();
  SearchWorker(const SearchWorker&) = delete;
  SearchWorker& operator=(const SearchWorker&) = delete;

  /**
   * @brief Hands `job` to the thread. A job still waiting is dropped (superseded); the running
   * one is asked to stop for `reason` (kNone: let it finish). Ignored after shutdown().
   */
  void post(Job job, StopReason reason = StopReason::kNewerInput);

  /** @brief Asks the running job, if any, to stop for `reason`; a waiting job stays. */
  void stopRunning(StopReason reason);

  /** @brief Drops the waiting job, stops the running one (kShutdown) and joins the thread.
   *  Idempotent. */
  void shutdown();

  /** @brief A job is running. */
  bool busy() const;
  /** @brief How long the running job has run (s); 0 when idle. */
  double runningSec() const;
  /** @brief Jobs dropped before they ran. */
  std::uint64_t superseded() const;
  /** @brief Jobs asked to stop while running. */
  std::uint64_t stopped() const;
  /** @brief Jobs run to their end (stopped or not). */
  std::uint64_t finished() const;

  /** @brief Waits until no job runs or waits; false on timeout. For tests. */
  bool waitIdle(double timeout_sec) const;

 private:
  using Clock = std::chrono::steady_clock;

  void loop();

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Job pending_;
  bool have_pending_ = false;
  bool running_ = false;
  bool shutdown_ = false;
  Clock::time_point running_since_;
  std::shared_ptr<StopFlag> running_stop_;
  std::uint64_t superseded_ = 0;
  std::uint64_t stopped_ = 0;
  std::uint64_t finished_ = 0;
  std::thread thread_;
};

}  // namespace physics_mapper
