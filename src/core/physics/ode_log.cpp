#include "physics_mapper/core/physics/ode_log.h"

#include <ode/ode.h>

#include <cstdio>
#include <mutex>

namespace physics_mapper
{
namespace core
{
namespace
{
std::mutex& sinkMutex()
{
  static std::mutex mutex;
  return mutex;
}

OdeLog::Sink& sink()
{
  static OdeLog::Sink s;
  return s;
}
}  // namespace

void OdeLog::setSink(Sink s)
{
  std::lock_guard<std::mutex> lock(sinkMutex());
  sink() = std::move(s);
}

void OdeLog::install()
{
  dSetMessageHandler(&OdeLog::handle);
}

void OdeLog::handle(int code, const char* format, va_list arguments)
{
  char text[1024];
  std::vsnprintf(text, sizeof(text), format, arguments);
  std::lock_guard<std::mutex> lock(sinkMutex());
  if (sink())
    sink()(code, text);
  else
    std::fprintf(stderr, "physics_mapper: ODE message %d: %s\n", code, text);
}

}  // namespace core
}  // namespace physics_mapper
