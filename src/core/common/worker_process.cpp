#include "physics_mapper/core/common/internal/worker_process.h"

#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

namespace physics_mapper
{
namespace core
{
WorkerProcess::~WorkerProcess()
{
  stop();
}

WorkerProcess::WorkerProcess(WorkerProcess&& other) noexcept : pid_(other.pid_), from_(other.from_), to_(other.to_)
{
  other.pid_ = -1;
  other.from_ = -1;
  other.to_ = -1;
}

WorkerProcess& WorkerProcess::operator=(WorkerProcess&& other) noexcept
{
  if (this != &other)
  {
    stop();
    std::swap(pid_, other.pid_);
    std::swap(from_, other.from_);
    std::swap(to_, other.to_);
  }
  return *this;
}

bool WorkerProcess::start(const Body& body, bool with_input, const std::vector<int>& close_in_child)
{
  stop();
  int out_fds[2];
  int in_fds[2] = {-1, -1};
  if (pipe(out_fds) != 0)
    return false;
  if (with_input && pipe(in_fds) != 0)
  {
    close(out_fds[0]);
    close(out_fds[1]);
    return false;
  }
  const pid_t pid = fork();
  if (pid == 0)
  {
    close(out_fds[0]);
    if (in_fds[1] >= 0)
      close(in_fds[1]);
    for (int fd : close_in_child)
      close(fd);
    int status = 1;
    try
    {
      status = body(in_fds[0], out_fds[1]);
    }
    catch (...)
    {
      status = 1;
    }
    close(out_fds[1]);
    _exit(status);
  }
  close(out_fds[1]);
  if (in_fds[0] >= 0)
    close(in_fds[0]);
  if (pid < 0)
  {
    close(out_fds[0]);
    if (in_fds[1] >= 0)
      close(in_fds[1]);
    return false;
  }
  pid_ = pid;
  from_ = out_fds[0];
  to_ = in_fds[1];
  return true;
}

bool WorkerProcess::readSome(std::string* buffer)
{
  if (from_ < 0)
    return false;
  char chunk[65536];
  for (;;)
  {
    const ssize_t n = read(from_, chunk, sizeof(chunk));
    if (n > 0)
    {
      buffer->append(chunk, static_cast<std::size_t>(n));
      return true;
    }
    if (n < 0 && errno == EINTR)
      continue;
    close(from_);
    from_ = -1;
    return false;
  }
}

void WorkerProcess::closePipes()
{
  if (from_ >= 0)
    close(from_);
  if (to_ >= 0)
    close(to_);
  from_ = -1;
  to_ = -1;
}

void WorkerProcess::reap()
{
  if (pid_ <= 0)
    return;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR)
  {
  }
  pid_ = -1;
}

void WorkerProcess::stop()
{
  if (pid_ > 0)
    kill(pid_, SIGKILL);
  closePipes();
  reap();
}

void WorkerProcess::join()
{
  closePipes();
  reap();
}

bool WorkerProcess::writeAll(int fd, const char* data, std::size_t size)
{
  // A pipe whose reader has died raises SIGPIPE, which would end this whole process: it is
  // blocked for this thread while writing, and one raised by the write is taken back.
  sigset_t pipe_signal, old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  bool ok = true;
  bool broken = false;
  while (size > 0)
  {
    const ssize_t n = write(fd, data, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
    {
      broken = n < 0 && errno == EPIPE;
      ok = false;
      break;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  if (broken && !sigismember(&old_mask, SIGPIPE))
  {
    const timespec none = {0, 0};
    while (sigtimedwait(&pipe_signal, nullptr, &none) < 0 && errno == EINTR)
    {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  return ok;
}

bool WorkerProcess::readAll(int fd, char* data, std::size_t size)
{
  while (size > 0)
  {
    const ssize_t n = read(fd, data, size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace core
}  // namespace physics_mapper
