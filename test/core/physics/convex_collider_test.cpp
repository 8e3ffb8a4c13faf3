/**
 * @file convex_collider_test.cpp
 * @brief The contact manifold of convex parts: contact counts, depths, stacks that hold like
 * boxes, and exactly touching parts (which abort ODE's own libccd path).
 */
#include "physics_mapper/core/physics/internal/convex_collider.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <random>

#include "physics_mapper/core/physics/internal/ode_world.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;
using test::kCube;
using test::kHalf;

std::shared_ptr<const ConvexHull> cubeHull(double size)
{
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k)
    corners.emplace_back((k & 1 ? 0.5 : -0.5) * size, (k & 2 ? 0.5 : -0.5) * size, (k & 4 ? 0.5 : -0.5) * size);
  return std::make_shared<ConvexHull>(ConvexHull::fromPoints(corners));
}

ObjectModel meshCube(const std::string& name, double size, double mass)
{
  ObjectModel model;
  model.name = name;
  model.mass = mass;
  model.primitives.push_back(Primitive::convex(cubeHull(size)));
  return model;
}

Scene stack(bool convex, double gap)
{
  std::vector<std::pair<ObjectModel, Pose>> objects;
  for (int k = 0; k < 3; ++k)
  {
    const ObjectModel model = convex ? meshCube("c", kCube, 1.0) : ObjectModel::cube("c", kCube, 1.0);
    objects.emplace_back(model, at(0, 0, kHalf + k * (kCube + gap)));
  }
  return test::singleHypothesisScene(objects);
}
}  // namespace

TEST(ConvexColliderTest, FaceOnFaceGivesFourContacts)
{
  const std::shared_ptr<const ConvexHull> cube = cubeHull(kCube);
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(0.02, 0.01, kCube - 0.001);
  const std::vector<HullContact> contacts = collideHulls(*cube, a, *cube, b, 8);
  ASSERT_EQ(contacts.size(), 4u);
  for (const HullContact& c : contacts)
  {
    EXPECT_NEAR(c.depth, 0.001, 1e-12);
    EXPECT_NEAR(c.normal.z(), -1.0, 1e-12) << "the normal points towards the first hull";
  }
}

TEST(ConvexColliderTest, StackOfThreeMeshCubesHoldsLikeBoxes)
{
  // 0.5 mm gaps: with one contact per pair (libccd) the middle cube rotated ~20 degrees.
  for (double gap : {0.0005, 0.0})
  {
    PhysicsParameters parameters;
    parameters.settle_time_sec = 1.0;
    PhysicsValidator boxes(stack(false, gap), parameters);
    PhysicsValidator meshes(stack(true, gap), parameters);
    const StabilityReport b = boxes.checkStability({0, 0, 0});
    const StabilityReport m = meshes.checkStability({0, 0, 0});
    EXPECT_TRUE(b.stable);
    EXPECT_TRUE(m.stable) << "gap " << gap;
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_NEAR(m.jitter[i], b.jitter[i], 0.001) << "cube " << i << " gap " << gap;
      EXPECT_LT(angularDistance(m.settled_poses[i].orientation, Eigen::Quaterniond::Identity()), 0.002);
    }
  }
}

