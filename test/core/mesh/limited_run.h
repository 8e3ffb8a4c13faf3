/**
 * @file limited_run.h
 * @brief Runs a test body in a forked child under an address-space and a time limit, so that a
 * crash, a runaway allocation or a hang fails the test instead of the test process or machine.
 */
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <functional>
#include <string>

namespace physics_mapper
{
namespace test
{
/** @brief How a limited run ended: `text` is what the child reported, `how` how it ended. */
struct LimitedRun
{
  bool finished = false;  ///< the child exited by itself with status 0
  std::string text;       ///< the child's report: the exception's field and text
  std::string how;        ///< "exit 0", "signal 11 (SIGSEGV: a crash)", ...
  double seconds = 0.0;
};

/**
 * @brief Runs `body` in a child limited to `memory_mb` of address space and `seconds` of wall
 * time (SIGALRM). `body` returns the text to report (a caught error's field and message).
 */
inline LimitedRun runLimited(const std::function<std::string()>& body, long memory_mb = 1024, unsigned seconds = 20)
{
  int pipe_ends[2];
  LimitedRun run;
  if (pipe(pipe_ends) != 0)
  {
    run.how = "no pipe";
    return run;
  }
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0)
  {
    close(pipe_ends[0]);
    const rlimit limit = {static_cast<rlim_t>(memory_mb) << 20, static_cast<rlim_t>(memory_mb) << 20};
    setrlimit(RLIMIT_AS, &limit);
    alarm(seconds);
    std::string text;
    try
    {
      text = body();
    }
    catch (const std::exception& error)
    {
      text = std::string("unexpected exception: ") + error.what();
    }
    const ssize_t written = write(pipe_ends[1], text.data(), text.size());
    _exit(written == static_cast<ssize_t>(text.size()) ? 0 : 1);
  }
  close(pipe_ends[1]);
  char buffer[4096];
  for (ssize_t n; (n = read(pipe_ends[0], buffer, sizeof(buffer))) > 0;)
    run.text.append(buffer, static_cast<std::size_t>(n));
  close(pipe_ends[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status))
    run.how = "exit " + std::to_string(WEXITSTATUS(status));
  else if (WIFSIGNALED(status))
    run.how = "signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  run.finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return run;
}

}  // namespace test
}  // namespace physics_mapper
