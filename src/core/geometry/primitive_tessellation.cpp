#include "physics_mapper/core/geometry/internal/primitive_tessellation.h"

#include <cmath>
#include <utility>

namespace physics_mapper
{
namespace core
{
namespace
{
/**
 * Revolves a profile (radius, z), from top to bottom, about z. Points of radius 0 are poles
 * (one vertex each); consecutive profile points are joined by a band of quads.
 */
TriangleMesh lathe(const std::vector<std::pair<double, double>>& profile, int segments)
{
  TriangleMesh mesh;
  std::vector<std::vector<unsigned>> rings;
  for (const auto& point : profile)
  {
    std::vector<unsigned> ring;
    if (point.first <= 0.0)
    {
      ring.push_back(static_cast<unsigned>(mesh.vertices.size()));
      mesh.vertices.emplace_back(0.0, 0.0, point.second);
    }
    else
      for (int s = 0; s < segments; ++s)
      {
        const double a = 2.0 * M_PI * s / segments;
        ring.push_back(static_cast<unsigned>(mesh.vertices.size()));
        mesh.vertices.emplace_back(point.first * std::cos(a), point.first * std::sin(a), point.second);
      }
    rings.push_back(ring);
  }
  for (std::size_t k = 0; k + 1 < rings.size(); ++k)
  {
    const std::vector<unsigned>& a = rings[k];
    const std::vector<unsigned>& b = rings[k + 1];
    for (int s = 0; s < segments; ++s)
    {
      const int t = (s + 1) % segments;
      if (a.size() == 1 && b.size() == 1)
        break;
      if (a.size() == 1)
        mesh.triangles.push_back({a[0], b[s], b[t]});
      else if (b.size() == 1)
        mesh.triangles.push_back({a[s], b[0], a[t]});
      else
      {
        mesh.triangles.push_back({a[s], b[s], b[t]});
        mesh.triangles.push_back({a[s], b[t], a[t]});
      }
    }
  }
  return mesh;
}

/** Quarter circles of radius r from the pole to the equator, z shifted by `offset`. */
void hemisphere(double r, double offset, bool top, int segments, std::vector<std::pair<double, double>>* profile)
{
  const int steps = std::max(2, segments / 4);
  for (int k = 0; k <= steps; ++k)
  {
    const double theta = 0.5 * M_PI * k / steps;  // from the pole (top) or the equator (bottom)
    if (top)
      profile->emplace_back(r * std::sin(theta), offset + r * std::cos(theta));
    else
      profile->emplace_back(r * std::cos(theta), offset - r * std::sin(theta));
  }
}

TriangleMesh box(const Eigen::Vector3d& size)
{
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
  // Two triangles per face; vertex k has bit 0 = +x, bit 1 = +y, bit 2 = +z.
  const unsigned faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces)
  {
    mesh.triangles.push_back({f[0], f[1], f[2]});
    mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  return mesh;
}
}  // namespace

void TriangleMesh::append(const TriangleMesh& other)
{
  const unsigned offset = static_cast<unsigned>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

TriangleMesh tessellate(const Primitive& primitive, int segments)
{
  const double r = primitive.dimensions.x();
  const double half = 0.5 * primitive.dimensions.y();
  TriangleMesh mesh;
  std::vector<std::pair<double, double>> profile;
  switch (primitive.type)
  {
    case Primitive::Type::kBox:
      mesh = box(primitive.dimensions);
      break;
    case Primitive::Type::kSphere:
      for (int k = 0; k <= segments / 2; ++k)
      {
        const double theta = M_PI * k / (segments / 2);
        profile.emplace_back(r * std::sin(theta), r * std::cos(theta));
      }
      profile.front().first = 0.0;
      profile.back().first = 0.0;
      mesh = lathe(profile, segments);
      break;
    case Primitive::Type::kCylinder:
      profile = {{0.0, half}, {r, half}, {r, -half}, {0.0, -half}};
      mesh = lathe(profile, segments);
      break;
    case Primitive::Type::kCapsule:
      hemisphere(r, half, true, segments, &profile);
      hemisphere(r, -half, false, segments, &profile);
      profile.front().first = 0.0;
      profile.back().first = 0.0;
      mesh = lathe(profile, segments);
      break;
    case Primitive::Type::kConvex:
      // A mesh part: its hull's faces (convex polygons, counter-clockwise from outside) as fans.
      if (primitive.hull)
      {
        mesh.vertices = primitive.hull->vertices;
        for (const std::vector<int>& face : primitive.hull->faces)
          for (std::size_t k = 2; k < face.size(); ++k)
            mesh.triangles.push_back(
                {static_cast<unsigned>(face[0]), static_cast<unsigned>(face[k - 1]), static_cast<unsigned>(face[k])});
      }
      break;
  }
  const Eigen::Isometry3d pose = primitive.pose.isometry();
  for (Eigen::Vector3d& v : mesh.vertices)
    v = pose * v;
  return mesh;
}

}  // namespace core
}  // namespace physics_mapper