namespace
{
/** Exact penetration depth of two polytopes: least overlap over face normals and edge crosses. */
double exactDepth(const ConvexHull& a, const Eigen::Isometry3d& pa, const ConvexHull& b, const Eigen::Isometry3d& pb)
{
  std::vector<Eigen::Vector3d> va;
  std::vector<Eigen::Vector3d> vb;
  for (const auto& v : a.vertices)
    va.push_back(pa * v);
  for (const auto& v : b.vertices)
    vb.push_back(pb * v);
  std::vector<Eigen::Vector3d> axes;
  for (const auto& n : a.normals)
    axes.push_back(pa.linear() * n);
  for (const auto& n : b.normals)
    axes.push_back(pb.linear() * n);
  for (const auto& ea : a.edges)
    for (const auto& eb : b.edges)
    {
      const Eigen::Vector3d c = (va[ea.b] - va[ea.a]).cross(vb[eb.b] - vb[eb.a]);
      if (c.norm() > 1e-9)
        axes.push_back(c.normalized());
    }
  double depth = std::numeric_limits<double>::infinity();
  for (const auto& n : axes)
  {
    double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
    for (const auto& v : va)
    {
      amin = std::min(amin, n.dot(v));
      amax = std::max(amax, n.dot(v));
    }
    for (const auto& v : vb)
    {
      bmin = std::min(bmin, n.dot(v));
      bmax = std::max(bmax, n.dot(v));
    }
    depth = std::min(depth, std::min(amax - bmin, bmax - amin));
  }
  return depth;
}

Eigen::Isometry3d randomPose(std::mt19937& rng, double spread)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pose;
}

ObjectModel hullModel(const std::string& name, std::shared_ptr<const ConvexHull> hull)
{
  ObjectModel model;
  model.name = name;
  model.primitives.push_back(Primitive::convex(std::move(hull)));
  return model;
}

Pose toPose(const Eigen::Isometry3d& pose)
{
  return Pose(pose.translation(), Eigen::Quaterniond(pose.linear()));
}
}  // namespace

TEST(ConvexColliderTest, OverlapDepthOfMeshPartsIsExactWithinAMillimetre)
{
  // Random convex parts (12 points within 10 cm) at random poses, overlapping by 0-3 cm; the
  // depth the collision test reads (deepest contact) against the exact minimum translation.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int overlapping = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    std::vector<std::shared_ptr<const ConvexHull>> hulls;
    for (int h = 0; h < 2; ++h)
    {
      std::vector<Eigen::Vector3d> points;
      for (int k = 0; k < 12; ++k)
        points.push_back(0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      hulls.push_back(std::make_shared<ConvexHull>(ConvexHull::fromPoints(points)));
    }
    const Eigen::Isometry3d pa = randomPose(rng, 0.05);
    const Eigen::Isometry3d pb = randomPose(rng, 0.05);
    const double exact = exactDepth(*hulls[0], pa, *hulls[1], pb);
    if (exact <= 0.0 || exact > 0.03)
      continue;
    ++overlapping;
    Scene scene;
    scene.static_world.ground_plane = false;
    scene.objects.push_back(test::makeObject("a", hullModel("a", hulls[0]), {Hypothesis(toPose(pa), 1.0)}));
    scene.objects.push_back(test::makeObject("b", hullModel("b", hulls[1]), {Hypothesis(toPose(pb), 1.0)}));
    PhysicsValidator validator(scene, PhysicsParameters());
    const double depth = validator.pairDepth(0, 0, 1, 0);
    worst = std::max(worst, std::abs(depth - exact));
    EXPECT_NEAR(depth, exact, 0.001) << "trial " << trial;
  }
  EXPECT_GT(overlapping, 80);
  std::cout << "overlapping pairs " << overlapping << ", worst depth error " << worst << " m\n";
  RecordProperty("worst_depth_error_m", std::to_string(worst));
}

namespace
{
/** Bitwise equality of two contact lists (positions, normals, depths, order). */
::testing::AssertionResult sameContacts(const std::vector<HullContact>& x, const std::vector<HullContact>& y)
{
  if (x.size() != y.size())
    return ::testing::AssertionFailure() << x.size() << " contacts against " << y.size();
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!(x[k].position == y[k].position && x[k].normal == y[k].normal && x[k].depth == y[k].depth))
      return ::testing::AssertionFailure()
             << "contact " << k << " differs: depth " << x[k].depth << " against " << y[k].depth;
  return ::testing::AssertionSuccess();
}

