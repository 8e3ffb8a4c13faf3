/**
 * @file depth_renderer_test.cpp
 * @brief DepthRenderer against depth computed analytically (boxes, spheres, the ground plane),
 * the tessellated primitives' known depths, the static world and the image bound of a ball.
 */
#include "physics_mapper/core/depth/depth_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "depth/depth_test_images.h"
#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/geometry/convex_hull.h"
#include "physics_mapper/core/model/object_model.h"

namespace physics_mapper
{
namespace core
{
namespace
{
DepthCamera obliqueCamera(int width = 160, int height = 120)
{
  return DepthCamera::lookAt(Eigen::Vector3d(0.9, -0.7, 0.8), Eigen::Vector3d(0.0, 0.0, 0.1), width, height, 1.0);
}

DepthCamera downCamera(double height = 1.5)
{
  // Straight down from `height`: depth of a horizontal surface at z is height - z.
  return DepthCamera::lookAt(Eigen::Vector3d(0.0, 0.0, height), Eigen::Vector3d(0.0, 0.0, 0.0), 101, 81, 0.8);
}

std::vector<float> renderModel(DepthRenderer& r, const std::vector<Primitive>& primitives, const Pose& pose)
{
  const PixelGrid g = r.fullGrid();
  CellRect all;
  all.columns = g.columns;
  all.rows = g.rows;
  std::vector<float> out(g.size());
  r.render(r.addModel(primitives), pose, g, all, out.data());
  return out;
}

struct Comparison
{
  int both = 0;          ///< pixels hit in both
  int disagree = 0;      ///< hit in one only
  int hits = 0;          ///< analytic hits
  double max_error = 0;  ///< over `both`
};

template <typename Analytic>
Comparison compare(const DepthCamera& c, const std::vector<float>& rendered, Analytic analytic)
{
  Comparison cmp;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u)
    {
      Eigen::Vector3d o, d;
      test::pixelRay(c, u, v, &o, &d);
      const double expected = analytic(o, d);
      const float got = rendered[static_cast<std::size_t>(v) * c.width + u];
      cmp.hits += std::isfinite(expected) ? 1 : 0;
      if (std::isfinite(expected) && std::isfinite(got))
      {
        ++cmp.both;
        cmp.max_error = std::max(cmp.max_error, std::abs(expected - got));
      }
      else if (std::isfinite(expected) != std::isfinite(got))
        ++cmp.disagree;
    }
  return cmp;
}

TEST(DepthRenderer, RotatedBoxMatchesAnalyticSlabs)
{
  const DepthCamera c = obliqueCamera();
  DepthRenderer r(c);
  const Eigen::Vector3d size(0.2, 0.3, 0.15);
  const Pose pose = Pose::fromXyzRpy(0.05, -0.02, 0.075, 0.1, -0.2, 0.7);
  const std::vector<float> depth = renderModel(r, {Primitive::box(size.x(), size.y(), size.z())}, pose);
  const Comparison cmp = compare(
      c, depth, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return test::boxHit(o, d, pose, size); });
  EXPECT_GT(cmp.hits, 500);
  EXPECT_LT(cmp.max_error, 1e-4);           // exact triangles, float rays
  EXPECT_LE(cmp.disagree, cmp.hits / 200);  // only pixels grazing an edge
}

TEST(DepthRenderer, ConvexMeshPartMatchesAnalyticBox)
{
  // A mesh part is its convex hull: the hull of a box's corners renders as the box.
  const DepthCamera c = obliqueCamera();
  DepthRenderer r(c);
  const Eigen::Vector3d size(0.2, 0.3, 0.15);
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k)
    corners.emplace_back((k & 1 ? 0.5 : -0.5) * size.x(), (k & 2 ? 0.5 : -0.5) * size.y(),
                         (k & 4 ? 0.5 : -0.5) * size.z());
  const Primitive part = Primitive::convex(std::make_shared<ConvexHull>(ConvexHull::fromPoints(corners)));
  const Pose pose = Pose::fromXyzRpy(0.05, -0.02, 0.075, 0.1, -0.2, 0.7);
  const std::vector<float> depth = renderModel(r, {part}, pose);
  const Comparison cmp = compare(
      c, depth, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return test::boxHit(o, d, pose, size); });
  EXPECT_GT(cmp.hits, 500);
  EXPECT_LT(cmp.max_error, 1e-4);
  EXPECT_LE(cmp.disagree, cmp.hits / 200);
}

