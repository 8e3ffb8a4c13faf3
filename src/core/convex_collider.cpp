#include "convex_collider.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

namespace physics_mapper
{
namespace core
{
namespace
{
/** An edge pair is used only if it separates clearly better than the best face (m). */
constexpr double kEdgeAbsoluteTolerance = 1e-5;
constexpr double kEdgeRelativeTolerance = 0.02;
/** The reference face is B's only if clearly better than A's, so that symmetric stacks stay
 *  symmetric (m). */
constexpr double kFaceTolerance = 1e-6;
constexpr int kMaxManifold = 8;

HullLookup g_lookup = nullptr;

/** A hull at a world pose. */
struct Placed
{
  const ConvexHull* hull = nullptr;
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3d> n;
  std::vector<double> d;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();

  /** Places `h` at `pose`, reusing the buffers (no allocation once warm). */
  void set(const ConvexHull& h, const Eigen::Isometry3d& pose)
  {
    hull = &h;
    const Eigen::Matrix3d r = pose.linear();
    const Eigen::Vector3d t = pose.translation();
    v.resize(h.vertices.size());
    for (std::size_t k = 0; k < h.vertices.size(); ++k)
      v[k] = r * h.vertices[k] + t;
    n.resize(h.normals.size());
    d.resize(h.normals.size());
    for (std::size_t f = 0; f < h.normals.size(); ++f)
    {
      n[f] = r * h.normals[f];
      d[f] = h.offsets[f] + n[f].dot(t);
    }
    centre = r * h.centroid + t;
  }

  /** Smallest n . v over the vertices. */
  double lowest(const Eigen::Vector3d& direction) const
  {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : v)
      best = std::min(best, direction.dot(p));
    return best;
  }
};

struct FaceQuery
{
  int face = -1;
  double separation = -std::numeric_limits<double>::infinity();
};

/** Largest separation of B from A's face planes. */
FaceQuery queryFaces(const Placed& a, const Placed& b)
{
  FaceQuery best;
  for (std::size_t f = 0; f < a.n.size(); ++f)
  {
    const double s = b.lowest(a.n[f]) - a.d[f];
    if (s > best.separation)
    {
      best.separation = s;
      best.face = static_cast<int>(f);
      if (s > 0.0)
        break;
    }
  }
  return best;
}

struct EdgeQuery
{
  int edge_a = -1;
  int edge_b = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< from A towards B
  double separation = -std::numeric_limits<double>::infinity();
};

/* An edge pair of A and B makes a face of the Minkowski difference A - B when the arcs of
 * their Gauss maps, (a, b) for A's adjacent face normals and (c, d) for B's negated ones,
 * cross: c.(b x a) and d.(b x a) of opposite signs, a.(d x c) and b.(d x c) too, and
 * c.(b x a), b.(d x c) of the same sign (both arcs on one hemisphere). */
EdgeQuery queryEdges(const Placed& a, const Placed& b)
{
  // Gauss-map arcs of B's edges, negated (the Minkowski difference A - B), computed once.
  struct Arc
  {
    Eigen::Vector3d c;
    Eigen::Vector3d d;
    Eigen::Vector3d dxc;
  };
  thread_local std::vector<Arc> arcs;
  const std::vector<ConvexHull::Edge>& ea = a.hull->edges;
  const std::vector<ConvexHull::Edge>& eb = b.hull->edges;
  arcs.resize(eb.size());
  for (std::size_t j = 0; j < eb.size(); ++j)
  {
    arcs[j].c = -b.n[eb[j].left];
    arcs[j].d = -b.n[eb[j].right];
    arcs[j].dxc = arcs[j].d.cross(arcs[j].c);
  }
  EdgeQuery best;
  for (std::size_t i = 0; i < ea.size(); ++i)
  {
    const Eigen::Vector3d& pa = a.v[ea[i].a];
    const Eigen::Vector3d da = a.v[ea[i].b] - pa;
    const Eigen::Vector3d& u1 = a.n[ea[i].left];
    const Eigen::Vector3d& u2 = a.n[ea[i].right];
    const Eigen::Vector3d bxa = u2.cross(u1);
    for (std::size_t j = 0; j < eb.size(); ++j)
    {
      // minkowskiFace(u1, u2, c, d) with the cross products hoisted out of the loop.
      const Arc& arc = arcs[j];
      const double cba = arc.c.dot(bxa);
      const double dba = arc.d.dot(bxa);
      if (!(cba * dba < 0.0))
        continue;
      const double adc = u1.dot(arc.dxc);
      const double bdc = u2.dot(arc.dxc);
      if (!(adc * bdc < 0.0 && cba * bdc > 0.0))
        continue;
      const Eigen::Vector3d& pb = b.v[eb[j].a];
      const Eigen::Vector3d db = b.v[eb[j].b] - pb;
      Eigen::Vector3d axis = da.cross(db);
      const double length = axis.norm();
      if (length < 1e-9 * da.norm() * db.norm())
        continue;  // parallel edges: a face axis covers them
      axis /= length;
      if (axis.dot(pa - a.centre) < 0.0)
        axis = -axis;
      const double s = axis.dot(pb - pa);
      if (s > best.separation)
      {
        best.separation = s;
        best.edge_a = static_cast<int>(i);
        best.edge_b = static_cast<int>(j);
        best.axis = axis;
        if (s > 0.0)
          return best;
      }
    }
  }
  return best;
}

/** Closest points of segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9). */
void closestOnSegments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                       const Eigen::Vector3d& q2, Eigen::Vector3d* c1, Eigen::Vector3d* c2)
{
  const Eigen::Vector3d d1 = q1 - p1;
  const Eigen::Vector3d d2 = q2 - p2;
  const Eigen::Vector3d r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  const double c = d1.dot(r);
  const double b = d1.dot(d2);
  const double denom = a * e - b * b;
  s = denom > 1e-18 ? std::min(1.0, std::max(0.0, (b * f - c * e) / denom)) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0)
  {
    t = 0.0;
    s = std::min(1.0, std::max(0.0, -c / a));
  }
  else if (t > 1.0)
  {
    t = 1.0;
    s = std::min(1.0, std::max(0.0, (b - c) / a));
  }
  *c1 = p1 + s * d1;
  *c2 = p2 + t * d2;
}