/** A random convex part: `count` points in an ellipsoid of half-axes `size` (m). */
std::shared_ptr<const ConvexHull> randomHull(std::mt19937& rng, int count, const Eigen::Vector3d& size)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  while (static_cast<int>(points.size()) < count)
  {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.norm() <= 1.0)
      points.push_back(p.cwiseProduct(size));
  }
  return std::make_shared<ConvexHull>(ConvexHull::fromPoints(points));
}
}  // namespace

TEST(ConvexColliderTest, PrunedAndCachedQueriesGiveTheFullLoopsContactsBitForBit)
{
  // The bounds (faces and edges that cannot change the answer), the silhouette screen of edge
  // pairs and the separating feature carried over from the previous call must not change a
  // single bit of the contacts. Random parts of 8-40 points (flat, long and round), at random
  // poses from deep overlap to apart, resting face on face (ties between coplanar faces), and
  // on the box hull that replaces ODE boxes.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> points(8, 40);
  HullQuery full;
  full.prune = false;
  int touching = 0;
  int apart = 0;
  int edge_contacts = 0;
  const std::shared_ptr<const ConvexHull> cube = cubeHull(kCube);
  const ConvexHull box = ConvexHull::box(Eigen::Vector3d(0.3, 0.2, 0.04));
  for (int trial = 0; trial < 1500; ++trial)
  {
    const Eigen::Vector3d size_a(0.02 + 0.08 * std::abs(u(rng)), 0.02 + 0.08 * std::abs(u(rng)),
                                 0.02 + 0.08 * std::abs(u(rng)));
    const Eigen::Vector3d size_b(0.02 + 0.08 * std::abs(u(rng)), 0.02 + 0.08 * std::abs(u(rng)),
                                 0.02 + 0.08 * std::abs(u(rng)));
    const int kind = trial % 3;
    std::shared_ptr<const ConvexHull> a = kind == 2 ? cube : randomHull(rng, points(rng), size_a);
    std::shared_ptr<const ConvexHull> b = randomHull(rng, points(rng), size_b);
    Eigen::Isometry3d pa = randomPose(rng, 0.05);
    Eigen::Isometry3d pb = randomPose(rng, 0.12);
    if (kind == 2)
    {
      // Face on face: b's lowest face on the cube's top, sunk by 0-1 mm, small tilts.
      pa = Eigen::Isometry3d::Identity();
      pb = Eigen::Isometry3d::Identity();
      b = std::make_shared<const ConvexHull>(trial % 2 ? *cube : ConvexHull::box(size_b));
      pb.linear() = Eigen::AngleAxisd(0.002 * u(rng), Eigen::Vector3d::UnitX()).toRotationMatrix() *
                    Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      double lowest = 0.0;
      for (const Eigen::Vector3d& v : b->vertices)
        lowest = std::min(lowest, (pb.linear() * v).z());
      pb.translation() = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), kHalf - lowest - 0.0005 * (1.0 + u(rng)));
    }
    const int contacts = trial % 7 == 0 ? 1 : 8;
    const std::vector<HullContact> reference = collideHulls(*a, pa, *b, pb, contacts, full);
    EXPECT_TRUE(sameContacts(collideHulls(*a, pa, *b, pb, contacts), reference)) << "trial " << trial;
    EXPECT_TRUE(sameContacts(collideHulls(*b, pb, *a, pa, contacts), collideHulls(*b, pb, *a, pa, contacts, full)))
        << "trial " << trial << ", swapped";
    EXPECT_TRUE(sameContacts(collideHulls(*a, pa, box, pb, contacts), collideHulls(*a, pa, box, pb, contacts, full)))
        << "trial " << trial << ", against a box";
    // The carried-over feature: a few small moves of b, each compared with the full loop.
    HullQuery cached;
    SeparatingFeature feature;
    cached.separating_feature = &feature;
    Eigen::Isometry3d moving = pb;
    for (int step = 0; step < 6; ++step)
    {
      const std::vector<HullContact> got = collideHulls(*a, pa, *b, moving, contacts, cached);
      const std::vector<HullContact> want = collideHulls(*a, pa, *b, moving, contacts, full);
      EXPECT_TRUE(sameContacts(got, want)) << "trial " << trial << ", step " << step;
      EXPECT_EQ(feature.kind == SeparatingFeature::Kind::kNone, !want.empty()) << "trial " << trial;
      moving.translation() += 0.003 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    touching += reference.empty() ? 0 : 1;
    apart += reference.empty() ? 1 : 0;
    edge_contacts += reference.size() == 1 ? 1 : 0;
  }
  // The corpus covers both outcomes and edge contacts (one point).
  EXPECT_GT(touching, 600);
  EXPECT_GT(apart, 300);
  EXPECT_GT(edge_contacts, 50);
  std::cout << "touching " << touching << ", apart " << apart << ", single contacts " << edge_contacts << "\n";
}

