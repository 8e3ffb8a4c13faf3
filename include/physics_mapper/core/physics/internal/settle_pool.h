/**
 * @file settle_pool.h
 * @brief Settles of one cluster's configurations run ahead in worker processes, for both cores.
 *
 * Internal to the core (used by ClusterSearch, SearchParameters::threads).
 */
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "physics_mapper/core/common/internal/worker_process.h"
#include "physics_mapper/core/physics/physics_validator.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief The search tests configurations in an order that does not depend on their verdicts (a
 * configuration's children are queued when it is taken from the queue), so the settles of the
 * next ones can run ahead while this process commits the results in the search's own order.
 * Each worker is a process forked from this one: it inherits the ODE world of `validator`
 * (every settle starts from a cleaned space and a reseeded generator, so a settle in a worker
 * is bit for bit the one this process would run) and answers settle requests over pipes.
 *
 * The jitter bound makes a settle depend on the reference when it runs, and the reference only
 * decreases: a worker settles under the bound known when the settle was handed out and returns
 * the running sum of peak jitters at every step (SettleLimits::peak_sums). take() then gives
 * exactly the settle under the bound at commit time: stopped at the first step whose sum
 * exceeds it, else the worker's own result. A settle that is missing, cut, failed, or was run
 * under a smaller bound than asked is not given: the caller runs it itself.
 */
class SettlePool
{
 public:
  struct Stats
  {
    std::size_t dispatched = 0;  ///< settles handed to workers
    std::size_t used = 0;        ///< answers taken as they were
    std::size_t restopped = 0;   ///< answers taken stopped earlier at a lower bound
    std::size_t unused = 0;      ///< answers not taken (a smaller bound was asked, cut, failed)
    std::size_t waits = 0;       ///< take() had to wait for an answer
    double wait_sec = 0.0;       ///< time take() spent waiting
    std::size_t failures = 0;    ///< workers found dead or stuck (then killed)
    std::size_t ahead_here = 0;  ///< settles run ahead by this process while it would wait
    double start_sec = 0.0;      ///< time to fork the workers
    void add(const Stats& other);
  };

  /**
   * @param validator the world the workers inherit; this process settles in it while it would
   *   otherwise wait for a worker
   * @param workers processes to fork (>= 1)
   * @param budget_sec each worker stops settling (answers "cut") this long from now
   */
  SettlePool(PhysicsValidator& validator, int workers, double budget_sec);
  ~SettlePool();
  SettlePool(const SettlePool&) = delete;
  SettlePool& operator=(const SettlePool&) = delete;

  /** @brief Workers still running. */
  int running() const;
  /** @brief The settle was already handed out (and not taken yet). */
  bool offered(const std::vector<int>& configuration, const std::vector<int>& objects, bool early,
               const SettleLimits& limits) const;
  /**
   * @brief Offers a settle that the search will probably ask for soon: the least loaded worker
   * with fewer than `depth` settles in flight gets it; if none has room it waits, to be handed
   * out when one has (at a later offer of it), or run by this process while take() would
   * otherwise wait for a worker. The shares thus adapt to the speeds of both.
   * @return true (false if no worker runs: nothing recorded)
   */
  bool offer(const std::vector<int>& configuration, const std::vector<int>& objects, bool early,
             const SettleLimits& limits, std::size_t depth);
  /**
   * @brief The report checkStability(configuration, objects, early, limits) would give, if a
   * worker has it (waiting for one in flight, at most until limits.stop or a worker found stuck).
   * @return false: run the settle in this process
   */
  bool take(const std::vector<int>& configuration, const std::vector<int>& objects, bool early,
            const SettleLimits& limits, StabilityReport* report);
  /** @brief Reads the answers that have arrived, without waiting. */
  void collect();

  const Stats& stats() const
  {
    return stats_;
  }
  /** @brief The stats of every pool of this process ended so far (for the benchmark and tests),
   *  and the pools started. */
  static Stats totals(std::size_t* pools = nullptr);
  /** @brief The workers' process ids (tests kill one to check the fallback). */
  std::vector<pid_t> pids() const;

  /** @brief Request and answer codec (exposed for tests). */
  static std::string encodeReport(std::uint64_t id, const StabilityReport& report, const std::vector<double>& sums);
  static bool decodeReport(const std::string& bytes, std::uint64_t* id, StabilityReport* report,
                           std::vector<double>* sums);

 private:
  enum class State
  {
    kPending,  ///< in flight
    kWaiting,  ///< offered while every worker was full: handed out later, or run here ahead
    kDone,     ///< answered
    kFailed    ///< its worker died or was stuck
  };
  struct Slot
  {
    State state = State::kPending;
    std::uint64_t id = 0;
    int worker = -1;
    double bound = 0.0;              ///< the jitter bound it was settled under
    std::vector<int> configuration;  ///< kWaiting: what to settle
    std::vector<int> objects;
    bool early = false;
    bool accept_at_rest = true;
    StabilityReport report;
    std::vector<double> sums;
  };
  struct Worker
  {
    WorkerProcess process;
    std::string buffer;
    std::size_t in_flight = 0;
    std::chrono::steady_clock::time_point last_heard;
  };

  static std::vector<int> key(const std::vector<int>& configuration, const std::vector<int>& objects, bool early,
                              const SettleLimits& limits);
  /** @brief Parses the complete answers in worker w's buffer. */
  void parse(int w);
  /** @brief Kills worker w; its settles in flight are failed. */
  void fail(int w);
  /** @brief Hands slot `slot` (of key `k`) to the least loaded worker with room.
   *  @return false if none had room */
  bool dispatch(Slot& slot, std::size_t depth);
  /** @brief While this process would wait: settles the oldest waiting slot here.
   *  @return false if there was none */
  bool settleWaiting(const std::function<bool()>& stop);
  /** @brief Drops the oldest finished slots beyond a bounded number. */
  void trim();

  PhysicsValidator& validator_;
  std::vector<Worker> workers_;
  std::map<std::vector<int>, Slot> slots_;
  std::map<std::uint64_t, std::vector<int>> by_id_;
  std::uint64_t next_id_ = 0;
  Stats stats_;
};

}  // namespace core
}  // namespace physics_mapper