/** Keeps at most `count` points: the deepest, then each time the one farthest from those kept. */
std::vector<HullContact> reduce(std::vector<HullContact> points, int count)
{
  if (static_cast<int>(points.size()) <= count)
    return points;
  std::vector<HullContact> kept;
  std::vector<double> distance(points.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t k = 1; k < points.size(); ++k)
    if (points[k].depth > points[next].depth)
      next = k;
  while (static_cast<int>(kept.size()) < count)
  {
    kept.push_back(points[next]);
    double farthest = -1.0;
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      distance[k] = std::min(distance[k], (points[k].position - points[next].position).squaredNorm());
      if (distance[k] > farthest)
      {
        farthest = distance[k];
        next = k;
      }
    }
    if (farthest <= 0.0)
      break;
  }
  return kept;
}

/**
 * Clips the incident face of `inc` against the reference face `face` of `ref`. Normals of the
 * result point out of `ref` (the caller flips them for ODE's convention).
 */
std::vector<HullContact> clipFaces(const Placed& ref, int face, const Placed& inc, double separation)
{
  const Eigen::Vector3d& n = ref.n[face];
  int incident = 0;
  double most = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < inc.n.size(); ++f)
  {
    const double c = inc.n[f].dot(n);
    if (c < most)
    {
      most = c;
      incident = static_cast<int>(f);
    }
  }
  std::vector<Eigen::Vector3d> polygon;
  for (int v : inc.hull->faces[incident])
    polygon.push_back(inc.v[v]);
  std::vector<Eigen::Vector3d> clipped;
  const std::vector<int>& rf = ref.hull->faces[face];
  for (std::size_t k = 0; k < rf.size() && !polygon.empty(); ++k)
  {
    const Eigen::Vector3d& p0 = ref.v[rf[k]];
    const Eigen::Vector3d& p1 = ref.v[rf[(k + 1) % rf.size()]];
    Eigen::Vector3d side = (p1 - p0).cross(n);
    const double length = side.norm();
    if (length <= 0.0)
      continue;
    side /= length;
    const double limit = side.dot(p0);
    clipped.clear();
    for (std::size_t i = 0; i < polygon.size(); ++i)
    {
      const Eigen::Vector3d& s = polygon[i];
      const Eigen::Vector3d& e = polygon[(i + 1) % polygon.size()];
      const double ds = side.dot(s) - limit;
      const double de = side.dot(e) - limit;
      if (ds <= 0.0)
        clipped.push_back(s);
      if ((ds < 0.0 && de > 0.0) || (ds > 0.0 && de < 0.0))
        clipped.push_back(s + (e - s) * (ds / (ds - de)));
    }
    polygon.swap(clipped);
  }
  std::vector<HullContact> contacts;
  for (const Eigen::Vector3d& p : polygon)
  {
    const double depth = ref.d[face] - n.dot(p);
    if (depth < 0.0)
      continue;
    HullContact c;
    c.depth = depth;
    c.normal = n;
    c.position = p + 0.5 * depth * n;
    contacts.push_back(c);
  }
  if (contacts.empty())
  {
    // Rounding clipped everything away: one contact at the deepest vertex of `inc`.
    int deepest = 0;
    for (std::size_t v = 1; v < inc.v.size(); ++v)
      if (n.dot(inc.v[v]) < n.dot(inc.v[deepest]))
        deepest = static_cast<int>(v);
    HullContact c;
    c.depth = std::max(0.0, -separation);
    c.normal = n;
    c.position = inc.v[deepest] + 0.5 * c.depth * n;
    contacts.push_back(c);
  }
  return contacts;
}

