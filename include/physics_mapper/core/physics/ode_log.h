/**
 * @file ode_log.h
 * @brief Where ODE's messages (for example "LCP internal error") go.
 */
#pragma once

#include <cstdarg>
#include <functional>
#include <string>

namespace physics_mapper
{
namespace core
{
/**
 * @brief Routes ODE's message handler to a callable, so that a ROS node can log ODE's warnings
 * with its own logger while the core stays free of ROS. Without a sink they go to stderr with
 * a "physics_mapper: ODE" prefix. ODE's error and debug handlers are left alone: they must not
 * return (docs/ode.md), and every value is checked before it reaches ODE so they do not fire.
 */
class OdeLog
{
 public:
  using Sink = std::function<void(int code, const std::string& message)>;

  /** @brief Installs `sink` (an empty one restores stderr). Call before searches start. */
  static void setSink(Sink sink);

  /** @brief Installs the handler in ODE; called by OdeWorld on first use. */
  static void install();

 private:
  static void handle(int code, const char* format, va_list arguments);
};

}  // namespace core
}  // namespace physics_mapper
