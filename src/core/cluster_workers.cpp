#include "physics_mapper/core/cluster_workers.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "physics_mapper/core/search_result_codec.h"

namespace physics_mapper
{
namespace core
{
namespace
{
bool writeAll(int fd, const char* data, std::size_t size)
{
  while (size > 0)
  {
    const ssize_t n = write(fd, data, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

/** The worker: runs its jobs in order and writes (job index, length, bytes) for each. */
[[noreturn]] void work(int fd, const std::vector<ClusterWorkers::Job>& jobs, const std::vector<std::size_t>& mine,
                       const PhysicsParameters& physics, const SearchParameters& search, const Deadline& deadline)
{
  int status = 0;
  try
  {
    for (std::size_t m = 0; m < mine.size(); ++m)
    {
      const ClusterWorkers::Job& job = jobs[mine[m]];
      ClusterSearch::Limits limits = job.limits;
      limits.time_budget_sec = deadline.remainingSec() / static_cast<double>(mine.size() - m);
      const std::string bytes = SearchResultCodec::encode(ClusterSearch(*job.scene, physics, search).run(limits));
      const std::uint64_t header[2] = {mine[m], bytes.size()};
      if (!writeAll(fd, reinterpret_cast<const char*>(header), sizeof(header)) ||
          !writeAll(fd, bytes.data(), bytes.size()))
      {
        status = 1;
        break;
      }
    }
  }
  catch (...)
  {
    status = 1;
  }
  close(fd);
  _exit(status);  // no atexit handlers, no flushing of the parent's buffers
}
}  // namespace

std::vector<std::unique_ptr<SearchResult>> ClusterWorkers::run(const std::vector<Job>& jobs, int workers,
                                                               const PhysicsParameters& physics,
                                                               const SearchParameters& search, const Deadline& deadline)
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

  // Search parameters for the workers: should_stop may read memory of this process that a
  // worker would only see as it was at fork time, so the parent asks it and kills the workers.
  SearchParameters child_search = search;
  child_search.should_stop = nullptr;
  const Deadline child_deadline = Deadline(Deadline::Clock::now(), deadline.remainingSec());

  std::vector<pid_t> pids;
  std::vector<int> fds;
  for (int w = 0; w < workers; ++w)
  {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0)
      break;
    const pid_t pid = fork();
    if (pid == 0)
    {
      close(pipe_fds[0]);
      for (int fd : fds)
        close(fd);
      work(pipe_fds[1], jobs, share[w], physics, child_search, child_deadline);
    }
    close(pipe_fds[1]);
    if (pid < 0)
    {
      close(pipe_fds[0]);
      break;
    }
    pids.push_back(pid);
    fds.push_back(pipe_fds[0]);
  }

  // Read every worker's pipe as it fills (a worker blocks on a full pipe), asking should_stop.
  std::vector<std::string> buffers(fds.size());
  std::vector<bool> open(fds.size(), true);
  std::size_t still_open = fds.size();
  // A worker ends by its own copy of the deadline; one that has not answered a second later is
  // stuck (e.g. on a lock some other thread of this process held at the fork) and is killed, so
  // the budget stays hard.
  const double remaining = deadline.remainingSec();
  const bool bounded = remaining < 1e6;
  const Deadline::Clock::time_point give_up =
      Deadline::Clock::now() + std::chrono::duration_cast<Deadline::Clock::duration>(
                                   std::chrono::duration<double>(bounded ? remaining + 1.0 : 0.0));
  while (still_open > 0)
  {
    if (deadline.cancelled() || (search.should_stop && search.should_stop()) ||
        (bounded && Deadline::Clock::now() > give_up))
    {
      for (pid_t pid : pids)
        kill(pid, SIGKILL);
      break;
    }
    std::vector<pollfd> polled;
    std::vector<std::size_t> index;
    for (std::size_t k = 0; k < fds.size(); ++k)
      if (open[k])
      {
        polled.push_back(pollfd{fds[k], POLLIN, 0});
        index.push_back(k);
      }
    const int ready = poll(polled.data(), polled.size(), 10);
    if (ready < 0 && errno != EINTR)
      break;
    for (std::size_t p = 0; p < polled.size(); ++p)
    {
      if (!(polled[p].revents & (POLLIN | POLLHUP | POLLERR)))
        continue;
      char chunk[65536];
      const ssize_t n = read(polled[p].fd, chunk, sizeof(chunk));
      if (n > 0)
        buffers[index[p]].append(chunk, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR)
      {
        open[index[p]] = false;
        --still_open;
      }
    }
  }
  for (int fd : fds)
    close(fd);
  for (pid_t pid : pids)
  {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
    {
    }
  }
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
