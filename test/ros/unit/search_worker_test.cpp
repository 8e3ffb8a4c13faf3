/**
 * @file search_worker_test.cpp
 * @brief SearchWorker: one job at a time on its own thread, the latest post wins, a post stops
 * the running job with its reason, shutdown stops and joins.
 */
#include "physics_mapper/ros/search_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

namespace physics_mapper
{
namespace
{
using Reason = SearchWorker::StopReason;

/** A job that runs until asked to stop (or 10 s) and records why it stopped. */
struct LongJob
{
  std::atomic<bool> started{false};
  std::atomic<int> reason{-1};

  SearchWorker::Job job()
  {
    return [this](const SearchWorker::StopFlag& stop)
    {
      started = true;
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (!stop.requested() && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      reason = static_cast<int>(stop.reason());
    };
  }
};

void waitFor(const std::atomic<bool>& flag)
{
  for (int k = 0; k < 5000 && !flag; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(flag);
}

TEST(SearchWorkerTest, RunsJobsOnItsOwnThread)
{
  SearchWorker worker;
  std::atomic<bool> ran{false};
  std::thread::id id;
  worker.post(
      [&](const SearchWorker::StopFlag&)
      {
        id = std::this_thread::get_id();
        ran = true;
      });
  ASSERT_TRUE(worker.waitIdle(5.0));
  EXPECT_TRUE(ran);
  EXPECT_NE(id, std::this_thread::get_id());
  EXPECT_EQ(worker.finished(), 1u);
  EXPECT_EQ(worker.stopped(), 0u);
}

TEST(SearchWorkerTest, ANewerPostStopsTheRunningJobAndSupersedesTheWaitingOne)
{
  SearchWorker worker;
  LongJob first;
  worker.post(first.job());
  waitFor(first.started);
  EXPECT_TRUE(worker.busy());

  std::mutex mutex;
  std::vector<int> ran;
  // Both posted while `first` is still stopping or just stopped: the second replaces the first
  // of them before it can run (unless the thread took it already, when it stops it instead).
  worker.post(
      [&](const SearchWorker::StopFlag&)
      {
        std::lock_guard<std::mutex> l(mutex);
        ran.push_back(1);
      });
  worker.post(
      [&](const SearchWorker::StopFlag&)
      {
        std::lock_guard<std::mutex> l(mutex);
        ran.push_back(2);
      });
  ASSERT_TRUE(worker.waitIdle(5.0));
  EXPECT_EQ(first.reason, static_cast<int>(Reason::kNewerInput));
  ASSERT_FALSE(ran.empty());
  EXPECT_EQ(ran.back(), 2);
  EXPECT_EQ(worker.superseded() + worker.finished(), 3u);
}

TEST(SearchWorkerTest, APostWithoutReasonLetsTheRunningJobFinish)
{
  SearchWorker worker;
  std::atomic<bool> started{false};
  std::atomic<bool> stop_seen{false};
  worker.post(
      [&](const SearchWorker::StopFlag& stop)
      {
        started = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        stop_seen = stop.requested();
      });
  waitFor(started);
  std::atomic<bool> second{false};
  worker.post([&](const SearchWorker::StopFlag&) { second = true; }, Reason::kNone);
  ASSERT_TRUE(worker.waitIdle(5.0));
  EXPECT_FALSE(stop_seen);
  EXPECT_TRUE(second);
}

TEST(SearchWorkerTest, StopRunningGivesItsReasonAndTheFirstReasonSticks)
{
  SearchWorker worker;
  LongJob job;
  worker.post(job.job());
  waitFor(job.started);
  worker.stopRunning(Reason::kReconfigured);
  worker.stopRunning(Reason::kNewerInput);
  ASSERT_TRUE(worker.waitIdle(5.0));
  EXPECT_EQ(job.reason, static_cast<int>(Reason::kReconfigured));
  EXPECT_EQ(worker.stopped(), 1u);
}

TEST(SearchWorkerTest, ShutdownStopsTheRunningJobAndJoinsPromptly)
{
  LongJob job;
  const auto start = std::chrono::steady_clock::now();
  {
    SearchWorker worker;
    worker.post(job.job());
    waitFor(job.started);
    worker.shutdown();
    EXPECT_FALSE(worker.busy());
    worker.post([](const SearchWorker::StopFlag&) { FAIL() << "posted after shutdown"; });
  }
  EXPECT_EQ(job.reason, static_cast<int>(Reason::kShutdown));
  // The job polls every millisecond: far below its 10 s run.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(SearchWorkerTest, AThrowingJobDoesNotEndTheThread)
{
  SearchWorker worker;
  worker.post([](const SearchWorker::StopFlag&) { throw std::runtime_error("job failed"); });
  ASSERT_TRUE(worker.waitIdle(5.0));
  std::atomic<bool> ran{false};
  worker.post([&](const SearchWorker::StopFlag&) { ran = true; });
  ASSERT_TRUE(worker.waitIdle(5.0));
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace physics_mapper
