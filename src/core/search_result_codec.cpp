#include "physics_mapper/core/search_result_codec.h"

#include <cstdint>
#include <cstring>

namespace physics_mapper
{
namespace core
{
namespace
{
class Writer
{
public:
  template <class T>
  void raw(const T& v)
  {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void size(std::size_t n)
  {
    raw(static_cast<std::uint64_t>(n));
  }
  void text(const std::string& s)
  {
    size(s.size());
    out.append(s);
  }
  void ints(const std::vector<int>& v)
  {
    size(v.size());
    for (int x : v)
      raw(static_cast<std::int32_t>(x));
  }
  void doubles(const std::vector<double>& v)
  {
    size(v.size());
    for (double x : v)
      raw(x);
  }
  void pose(const Pose& p)
  {
    raw(p.position.x());
    raw(p.position.y());
    raw(p.position.z());
    raw(p.orientation.w());
    raw(p.orientation.x());
    raw(p.orientation.y());
    raw(p.orientation.z());
  }
  void poses(const std::vector<Pose>& v)
  {
    size(v.size());
    for (const Pose& p : v)
      pose(p);
  }
  std::string out;
};

class Reader
{
public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  bool raw(T* v)
  {
    if (at_ + sizeof(T) > in_.size())
      return false;
    std::memcpy(v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool size(std::size_t* n)
  {
    std::uint64_t v;
    if (!raw(&v) || v > in_.size())
      return false;
    *n = static_cast<std::size_t>(v);
    return true;
  }
  bool flag(bool* b)
  {
    char c;
    if (!raw(&c))
      return false;
    *b = c != 0;
    return true;
  }
  bool text(std::string* s)
  {
    std::size_t n;
    if (!size(&n) || at_ + n > in_.size())
      return false;
    s->assign(in_, at_, n);
    at_ += n;
    return true;
  }
  bool ints(std::vector<int>* v)
  {
    std::size_t n;
    if (!size(&n))
      return false;
    v->resize(n);
    for (int& x : *v)
    {
      std::int32_t y;
      if (!raw(&y))
        return false;
      x = y;
    }
    return true;
  }
  bool doubles(std::vector<double>* v)
  {
    std::size_t n;
    if (!size(&n))
      return false;
    v->resize(n);
    for (double& x : *v)
      if (!raw(&x))
        return false;
    return true;
  }
  bool pose(Pose* p)
  {
    double v[7];
    for (double& x : v)
      if (!raw(&x))
        return false;
    p->position = Eigen::Vector3d(v[0], v[1], v[2]);
    p->orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
    return true;
  }
  bool poses(std::vector<Pose>* v)
  {
    std::size_t n;
    if (!size(&n))
      return false;
    v->resize(n);
    for (Pose& p : *v)
      if (!pose(&p))
        return false;
    return true;
  }
  bool done() const
  {
    return at_ == in_.size();
  }

private:
  const std::string& in_;
  std::size_t at_ = 0;
};

constexpr std::uint32_t kMagic = 0x504d5352;  // "PMSR"
}  // namespace

std::string SearchResultCodec::encode(const SearchResult& r)
{
  Writer w;
  w.raw(kMagic);
  w.raw(static_cast<char>(r.valid));
  w.raw(static_cast<char>(r.fallback));
  w.ints(r.selected);
  w.ints(r.selected_ranks);
  w.raw(r.probability);
  w.raw(r.jitter);
  w.doubles(r.object_jitter);
  w.poses(r.poses);
  w.poses(r.settled_poses);
  w.size(r.trace.size());
  for (const TraceEntry& e : r.trace)
  {
    w.ints(e.ranks);
    w.raw(e.probability);
    w.raw(e.log_probability);
    w.raw(static_cast<std::int32_t>(e.outcome));
    w.raw(e.jitter);
    w.raw(static_cast<char>(e.expanded));
    w.raw(static_cast<char>(e.simulated));
    w.text(e.detail);
    w.raw(static_cast<std::int32_t>(e.cluster));
  }
  for (std::size_t v : {r.configurations_tested, r.configurations_simulated, r.rejected_collision, r.rejected_unstable,
                        r.collision_tests, r.cache_hits, r.component_simulations, r.stability_cache_hits, r.clusters,
                        r.peak_memory_bytes, r.free_fall_verdicts, r.rejected_bounded, r.simulated_steps})
    w.raw(static_cast<std::uint64_t>(v));
  w.raw(r.elapsed_sec);
  w.raw(static_cast<char>(r.timed_out));
  w.raw(static_cast<char>(r.node_limit_reached));
  w.raw(r.unexplored_probability);
  w.raw(static_cast<char>(r.memory_limit_reached));
  w.raw(static_cast<char>(r.cancelled));
  w.text(r.unchecked);
  return w.out;
}

bool SearchResultCodec::decode(const std::string& bytes, SearchResult* out)
{
  Reader in(bytes);
  SearchResult r;
  std::uint32_t magic = 0;
  if (!in.raw(&magic) || magic != kMagic)
    return false;
  bool ok = in.flag(&r.valid) && in.flag(&r.fallback) && in.ints(&r.selected) && in.ints(&r.selected_ranks) &&
            in.raw(&r.probability) && in.raw(&r.jitter) && in.doubles(&r.object_jitter) && in.poses(&r.poses) &&
            in.poses(&r.settled_poses);
  std::size_t entries = 0;
  ok = ok && in.size(&entries);
  for (std::size_t k = 0; ok && k < entries; ++k)
  {
    TraceEntry e;
    std::int32_t outcome = 0, cluster = 0;
    ok = in.ints(&e.ranks) && in.raw(&e.probability) && in.raw(&e.log_probability) && in.raw(&outcome) &&
         in.raw(&e.jitter) && in.flag(&e.expanded) && in.flag(&e.simulated) && in.text(&e.detail) && in.raw(&cluster);
    e.outcome = static_cast<Outcome>(outcome);
    e.cluster = cluster;
    r.trace.push_back(std::move(e));
  }
  for (std::size_t* v :
       {&r.configurations_tested, &r.configurations_simulated, &r.rejected_collision, &r.rejected_unstable,
        &r.collision_tests, &r.cache_hits, &r.component_simulations, &r.stability_cache_hits, &r.clusters,
        &r.peak_memory_bytes, &r.free_fall_verdicts, &r.rejected_bounded, &r.simulated_steps})
  {
    std::uint64_t count = 0;
    ok = ok && in.raw(&count);
    *v = static_cast<std::size_t>(count);
  }
  ok = ok && in.raw(&r.elapsed_sec) && in.flag(&r.timed_out) && in.flag(&r.node_limit_reached) &&
       in.raw(&r.unexplored_probability) && in.flag(&r.memory_limit_reached) && in.flag(&r.cancelled) &&
       in.text(&r.unchecked) && in.done();
  if (ok)
    *out = std::move(r);
  return ok;
}

}  // namespace core
}  // namespace physics_mapper