TEST(DepthRenderer, SphereMatchesAnalytic)
{
  // Spheres are analytic in the renderer too: exact up to float rays.
  const DepthCamera c = obliqueCamera();
  DepthRenderer r(c);
  const double radius = 0.12;
  const Pose pose = Pose::fromXyzRpy(0.0, 0.05, 0.12, 0.3, 0.2, 0.1);
  const Pose offset = Pose::fromXyzRpy(0.02, -0.01, 0.0, 0.0, 0.0, 0.0);  // off the object origin
  const std::vector<float> depth = renderModel(r, {Primitive::sphere(radius, offset)}, pose);
  const Eigen::Vector3d centre = pose.transformPoint(offset.position);
  const Comparison cmp = compare(c, depth,
                                 [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d)
                                 { return test::sphereHit(o, d, centre, radius); });
  EXPECT_GT(cmp.hits, 300);
  EXPECT_LT(cmp.max_error, 2e-4);
  EXPECT_LE(cmp.disagree, cmp.hits / 100);  // only rays grazing the rim
}

TEST(DepthRenderer, GroundPlaneAndStaticBlock)
{
  const DepthCamera c = obliqueCamera();
  DepthRenderer r(c);
  StaticWorld world;
  world.ground_height = 0.02;
  const PixelGrid g = r.fullGrid();
  std::vector<float> depth(g.size());
  r.renderStatic(world, g, depth.data());
  const Comparison ground =
      compare(c, depth, [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return test::planeHit(o, d, 0.02); });
  EXPECT_EQ(ground.disagree, 0);
  EXPECT_LT(ground.max_error, 1e-4);

  // A square-hole block seen from straight above: the hole shows the ground, the rim the top.
  const DepthCamera down = downCamera(1.5);
  DepthRenderer rd(down);
  StaticWorld block;
  block.objects.push_back(StaticObject::squareHoleBlock("block", 0.4, 0.2, 0.1));
  std::vector<float> top(rd.fullGrid().size());
  rd.renderStatic(block, rd.fullGrid(), top.data());
  const int centre = static_cast<int>(down.cy) * down.width + static_cast<int>(down.cx);
  EXPECT_NEAR(top[centre], 1.5, 1e-4);  // through the hole onto the ground
  // 15 cm off the centre along the image x (a world horizontal): on the rim, 10 cm up.
  const int rim = centre + static_cast<int>(std::round(0.15 / 1.5 * down.fx));
  EXPECT_NEAR(top[rim], 1.4, 1e-4);
}

