#include "physics_mapper/ros/drop_counter.h"

namespace physics_mapper
{
constexpr std::uint32_t DropCounter::kMaxGap;
constexpr std::size_t DropCounter::kMaxSources;

std::uint64_t DropCounter::onMessage(const std::string& source, std::uint32_t seq)
{
  std::uint64_t lost = 0;
  const auto found = last_seq_.find(source);
  if (found != last_seq_.end())
  {
    if (seq > found->second && seq - found->second <= kMaxGap)
    {
      lost = seq - found->second - 1;
    }
    found->second = seq;
  }
  else
  {
    if (last_seq_.size() >= kMaxSources)
    {
      last_seq_.clear();
    }
    last_seq_.emplace(source, seq);
  }
  dropped_ += lost;
  return lost;
}

}  // namespace physics_mapper