TEST(ConvexColliderTest, RotatedMeshCubeCornerDepthIsExact)
{
  // A cube standing on a corner-edge, 2 cm into another cube's top face.
  const std::shared_ptr<const ConvexHull> cube = cubeHull(kCube);
  Scene scene;
  scene.static_world.ground_plane = false;
  const Pose tilted(Eigen::Vector3d(0, 0, kHalf + kHalf * std::sqrt(2.0) - 0.02),
                    Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX())));
  scene.objects.push_back(test::makeObject("a", hullModel("a", cube), {Hypothesis(Pose(), 1.0)}));
  scene.objects.push_back(test::makeObject("b", hullModel("b", cube), {Hypothesis(tilted, 1.0)}));
  PhysicsValidator validator(scene, PhysicsParameters());
  EXPECT_NEAR(validator.pairDepth(0, 0, 1, 0), 0.02, 1e-9);
}

TEST(ConvexColliderTest, ExactlyTouchingConvexGeomsDoNotAbort)
{
  // ODE's libccd path aborts on zero depth; every pair type here goes through the manifold.
  const std::shared_ptr<const ConvexHull> cube = cubeHull(kCube);
  const ObjectModel convex = hullModel("convex", cube);
  const Eigen::Quaterniond edge_on(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond corner_on =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(std::atan(1 / std::sqrt(2.0)), Eigen::Vector3d::UnitY()));
  struct Case
  {
    std::string name;
    ObjectModel other;
    Pose pose;
  };
  const double r2 = kHalf * std::sqrt(2.0);
  const std::vector<Case> cases = {
      {"face on face", convex, at(0, 0, kCube)},
      {"face on face, shifted", convex, at(0.05, 0.03, kCube)},
      {"side by side", convex, at(kCube, 0, 0)},
      {"edge on face", convex, Pose(Eigen::Vector3d(0, 0, kHalf + r2), edge_on)},
      {"edge on edge", convex,
       Pose(Eigen::Vector3d(0, 0, kHalf + r2),
            Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY())))},
      {"box face on face", ObjectModel::cube("box", kCube, 1.0), at(0, 0, kCube)},
      {"box edge on face", ObjectModel::cube("box", kCube, 1.0), Pose(Eigen::Vector3d(0, 0, kHalf + r2), edge_on)},
      {"sphere on face", ObjectModel::sphere("ball", 0.05, 1.0), at(0, 0, kHalf + 0.05)},
      {"sphere on edge", ObjectModel::sphere("ball", 0.05, 1.0),
       at(0, kHalf + 0.05 / std::sqrt(2.0), kHalf + 0.05 / std::sqrt(2.0))},
      {"cylinder on face", ObjectModel::cylinder("can", 0.05, 0.1, 1.0), at(0, 0, kHalf + 0.05)},
      {"capsule on face", hullModel("x", cube), at(0, 0, kCube)},
  };
  for (const Case& c : cases)
  {
    for (const Eigen::Quaterniond& base : {Eigen::Quaterniond::Identity(), corner_on})
    {
      Scene scene;
      scene.static_world.ground_plane = false;
      scene.objects.push_back(test::makeObject("a", convex, {Hypothesis(Pose(Eigen::Vector3d::Zero(), base), 1.0)}));
      Pose pose = c.pose;
      pose.position = base * pose.position;
      pose.orientation = base * pose.orientation;
      scene.objects.push_back(test::makeObject("b", c.other, {Hypothesis(pose, 1.0)}));
      PhysicsValidator validator(scene, PhysicsParameters());
      const double depth = validator.pairDepth(0, 0, 1, 0);
      EXPECT_LT(depth, 1e-6) << c.name;
      EXPECT_GE(depth, 0.0) << c.name;
      PhysicsParameters short_settle;
      short_settle.settle_time_sec = 0.02;
      PhysicsValidator settle(scene, short_settle);
      EXPECT_FALSE(settle.checkStability({0, 0}).diverged) << c.name;
    }
  }
  // Capsule exactly on a convex face.
  ObjectModel capsule;
  capsule.name = "pill";
  capsule.primitives.push_back(Primitive::capsule(
      0.03, 0.1,
      Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY())))));
  Scene scene;
  scene.static_world.ground_plane = false;
  scene.objects.push_back(test::makeObject("a", convex, {Hypothesis(Pose(), 1.0)}));
  scene.objects.push_back(test::makeObject("b", capsule, {Hypothesis(at(0, 0, kHalf + 0.03), 1.0)}));
  PhysicsValidator validator(scene, PhysicsParameters());
  EXPECT_LT(validator.pairDepth(0, 0, 1, 0), 1e-6);
}

