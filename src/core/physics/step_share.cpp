#include "physics_mapper/core/physics/internal/step_share.h"

#include <ode/ode.h>

#include <chrono>

namespace physics_mapper
{
namespace core
{
StepShare stepShare(int rows, int steps)
{
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  dWorldID world = dWorldCreate();
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  dJointGroupID contacts = dJointGroupCreate(0);
  dWorldSetGravity(world, 0, 0, -9.81);
  dWorldSetContactSurfaceLayer(world, 0.001);
  dWorldSetContactMaxCorrectingVel(world, 0.1);
  dCreatePlane(space, 0, 0, 1, 0);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < rows - r; ++k)
    {
      dBodyID b = dBodyCreate(world);
      dMass m;
      dMassSetBoxTotal(&m, 1.0, 0.2, 0.2, 0.2);
      dBodySetMass(b, &m);
      dBodySetPosition(b, 0.202 * k + 0.101 * r, 0, 0.1 + 0.2 * r);
      dGeomSetBody(dCreateBox(space, 0.2, 0.2, 0.2), b);
    }
  struct Ctx
  {
    dWorldID world;
    dJointGroupID contacts;
  } ctx{world, contacts};
  const auto near = [](void* data, dGeomID a, dGeomID b)
  {
    Ctx* c = static_cast<Ctx*>(data);
    if (dGeomGetBody(a) == dGeomGetBody(b))
      return;
    dContactGeom g[8];
    const int n = dCollide(a, b, 8, g, sizeof(dContactGeom));
    for (int k = 0; k < n; ++k)
    {
      dContact contact;
      contact.geom = g[k];
      contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      contact.surface.mu = 0.8;
      contact.surface.soft_erp = 0.2;
      contact.surface.soft_cfm = 1e-5;
      dJointAttach(dJointCreateContact(c->world, c->contacts, &contact), dGeomGetBody(a), dGeomGetBody(b));
    }
  };
  StepShare share;
  for (int k = 0; k < steps; ++k)
  {
    const auto t0 = std::chrono::steady_clock::now();
    dSpaceCollide(space, &ctx, near);
    const auto t1 = std::chrono::steady_clock::now();
    dWorldQuickStep(world, 0.002);
    dJointGroupEmpty(contacts);
    const auto t2 = std::chrono::steady_clock::now();
    share.collide_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    share.quickstep_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
  }
  share.collide_us /= steps;
  share.quickstep_us /= steps;
  dJointGroupDestroy(contacts);
  dSpaceDestroy(space);
  dWorldDestroy(world);
  return share;
}

}  // namespace core
}  // namespace physics_mapper
