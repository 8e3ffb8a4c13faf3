#include "physics_mapper/core/search/internal/cluster_workers.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "physics_mapper/core/common/internal/worker_process.h"
#include "physics_mapper/core/result/internal/search_result_codec.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** The worker: runs its jobs in order and writes (job index, length, bytes) for each. */
int work(int fd, const std::vector<ClusterWorkers::Job>& jobs, const std::vector<std::size_t>& mine,
         const PhysicsParameters& physics, const SearchParameters& search, const Deadline& deadline)
{
  for (std::size_t m = 0; m < mine.size(); ++m)
  {
    const ClusterWorkers::Job& job = jobs[mine[m]];
    ClusterSearch::Limits limits = job.limits;
    limits.time_budget_sec = deadline.remainingSec() / static_cast<double>(mine.size() - m);
    const std::string bytes =
        SearchResultCodec::encode(ClusterSearch(*job.scene, physics, search, SearchHooks()).run(limits));
    const std::uint64_t header[2] = {mine[m], bytes.size()};
    if (!WorkerProcess::writeAll(fd, reinterpret_cast<const char*>(header), sizeof(header)) ||
        !WorkerProcess::writeAll(fd, bytes.data(), bytes.size()))
      return 1;
  }
  return 0;
}
}  // namespace

std::vector<std::unique_ptr<SearchResult>> ClusterWorkers::run(const std::vector<Job>& jobs, int workers,
                                                               const PhysicsParameters& physics,
                                                               const SearchParameters& search, const SearchHooks& hooks,
                                                               const Deadline& deadline)
{
  std::vector<std::unique_ptr<SearchResult>> results(jobs.size());
  workers = std::max(1, std::min<int>(workers, static_cast<int>(jobs.size())));
  // Largest first to the least loaded worker; each worker keeps the jobs' own order.
  std::vector<std::size_t> by_weight(jobs.size());
  std::iota(by_weight.begin(), by_weight.end(), 0);
  std::stable_sort(by_weight.begin(), by_weight.end(),
                   [&jobs](std::size_t a, std::size_t b) { return jobs[a].weight > jobs[b].weight; });
  std::vector<std::vector<std::size_t>> share(workers);
  std::vector<double> load(workers, 0.0);
  for (std::size_t j : by_weight)
  {
    const std::size_t w = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    share[w].push_back(j);
    load[w] += jobs[j].weight;
  }
  for (std::vector<std::size_t>& mine : share)
    std::sort(mine.begin(), mine.end());

  // The workers run without the hooks: should_stop may read memory of this process that a
  // worker would only see as it was at fork time, so the parent asks it and kills the workers.
  SearchParameters child_search = search;
  // Each worker searches its clusters alone: the cores are already shared out between clusters.
  child_search.threads = 1;
  const Deadline child_deadline = Deadline(Deadline::Clock::now(), deadline.remainingSec());

  std::vector<WorkerProcess> processes;
  std::vector<int> fds;
  for (int w = 0; w < workers; ++w)
  {
    WorkerProcess process;
    const std::vector<std::size_t>& mine = share[w];
    if (!process.start([&](int, int out) { return work(out, jobs, mine, physics, child_search, child_deadline); },
                       false, fds))
      break;
    fds.push_back(process.from());
    processes.push_back(std::move(process));
  }

  // Read every worker's pipe as it fills (a worker blocks on a full pipe), asking should_stop.
  std::vector<std::string> buffers(processes.size());
  std::size_t still_open = processes.size();
  // A worker ends by its own copy of the deadline; one that has not answered
  // WorkerProcess::kStuckSec later is stuck (e.g. on a lock some other thread of this process
  // held at the fork) and is killed, so the budget stays hard.
  const double remaining = deadline.remainingSec();
  const bool bounded = remaining < 1e6;
  const Deadline::Clock::time_point give_up =
      Deadline::Clock::now() + std::chrono::duration_cast<Deadline::Clock::duration>(
                                   std::chrono::duration<double>(bounded ? remaining + WorkerProcess::kStuckSec : 0.0));
  while (still_open > 0)
  {
    if (deadline.cancelled() || (hooks.should_stop && hooks.should_stop()) ||
        (bounded && Deadline::Clock::now() > give_up))
      break;
    std::vector<pollfd> polled;
    std::vector<std::size_t> index;
    for (std::size_t k = 0; k < processes.size(); ++k)
      if (processes[k].from() >= 0)
      {
        polled.push_back(pollfd{processes[k].from(), POLLIN, 0});
        index.push_back(k);
      }
    const int ready = poll(polled.data(), polled.size(), 10);
    if (ready < 0 && errno != EINTR)
      break;
    for (std::size_t p = 0; p < polled.size(); ++p)
    {
      if (!(polled[p].revents & (POLLIN | POLLHUP | POLLERR)))
        continue;
      if (!processes[index[p]].readSome(&buffers[index[p]]))
        --still_open;
    }
  }
  // Workers still running were stopped or are stuck: killed; the others are reaped.
  for (WorkerProcess& process : processes)
    process.stop();
  // Complete records only: a killed worker's last one may be cut.
  for (const std::string& buffer : buffers)
  {
    std::size_t at = 0;
    std::uint64_t header[2];
    while (at + sizeof(header) <= buffer.size())
    {
      std::memcpy(header, buffer.data() + at, sizeof(header));
      at += sizeof(header);
      if (header[0] >= jobs.size() || at + header[1] > buffer.size())
        break;
      std::unique_ptr<SearchResult> r(new SearchResult);
      if (SearchResultCodec::decode(buffer.substr(at, header[1]), r.get()))
        results[header[0]] = std::move(r);
      at += header[1];
    }
  }
  return results;
}

}  // namespace core
}  // namespace physics_mapper