TEST(DepthRenderer, CylinderAndCapsuleTopsFromAbove)
{
  const DepthCamera c = downCamera(1.0);
  DepthRenderer r(c);
  const int centre = static_cast<int>(c.cy) * c.width + static_cast<int>(c.cx);
  const Pose upright(Eigen::Vector3d(0.0, 0.0, 0.2), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(renderModel(r, {Primitive::cylinder(0.05, 0.3)}, upright)[centre], 1.0 - 0.35, 1e-4);
  EXPECT_NEAR(renderModel(r, {Primitive::capsule(0.05, 0.3)}, upright)[centre], 1.0 - 0.4, 1e-4);
  // Lying along x, the cylinder's top line is at z = 0.2 + r.
  const Pose lying = Pose::fromXyzRpy(0.0, 0.0, 0.2, 0.0, M_PI / 2, 0.0);
  EXPECT_NEAR(renderModel(r, {Primitive::cylinder(0.05, 0.3)}, lying)[centre], 1.0 - 0.25, 2e-4);
  // A primitive offset in its object's frame moves with it.
  const std::vector<float> off =
      renderModel(r, {Primitive::box(0.1, 0.1, 0.1, Pose::fromXyzRpy(0, 0, 0.1, 0, 0, 0))}, upright);
  EXPECT_NEAR(off[centre], 1.0 - 0.35, 1e-4);
}

TEST(DepthRenderer, ProjectedBoundHoldsEveryHit)
{
  const DepthCamera c = obliqueCamera();
  DepthRenderer r(c);
  const Pose pose = Pose::fromXyzRpy(0.1, 0.1, 0.1, 0.3, 0.2, 0.1);
  const std::vector<Primitive> model = {Primitive::box(0.2, 0.1, 0.05),
                                        Primitive::sphere(0.05, Pose::fromXyzRpy(0.1, 0, 0, 0, 0, 0))};
  ObjectModel m;
  m.primitives = model;
  const std::vector<float> depth = renderModel(r, model, pose);
  const PixelGrid g = r.fullGrid();
  const CellRect bound = r.project(pose.position, m.boundingRadius(), g);
  ASSERT_FALSE(bound.empty());
  EXPECT_LT(bound.size(), g.size() / 2);
  int hits = 0;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u)
      if (std::isfinite(depth[static_cast<std::size_t>(v) * c.width + u]))
      {
        ++hits;
        EXPECT_TRUE(bound.contains(u, v)) << u << "," << v;
      }
  EXPECT_GT(hits, 100);
  // Behind the camera: nothing; around the camera: the whole grid.
  EXPECT_TRUE(r.project(c.pose.position - (c.pose.orientation * Eigen::Vector3d::UnitZ()), 0.1, g).empty());
  EXPECT_EQ(r.project(c.pose.position, 0.1, g).size(), g.size());
}

TEST(DepthRenderer, BadCameraNamesTheField)
{
  DepthCamera c = obliqueCamera();
  c.fx = 0.0;
  try
  {
    DepthRenderer r(c);
    FAIL() << "a zero focal length was accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "camera");
    EXPECT_EQ(e.field(), "fx");
  }
  c = obliqueCamera();
  c.height = 0;
  EXPECT_NE(c.validate().find("height"), std::string::npos);
  c = obliqueCamera();
  c.fy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.validate().rfind("fy", 0), 0u);
  c = obliqueCamera();
  c.pose.orientation.coeffs().setZero();
  EXPECT_EQ(c.validate().rfind("pose.orientation", 0), 0u);
  EXPECT_EQ(obliqueCamera().validate(), "");
}

TEST(DepthRenderer, IntrinsicsWhoseRaysDoNotFitTheImageAreRefused)
{
  // fx = fy = 1e-20 passes "finite and > 0" but its rays are ~1e22 long: Embree aborted the process on
  // them (its ray validity assertion). Every pixel's ray must have a bounded slope instead.
  for (const double tiny : {1e-20, 1e-9})
  {
    DepthCamera c = obliqueCamera();
    c.fx = tiny;
    c.fy = tiny;
    const std::string problem = c.validate();
    EXPECT_EQ(problem.rfind("fx", 0), 0u) << problem;
    EXPECT_NE(problem.find("slope"), std::string::npos) << problem;
    try
    {
      DepthRenderer r(c);
      FAIL() << "fx = " << tiny << " was accepted";
    }
    catch (const InputError& e)
    {
      EXPECT_EQ(e.field(), "fx");
    }
  }
  DepthCamera c = obliqueCamera();
  c.cy = 1e30;  // a principal point far off the image: the same rays
  EXPECT_EQ(c.validate().rfind("cy", 0), 0u) << c.validate();
  c = obliqueCamera();
  c.pose.position.x() = 1e30;
  EXPECT_EQ(c.validate().rfind("pose.position", 0), 0u) << c.validate();
  // A wide but real lens (fx = 1 pixel on a 640-pixel image: slope 320) is fine.
  c = obliqueCamera();
  c.fx = 1.0;
  EXPECT_EQ(c.validate(), "");
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
