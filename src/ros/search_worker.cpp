#include "physics_mapper/ros/search_worker.h"

#include <utility>

namespace physics_mapper
{
SearchWorker::SearchWorker() : thread_([this] { loop(); }) {}

SearchWorker::~SearchWorker()
{
  shutdown();
}

void SearchWorker::post(Job job, StopReason reason)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (shutdown_)
  {
    return;
  }
  if (have_pending_)
  {
    ++superseded_;
  }
  pending_ = std::move(job);
  have_pending_ = true;
  if (running_ && reason != StopReason::kNone)
  {
    running_stop_->request(reason);
  }
  changed_.notify_all();
}

void SearchWorker::stopRunning(StopReason reason)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ && reason != StopReason::kNone)
  {
    running_stop_->request(reason);
  }
}

void SearchWorker::shutdown()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!shutdown_)
    {
      shutdown_ = true;
      if (have_pending_)
      {
        ++superseded_;
      }
      have_pending_ = false;
      pending_ = Job();
      if (running_)
      {
        running_stop_->request(StopReason::kShutdown);
      }
      changed_.notify_all();
    }
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id())
  {
    thread_.join();
  }
}

void SearchWorker::loop()
{
  std::unique_lock<std::mutex> lock(mutex_);
  while (true)
  {
    changed_.wait(lock, [this] { return shutdown_ || have_pending_; });
    if (shutdown_)
    {
      return;
    }
    Job job = std::move(pending_);
    pending_ = Job();
    have_pending_ = false;
    running_ = true;
    running_since_ = Clock::now();
    running_stop_ = std::make_shared<StopFlag>();
    const std::shared_ptr<StopFlag> stop = running_stop_;
    lock.unlock();
    try
    {
      job(*stop);
    }
    catch (...)
    {
      // A job reports its own failures; nothing may end the thread.
    }
    lock.lock();
    running_ = false;
    ++finished_;
    if (stop->requested())
    {
      ++stopped_;
    }
    changed_.notify_all();
  }
}

bool SearchWorker::busy() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return running_;
}

double SearchWorker::runningSec() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ ? std::chrono::duration<double>(Clock::now() - running_since_).count() : 0.0;
}

std::uint64_t SearchWorker::superseded() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return superseded_;
}

std::uint64_t SearchWorker::stopped() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

std::uint64_t SearchWorker::finished() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_;
}

bool SearchWorker::waitIdle(double timeout_sec) const
{
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_sec),
                           [this] { return shutdown_ || (!running_ && !have_pending_); });
}

}  // namespace physics_mapper