TEST(ConvexColliderTest, RoundShapesOnMeshPartsHaveManifoldsAndDepths)
{
  const std::shared_ptr<const ConvexHull> cube = cubeHull(kCube);
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  // Sphere 1 cm into the top face: exact.
  const std::vector<HullContact> sphere = collideHullSphere(*cube, a, Eigen::Vector3d(0.02, 0, kHalf + 0.04), 0.05);
  ASSERT_EQ(sphere.size(), 1u);
  EXPECT_NEAR(sphere[0].depth, 0.01, 1e-12);
  EXPECT_NEAR(sphere[0].normal.z(), -1.0, 1e-12) << "from the sphere towards the hull (the first shape)";
  // A cylinder lying on its side on the face gets two or more contacts (libccd gave one).
  Eigen::Isometry3d lying = Eigen::Isometry3d::Identity();
  lying.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  lying.translation() = Eigen::Vector3d(0, 0, kHalf + 0.05 - 0.001);
  const std::vector<HullContact> cylinder =
      collideHulls(*cube, a, ConvexHull::cylinder(0.05, 0.15, kRoundSegments), lying, 8);
  EXPECT_GE(cylinder.size(), 2u);
  for (const HullContact& c : cylinder)
    EXPECT_NEAR(c.depth, 0.001, 1e-9);
}