const ConvexHull& boxHull(dGeomID box)
{
  dVector3 size;
  dGeomBoxGetLengths(box, size);
  thread_local std::map<std::tuple<double, double, double>, ConvexHull> cache;
  const auto key = std::make_tuple(size[0], size[1], size[2]);
  auto found = cache.find(key);
  if (found == cache.end())
    found = cache.emplace(key, ConvexHull::box(Eigen::Vector3d(size[0], size[1], size[2]))).first;
  return found->second;
}

const ConvexHull& roundHull(dGeomID geom, bool capsule)
{
  dReal radius = 0;
  dReal length = 0;
  if (capsule)
    dGeomCapsuleGetParams(geom, &radius, &length);
  else
    dGeomCylinderGetParams(geom, &radius, &length);
  thread_local std::map<std::tuple<bool, double, double>, ConvexHull> cache;
  const auto key = std::make_tuple(capsule, static_cast<double>(radius), static_cast<double>(length));
  auto found = cache.find(key);
  if (found == cache.end())
    found = cache
                .emplace(key, capsule ? ConvexHull::capsule(radius, length, kRoundSegments, kCapsuleRings)
                                      : ConvexHull::cylinder(radius, length, kRoundSegments))
                .first;
  return found->second;
}

Eigen::Isometry3d geomPose(dGeomID g)
{
  const dReal* p = dGeomGetPosition(g);
  const dReal* r = dGeomGetRotation(g);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      pose.linear()(i, j) = r[4 * i + j];
  pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return pose;
}

int write(const std::vector<HullContact>& contacts, dGeomID o1, dGeomID o2, int flags, dContactGeom* out, int skip)
{
  const int capacity = std::max(1, flags & 0xffff);
  int n = 0;
  for (const HullContact& c : contacts)
  {
    if (n >= capacity)
      break;
    dContactGeom* g = reinterpret_cast<dContactGeom*>(reinterpret_cast<char*>(out) + n * skip);
    for (int k = 0; k < 3; ++k)
    {
      g->pos[k] = c.position[k];
      g->normal[k] = c.normal[k];
    }
    g->pos[3] = g->normal[3] = 0;
    g->depth = c.depth;
    g->g1 = o1;
    g->g2 = o2;
    g->side1 = g->side2 = -1;
    ++n;
  }
  return n;
}

/** o1 is convex; o2 any supported class. */
int collideConvex(dGeomID o1, dGeomID o2, int flags, dContactGeom* contact, int skip)
{
  const ConvexHull* a = g_lookup ? g_lookup(o1) : nullptr;
  if (a == nullptr)
    return 0;
  const int capacity = std::min(kMaxManifold, std::max(1, flags & 0xffff));
  const int other = dGeomGetClass(o2);
  if (other == dSphereClass)
  {
    const Eigen::Isometry3d pose_b = geomPose(o2);
    return write(collideHullSphere(*a, geomPose(o1), pose_b.translation(), dGeomSphereGetRadius(o2)), o1, o2, flags,
                 contact, skip);
  }
  const ConvexHull* b = nullptr;
  if (other == dConvexClass)
    b = g_lookup ? g_lookup(o2) : nullptr;
  else if (other == dBoxClass)
    b = &boxHull(o2);
  else if (other == dCapsuleClass || other == dCylinderClass)
    b = &roundHull(o2, other == dCapsuleClass);
  if (b == nullptr)
    return 0;
  return write(collideHulls(*a, geomPose(o1), *b, geomPose(o2), capacity), o1, o2, flags, contact, skip);
}
}  // namespace

