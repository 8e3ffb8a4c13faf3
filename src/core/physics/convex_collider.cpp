#include "physics_mapper/core/physics/internal/convex_collider.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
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

/** Vertex k of a hull at a pose: the one expression used everywhere (bit-identical results). */
inline Eigen::Vector3d placePoint(const Eigen::Matrix3d& r, const Eigen::Vector3d& t, const Eigen::Vector3d& p)
{
  return r * p + t;
}

inline Eigen::Vector3d placeNormal(const Eigen::Matrix3d& r, const Eigen::Vector3d& n)
{
  return r * n;
}

inline double placeOffset(double offset, const Eigen::Vector3d& n, const Eigen::Vector3d& t)
{
  return offset + n.dot(t);
}

/** A hull at a world pose. */
struct Placed
{
  const ConvexHull* hull = nullptr;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3d> n;
  std::vector<double> d;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  static constexpr int kProbes = 7;
  Eigen::Vector3d probes[kProbes];
  int probe_count = 1;

  /** Places `h` at `pose`, reusing the buffers (no allocation once warm). */
  void set(const ConvexHull& h, const Eigen::Isometry3d& pose)
  {
    hull = &h;
    r = pose.linear();
    t = pose.translation();
    v.resize(h.vertices.size());
    for (std::size_t k = 0; k < h.vertices.size(); ++k)
      v[k] = placePoint(r, t, h.vertices[k]);
    n.resize(h.normals.size());
    d.resize(h.normals.size());
    for (std::size_t f = 0; f < h.normals.size(); ++f)
    {
      n[f] = placeNormal(r, h.normals[f]);
      d[f] = placeOffset(h.offsets[f], n[f], t);
    }
    centre = placePoint(r, t, h.centroid);
    // Probes: points of the hull (its centre and its extreme vertices along the world axes),
    // from which upper bounds on separations are read (queryFaces, queryEdges).
    probes[0] = centre;
    int lo[3] = {0, 0, 0};
    int hi[3] = {0, 0, 0};
    for (std::size_t k = 1; k < v.size(); ++k)
      for (int c = 0; c < 3; ++c)
      {
        if (v[k][c] < v[lo[c]][c])
          lo[c] = static_cast<int>(k);
        if (v[k][c] > v[hi[c]][c])
          hi[c] = static_cast<int>(k);
      }
    for (int c = 0; c < 3 && !v.empty(); ++c)
    {
      probes[1 + 2 * c] = v[lo[c]];
      probes[2 + 2 * c] = v[hi[c]];
    }
    probe_count = v.empty() ? 1 : kProbes;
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

/** Upper bounds are compared with this slack (m), far above the rounding of the dot products
 *  (1e-16 m at these scales), so that a pruned feature is certainly beaten. */
constexpr double kBoundMargin = 1e-9;

/**
 * Largest separation of B from A's face planes (the first face reaching it); the first positive
 * one ends the search. With `prune`, faces that cannot reach the maximum are skipped: B's
 * probes (centre, extreme vertices) are points of B, so the separation from face f is at most
 * min over the probes q of n_f . q - d_f. The face
 * of largest bound is measured first; a face whose bound is below that measure (less the margin)
 * can neither be the (first) maximum nor positive, so the face returned is the full loop's.
 */
FaceQuery queryFaces(const Placed& a, const Placed& b, bool prune)
{
  FaceQuery best;
  if (a.n.empty())
    return best;
  // Without pruning every face is measured (floor below every bound).
  thread_local std::vector<double> bound;
  double floor = -std::numeric_limits<double>::infinity();
  if (prune)
  {
    bound.resize(a.n.size());
    std::size_t top = 0;
    for (std::size_t f = 0; f < a.n.size(); ++f)
    {
      double lowest = a.n[f].dot(b.probes[0]);
      for (int k = 1; k < b.probe_count; ++k)
        lowest = std::min(lowest, a.n[f].dot(b.probes[k]));
      bound[f] = lowest - a.d[f];
      if (bound[f] > bound[top])
        top = f;
    }
    floor = b.lowest(a.n[top]) - a.d[top] - kBoundMargin;
  }
  for (std::size_t f = 0; f < a.n.size(); ++f)
  {
    if (prune && bound[f] < floor)
      continue;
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

/** The Gauss-map arc of an edge of B, negated (the Minkowski difference A - B). */
struct Arc
{
  Eigen::Vector3d c;
  Eigen::Vector3d d;
  Eigen::Vector3d dxc;
};

inline Arc negatedArc(const Placed& b, const ConvexHull::Edge& e)
{
  Arc arc;
  arc.c = -b.n[e.left];
  arc.d = -b.n[e.right];
  arc.dxc = arc.d.cross(arc.c);
  return arc;
}

/** What the edge loop knows of edge i of A. */
struct EdgeOfA
{
  Eigen::Vector3d pa;
  Eigen::Vector3d da;
  Eigen::Vector3d u1;
  Eigen::Vector3d u2;
  Eigen::Vector3d bxa;
};

inline EdgeOfA edgeOfA(const Placed& a, const ConvexHull::Edge& e)
{
  EdgeOfA x;
  x.pa = a.v[e.a];
  x.da = a.v[e.b] - x.pa;
  x.u1 = a.n[e.left];
  x.u2 = a.n[e.right];
  x.bxa = x.u2.cross(x.u1);
  return x;
}

/**
 * Edge i of A against edge j of B: whether they make a face of the Minkowski difference A - B
 * (their Gauss-map arcs (u1, u2) and (c, d) cross: c.(b x a) and d.(b x a) of opposite signs,
 * a.(d x c) and b.(d x c) too, and c.(b x a), b.(d x c) of the same sign, i.e. both arcs on one
 * hemisphere), and if so the separation along their common normal, kept in `best` when larger.
 * Returns true when that separation is positive (the shapes are apart).
 */
inline bool edgeSeparation(const EdgeOfA& x, const Arc& arc, const Eigen::Vector3d& pb, const Eigen::Vector3d& db,
                           const Eigen::Vector3d& centre_a, Eigen::Vector3d* axis_out, double* separation)
{
  const double cba = arc.c.dot(x.bxa);
  const double dba = arc.d.dot(x.bxa);
  if (!(cba * dba < 0.0))
    return false;
  const double adc = x.u1.dot(arc.dxc);
  const double bdc = x.u2.dot(arc.dxc);
  if (!(adc * bdc < 0.0 && cba * bdc > 0.0))
    return false;
  Eigen::Vector3d axis = x.da.cross(db);
  const double length = axis.norm();
  if (length < 1e-9 * x.da.norm() * db.norm())
    return false;  // parallel edges: a face axis covers them
  axis /= length;
  if (axis.dot(x.pa - centre_a) < 0.0)
    axis = -axis;
  *separation = axis.dot(pb - x.pa);
  *axis_out = axis;
  return true;
}

inline bool edgePair(const Placed& a, const Placed& b, const EdgeOfA& x, const Arc& arc, int i, int j, EdgeQuery* best)
{
  const ConvexHull::Edge& eb = b.hull->edges[j];
  const Eigen::Vector3d& pb = b.v[eb.a];
  const Eigen::Vector3d db = b.v[eb.b] - pb;
  Eigen::Vector3d axis;
  double s = 0.0;
  if (!edgeSeparation(x, arc, pb, db, a.centre, &axis, &s))
    return false;
  if (s > best->separation)
  {
    best->separation = s;
    best->edge_a = i;
    best->edge_b = j;
    best->axis = axis;
    return s > 0.0;
  }
  return false;
}

/**
 * Whether the feature that separated A and B before (a face of A, a face of B or an edge pair)
 * still separates them, computed from the hulls and poses with the very expressions of the
 * full test (Placed::set, queryFaces, edgePair). When it does, the full test would also find a
 * positive separation (at that feature or before it) and return no contact, so skipping it
 * changes nothing. Only the vertices and normals the feature needs are placed.
 */
bool stillSeparates(const ConvexHull& a, const Eigen::Isometry3d& pose_a, const ConvexHull& b,
                    const Eigen::Isometry3d& pose_b, const SeparatingFeature& feature)
{
  const Eigen::Matrix3d ra = pose_a.linear();
  const Eigen::Vector3d ta = pose_a.translation();
  const Eigen::Matrix3d rb = pose_b.linear();
  const Eigen::Vector3d tb = pose_b.translation();
  const auto faceSeparates = [](const ConvexHull& p, const Eigen::Matrix3d& rp, const Eigen::Vector3d& tp, int f,
                                const ConvexHull& q, const Eigen::Matrix3d& rq, const Eigen::Vector3d& tq)
  {
    if (f < 0 || f >= static_cast<int>(p.normals.size()))
      return false;
    const Eigen::Vector3d n = placeNormal(rp, p.normals[f]);
    const double d = placeOffset(p.offsets[f], n, tp);
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : q.vertices)
      lowest = std::min(lowest, n.dot(placePoint(rq, tq, v)));
    return lowest - d > 0.0;
  };
  switch (feature.kind)
  {
    case SeparatingFeature::Kind::kFaceOfFirst:
      return faceSeparates(a, ra, ta, feature.first, b, rb, tb);
    case SeparatingFeature::Kind::kFaceOfSecond:
      return faceSeparates(b, rb, tb, feature.first, a, ra, ta);
    case SeparatingFeature::Kind::kEdges:
    {
      if (feature.first < 0 || feature.first >= static_cast<int>(a.edges.size()) || feature.second < 0 ||
          feature.second >= static_cast<int>(b.edges.size()))
        return false;
      const ConvexHull::Edge& ea = a.edges[feature.first];
      const ConvexHull::Edge& eb = b.edges[feature.second];
      EdgeOfA x;
      x.pa = placePoint(ra, ta, a.vertices[ea.a]);
      x.da = placePoint(ra, ta, a.vertices[ea.b]) - x.pa;
      x.u1 = placeNormal(ra, a.normals[ea.left]);
      x.u2 = placeNormal(ra, a.normals[ea.right]);
      x.bxa = x.u2.cross(x.u1);
      Arc arc;
      arc.c = -placeNormal(rb, b.normals[eb.left]);
      arc.d = -placeNormal(rb, b.normals[eb.right]);
      arc.dxc = arc.d.cross(arc.c);
      const Eigen::Vector3d pb = placePoint(rb, tb, b.vertices[eb.a]);
      const Eigen::Vector3d db = placePoint(rb, tb, b.vertices[eb.b]) - pb;
      Eigen::Vector3d axis;
      double s = 0.0;
      return edgeSeparation(x, arc, pb, db, placePoint(ra, ta, a.centroid), &axis, &s) && s > 0.0;
    }
    case SeparatingFeature::Kind::kNone:
      break;
  }
  return false;
}

/**
 * Whether some normal u on the Gauss-map arc (u1, u2) of an edge through `p` can have
 * u . (q - p) >= `limit` for every probe q of the other hull. Along the arc u . w is largest at
 * an end unless w's projection on the arc's plane falls between u1 and u2 (then the maximum is
 * >= 0 >= limit and that probe bounds nothing).
 */
inline bool arcReaches(const Eigen::Vector3d& u1, const Eigen::Vector3d& u2, const Eigen::Vector3d& p,
                       const Placed& other, double limit)
{
  const double k = u1.dot(u2);
  if (k < -0.999)
    return true;  // nearly opposite normals: no bound taken
  for (int m = 0; m < other.probe_count; ++m)
  {
    const Eigen::Vector3d w = other.probes[m] - p;
    const double w1 = w.dot(u1);
    const double w2 = w.dot(u2);
    if (w2 >= k * w1 && w1 >= k * w2)
      continue;  // the maximum is inside the arc, and it is >= 0
    if (std::max(w1, w2) < limit - kBoundMargin)
      return false;
  }
  return true;
}

/**
 * Largest separation over the edge pairs that make faces of A - B; the first positive one ends
 * the search. With `prune` (the result's use is unchanged, bit for bit):
 * - Bounds. For a pair that makes a face of A - B, the axis u lies on A's arc of edge i and -u
 *   on B's arc of edge j, and edge i supports A along u, edge j supports B along -u; so the
 *   separation min_B u.x - max_A u.x is at most u . (q - p_i) for every point q of B (its
 *   probes: centre and extreme vertices) and at most (-u) . (q - p_j) for every point q of A.
 *   An edge whose bound stays below `limit` (less a margin) over its whole arc is skipped: no pair of it can be
 * positive or exceed `limit`, which is all the caller asks of an edge pair (see collideHulls: the edge axis is used
 * only if it beats the best face by the tolerance, and the shapes are apart if it is positive).
 * - Silhouette. The first Gauss-map condition (c.(b x a) and d.(b x a) of opposite signs) is
 *   read from one product per face of B, n_f.(b x a), instead of two per pair: c = -n_left and
 *   d = -n_right exactly, so the signs are the same; only B's silhouette edges along A's edge
 *   are left. Pairs are visited in the full loop's order (i, then j ascending).
 */
EdgeQuery queryEdges(const Placed& a, const Placed& b, bool prune, double limit)
{
  thread_local std::vector<Arc> arcs;
  thread_local std::vector<double> side;
  thread_local std::vector<int> kept_b;
  const std::vector<ConvexHull::Edge>& ea = a.hull->edges;
  const std::vector<ConvexHull::Edge>& eb = b.hull->edges;
  arcs.resize(eb.size());
  EdgeQuery best;
  if (!prune)
  {
    for (std::size_t j = 0; j < eb.size(); ++j)
      arcs[j] = negatedArc(b, eb[j]);
    for (std::size_t i = 0; i < ea.size(); ++i)
    {
      const EdgeOfA x = edgeOfA(a, ea[i]);
      for (std::size_t j = 0; j < eb.size(); ++j)
        if (edgePair(a, b, x, arcs[j], static_cast<int>(i), static_cast<int>(j), &best))
          return best;
    }
    return best;
  }
  kept_b.clear();
  for (std::size_t j = 0; j < eb.size(); ++j)
    if (arcReaches(b.n[eb[j].left], b.n[eb[j].right], b.v[eb[j].a], a, limit))
    {
      kept_b.push_back(static_cast<int>(j));
      arcs[j] = negatedArc(b, eb[j]);  // only the kept edges' arcs are read below
    }
  if (kept_b.empty())
    return best;
  const bool silhouette = 2 * kept_b.size() > b.n.size();
  side.resize(b.n.size());
  for (std::size_t i = 0; i < ea.size(); ++i)
  {
    if (!arcReaches(a.n[ea[i].left], a.n[ea[i].right], a.v[ea[i].a], b, limit))
      continue;
    const EdgeOfA x = edgeOfA(a, ea[i]);
    if (silhouette)
      for (std::size_t f = 0; f < b.n.size(); ++f)
        side[f] = b.n[f].dot(x.bxa);
    for (int j : kept_b)
    {
      if (silhouette && !(side[eb[j].left] * side[eb[j].right] < 0.0))
        continue;  // = !(cba * dba < 0): edgePair would stop at its first test
      if (edgePair(a, b, x, arcs[j], static_cast<int>(i), j, &best))
        return best;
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

/**
 * The separating feature last found for the geom pair (o1, o2) with hulls (a, b): a table of
 * fixed size (no growth however many worlds come and go), a slot taken over by the last pair
 * that hashes to it. A stale or overwritten entry only costs one test (stillSeparates checks
 * every index), never a wrong answer.
 */
SeparatingFeature& cachedFeature(dGeomID o1, dGeomID o2, const ConvexHull* a, const ConvexHull* b)
{
  struct Slot
  {
    dGeomID o1 = nullptr;
    dGeomID o2 = nullptr;
    const ConvexHull* a = nullptr;
    const ConvexHull* b = nullptr;
    SeparatingFeature feature;
  };
  constexpr std::size_t kSlots = 4096;
  thread_local std::vector<Slot> table(kSlots);
  const std::size_t h = std::hash<const void*>()(o1) * 31u + std::hash<const void*>()(o2);
  Slot& slot = table[(h ^ (h >> 12)) % kSlots];
  if (slot.o1 != o1 || slot.o2 != o2 || slot.a != a || slot.b != b)
    slot = Slot{o1, o2, a, b, SeparatingFeature()};
  return slot.feature;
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
  HullQuery query;
  query.separating_feature = &cachedFeature(o1, o2, a, b);
  return write(collideHulls(*a, geomPose(o1), *b, geomPose(o2), capacity, query), o1, o2, flags, contact, skip);
}
}  // namespace

std::vector<HullContact> collideHulls(const ConvexHull& a, const Eigen::Isometry3d& pose_a, const ConvexHull& b,
                                      const Eigen::Isometry3d& pose_b, int max_contacts, const HullQuery& query)
{
  SeparatingFeature* cache = query.separating_feature;
  if (cache && cache->kind != SeparatingFeature::Kind::kNone && stillSeparates(a, pose_a, b, pose_b, *cache))
    return {};
  thread_local Placed pa;
  thread_local Placed pb;
  pa.set(a, pose_a);
  pb.set(b, pose_b);
  const auto separated = [cache](SeparatingFeature::Kind kind, int first, int second)
  {
    if (cache)
      *cache = SeparatingFeature{kind, first, second};
    return std::vector<HullContact>();
  };
  const FaceQuery face_a = queryFaces(pa, pb, query.prune);
  if (face_a.separation > 0.0)
    return separated(SeparatingFeature::Kind::kFaceOfFirst, face_a.face, -1);
  const FaceQuery face_b = queryFaces(pb, pa, query.prune);
  if (face_b.separation > 0.0)
    return separated(SeparatingFeature::Kind::kFaceOfSecond, face_b.face, -1);
  const double face_best = std::max(face_a.separation, face_b.separation);
  // An edge axis matters if it separates (> 0) or beats the best face by the tolerance.
  const double edge_needed = face_best + kEdgeAbsoluteTolerance + kEdgeRelativeTolerance * std::abs(face_best);
  const EdgeQuery edge = queryEdges(pa, pb, query.prune, std::min(0.0, edge_needed));
  if (edge.separation > 0.0)
    return separated(SeparatingFeature::Kind::kEdges, edge.edge_a, edge.edge_b);
  if (cache)
    *cache = SeparatingFeature();
  std::vector<HullContact> contacts;
  if (edge.edge_a >= 0 && edge.separation > edge_needed)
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
  std::call_once(
      once,
      [lookup]
      {
        g_lookup = lookup;
        for (int other : {static_cast<int>(dConvexClass), static_cast<int>(dBoxClass), static_cast<int>(dSphereClass),
                          static_cast<int>(dCapsuleClass), static_cast<int>(dCylinderClass)})
          dSetColliderOverride(dConvexClass, other, &collideConvex);
      });
}

}  // namespace core
}  // namespace physics_mapper