TEST(ConvexColliderTest, OffCentreMeshPartsBehaveLikeTheirBoxes)
{
  // Mesh vertices far from the mesh origin (as in any CAD file), in a rotated primitive frame:
  // ODE's convex class wants the origin inside (else it prints warnings on stdout), so geoms
  // are centred on the hull; depths and settled poses must match the boxes'.
  const Eigen::Vector3d shift(0.3, -0.2, 0.15);
  const Pose frame(Eigen::Vector3d(0.01, 0.02, -0.03),
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k)
    corners.push_back(shift + Eigen::Vector3d((k & 1 ? 0.5 : -0.5) * kCube, (k & 2 ? 0.5 : -0.5) * kCube,
                                              (k & 4 ? 0.5 : -0.5) * kCube));
  ObjectModel mesh;
  mesh.name = "mesh";
  mesh.primitives.push_back(Primitive::convex(std::make_shared<ConvexHull>(ConvexHull::fromPoints(corners)), frame));
  ObjectModel box = ObjectModel::cube("box", kCube, 1.0);
  box.primitives[0].pose = frame * Pose(shift, Eigen::Quaterniond::Identity());
  // Object frames placed so that the cubes stand in a column, the middle one 3 cm into the
  // bottom one; the object frame is rotated back so the cubes are axis-aligned.
  const Eigen::Vector3d centre = box.primitives[0].pose.position;
  const Eigen::Quaterniond back = frame.orientation.inverse();
  const auto place = [&](double z) { return Pose(Eigen::Vector3d(0, 0, z) - back * centre, back); };
  for (const bool embedded : {false, true})
  {
    Scene boxes;
    Scene meshes;
    for (int k = 0; k < 3; ++k)
    {
      const double z = kHalf + k * kCube - (embedded && k == 1 ? 0.03 : 0.0) - (embedded && k == 2 ? 0.03 : 0.0);
      boxes.objects.push_back(test::makeObject("c" + std::to_string(k), box, {Hypothesis(place(z), 1.0)}));
      meshes.objects.push_back(test::makeObject("c" + std::to_string(k), mesh, {Hypothesis(place(z), 1.0)}));
    }
    testing::internal::CaptureStdout();
    PhysicsValidator b(boxes, PhysicsParameters());
    PhysicsValidator m(meshes, PhysicsParameters());
    EXPECT_NEAR(m.pairDepth(0, 0, 1, 0), b.pairDepth(0, 0, 1, 0), 1e-6);
    EXPECT_NEAR(m.pairDepth(0, 0, 1, 0), embedded ? 0.03 : 0.0, 0.001);
    std::string owner;
    EXPECT_NEAR(m.staticDepth(0, 0, &owner), b.staticDepth(0, 0, &owner), 1e-6);
    if (!embedded)
    {
      const StabilityReport sb = b.checkStability({0, 0, 0});
      const StabilityReport sm = m.checkStability({0, 0, 0});
      EXPECT_TRUE(sm.stable);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(sm.jitter[i], sb.jitter[i], 0.001);
    }
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "") << "ODE warned about the convex geoms";
  }
}

TEST(ConvexColliderTest, MeshPyramidGivesTheBoxPyramidsVerdicts)
{
  // The report's pyramid with noisy hypotheses (1 cm per axis, 0.05 rad yaw, M = 3): every
  // configuration gets the same collision and stability verdict with mesh cubes as with boxes.
  const Scene boxes_base = test::pyramidScene();
  int configurations = 0;
  int valid = 0;
  for (unsigned seed : {1u, 2u, 3u})
  {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::normal_distribution<double> yaw(0.0, 0.05);
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    Scene boxes = boxes_base;
    for (SceneObject& object : boxes.objects)
    {
      const Pose truth = object.hypotheses[0].pose;
      object.hypotheses.clear();
      for (int k = 0; k < 3; ++k)
      {
        const Eigen::Vector3d p = truth.position + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        object.hypotheses.emplace_back(test::atYaw(p.x(), p.y(), p.z(), yaw(rng)), weight(rng));
      }
    }
    Scene meshes = boxes;
    for (SceneObject& object : meshes.objects)
      object.model = meshCube(object.id, kCube, 1.0);
    const test::ReferenceOrder order(boxes);
    const auto box_verdicts = test::bruteForce(boxes, PhysicsParameters(), order);
    const auto mesh_verdicts = test::bruteForce(meshes, PhysicsParameters(), order);
    for (const auto& entry : box_verdicts)
    {
      const test::Verdict& mesh = mesh_verdicts.at(entry.first);
      EXPECT_EQ(mesh.collision, entry.second.collision)
          << "seed " << seed << " configuration " << entry.first[0] << entry.first[1] << entry.first[2];
      EXPECT_EQ(mesh.stable, entry.second.stable)
          << "seed " << seed << " configuration " << entry.first[0] << entry.first[1] << entry.first[2];
      ++configurations;
      valid += entry.second.valid() ? 1 : 0;
    }
  }
  std::cout << configurations << " configurations, " << valid << " valid\n";
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, configurations);
}

}  // namespace core
}  // namespace physics_mapper