std::vector<HullContact> collideHulls(const ConvexHull& a, const Eigen::Isometry3d& pose_a, const ConvexHull& b,
                                      const Eigen::Isometry3d& pose_b, int max_contacts)
{
  thread_local Placed pa;
  thread_local Placed pb;
  pa.set(a, pose_a);
  pb.set(b, pose_b);
  const FaceQuery face_a = queryFaces(pa, pb);
  if (face_a.separation > 0.0)
    return {};
  const FaceQuery face_b = queryFaces(pb, pa);
  if (face_b.separation > 0.0)
    return {};
  const EdgeQuery edge = queryEdges(pa, pb);
  if (edge.separation > 0.0)
    return {};
  const double face_best = std::max(face_a.separation, face_b.separation);
  std::vector<HullContact> contacts;
  if (edge.edge_a >= 0 &&
      edge.separation > face_best + kEdgeAbsoluteTolerance + kEdgeRelativeTolerance * std::abs(face_best))
  {
    const ConvexHull::Edge& ea = a.edges[edge.edge_a];
    const ConvexHull::Edge& eb = b.edges[edge.edge_b];
    Eigen::Vector3d ca;
    Eigen::Vector3d cb;
    closestOnSegments(pa.v[ea.a], pa.v[ea.b], pb.v[eb.a], pb.v[eb.b], &ca, &cb);
    HullContact c;
    c.depth = -edge.separation;
    c.normal = -edge.axis;  // towards A
    c.position = 0.5 * (ca + cb);
    contacts.push_back(c);
    return contacts;
  }
  if (face_b.separation > face_a.separation + kFaceTolerance)
  {
    contacts = clipFaces(pb, face_b.face, pa, face_b.separation);  // normals out of B: towards A
  }
  else
  {
    contacts = clipFaces(pa, face_a.face, pb, face_a.separation);
    for (HullContact& c : contacts)
      c.normal = -c.normal;
  }
  return reduce(contacts, std::max(1, max_contacts));
}

std::vector<HullContact> collideHullSphere(const ConvexHull& a, const Eigen::Isometry3d& pose_a,
                                           const Eigen::Vector3d& centre, double radius)
{
  // In the hull's frame.
  const Eigen::Vector3d s = pose_a.inverse() * centre;
  double highest = -std::numeric_limits<double>::infinity();
  int face = 0;
  for (std::size_t f = 0; f < a.normals.size(); ++f)
  {
    const double h = a.normals[f].dot(s) - a.offsets[f];
    if (h > highest)
    {
      highest = h;
      face = static_cast<int>(f);
    }
  }
  if (highest > radius)
    return {};
  HullContact c;
  Eigen::Vector3d outward = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d closest = s;
  double distance = 0.0;
  if (highest <= 0.0)
  {
    outward = a.normals[face];
    distance = highest;  // <= 0: the centre is inside
    closest = s - highest * outward;
  }
  else
  {
    // Closest point of the surface: on one of the faces the centre is above.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < a.normals.size(); ++f)
    {
      const Eigen::Vector3d& n = a.normals[f];
      const double h = n.dot(s) - a.offsets[f];
      if (h <= 0.0)
        continue;
      const std::vector<int>& poly = a.faces[f];
      Eigen::Vector3d q = s - h * n;
      bool inside = true;
      for (std::size_t k = 0; k < poly.size() && inside; ++k)
      {
        const Eigen::Vector3d& p0 = a.vertices[poly[k]];
        const Eigen::Vector3d& p1 = a.vertices[poly[(k + 1) % poly.size()]];
        inside = (p1 - p0).cross(n).dot(q - p0) <= 0.0;
      }
      if (!inside)
      {
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < poly.size(); ++k)
        {
          const Eigen::Vector3d& p0 = a.vertices[poly[k]];
          const Eigen::Vector3d e = a.vertices[poly[(k + 1) % poly.size()]] - p0;
          const double t = std::min(1.0, std::max(0.0, e.dot(s - p0) / std::max(e.squaredNorm(), 1e-300)));
          const Eigen::Vector3d candidate = p0 + t * e;
          const double dd = (candidate - s).squaredNorm();
          if (dd < nearest)
          {
            nearest = dd;
            q = candidate;
          }
        }
      }
      const double dq = (q - s).norm();
      if (dq < best)
      {
        best = dq;
        closest = q;
      }
    }
    distance = best;
    if (distance > radius)
      return {};
    outward = distance > 1e-12 ? Eigen::Vector3d((s - closest) / distance) : a.normals[face];
  }
  c.depth = radius - distance;
  c.normal = -(pose_a.linear() * outward);  // towards the hull
  c.position = pose_a * closest;
  return {c};
}

void registerConvexColliders(HullLookup lookup)
{
  static std::once_flag once;
  std::call_once(once, [lookup] {
    g_lookup = lookup;
    for (int other : {static_cast<int>(dConvexClass), static_cast<int>(dBoxClass), static_cast<int>(dSphereClass),
                      static_cast<int>(dCapsuleClass), static_cast<int>(dCylinderClass)})
      dSetColliderOverride(dConvexClass, other, &collideConvex);
  });
}

}  // namespace core
}  // namespace physics_mapper
