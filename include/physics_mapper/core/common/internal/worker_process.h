/**
 * @file worker_process.h
 * @brief Forked worker processes and their pipes, shared by ClusterWorkers and SettlePool.
 *
 * Internal to the core. ODE's QuickStep draws its constraint shuffles from one process-wide
 * generator, so work that must stay bit-identical to a single process runs in forked processes,
 * each with its own copy of ODE's state (docs/performance.md, "Both cores").
 */
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
/**
 * @brief One forked child talking to this process over pipes. The child runs `body` and ends
 * with _exit (no atexit handlers, no flushing of the parent's buffers). A child forked from a
 * multi-threaded process may block for ever on a lock another thread held at the fork: a parent
 * waiting for it must give up after kStuckSec without an answer and kill it.
 */
class WorkerProcess
{
 public:
  /** Seconds a worker may stay silent while it owes an answer before it is taken as stuck. */
  static constexpr double kStuckSec = 1.0;

  /** The child's body: reads requests from `in` (-1 without an input pipe), writes to `out`;
   *  returns its exit status. */
  using Body = std::function<int(int in, int out)>;

  WorkerProcess() = default;
  ~WorkerProcess();
  WorkerProcess(WorkerProcess&& other) noexcept;
  WorkerProcess& operator=(WorkerProcess&& other) noexcept;
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  /**
   * @brief Forks a child running `body`.
   * @param with_input also a pipe from this process to the child
   * @param close_in_child descriptors of this process the child closes first (other workers'
   *   pipes, so that each sees end of file when this process closes its end)
   * @return false if no pipe or process could be made
   */
  bool start(const Body& body, bool with_input, const std::vector<int>& close_in_child = {});

  bool running() const
  {
    return pid_ > 0;
  }
  pid_t pid() const
  {
    return pid_;
  }
  /** @brief This process's end of the child's output (-1 once closed). */
  int from() const
  {
    return from_;
  }
  /** @brief This process's end of the child's input (-1 without one or once closed). */
  int to() const
  {
    return to_;
  }

  /** @brief Reads what is available from the child's output into `buffer` (never blocks once
   *  poll said readable). @return false at end of file or on an error (the pipe is closed). */
  bool readSome(std::string* buffer);
  /** @brief Kills the child (SIGKILL) if it runs, closes the pipes and reaps it. */
  void stop();
  /** @brief Closes the pipes and waits for the child to end by itself. */
  void join();

  /** @brief Writes all of `data` to `fd`, retrying on EINTR. @return false on an error. */
  static bool writeAll(int fd, const char* data, std::size_t size);
  /** @brief Reads exactly `size` bytes from `fd` (blocking). @return false at end of file. */
  static bool readAll(int fd, char* data, std::size_t size);

 private:
  void closePipes();
  void reap();

  pid_t pid_ = -1;
  int from_ = -1;
  int to_ = -1;
};

}  // namespace core
}  // namespace physics_mapper
