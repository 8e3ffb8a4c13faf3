// Measures the ODE facts physics_mapper relies on (docs/ode.md), with plain ODE and the contact
// model of src/core/physics/ode_world.cpp; no physics_mapper code. Not built by CMake:
//   g++ -O2 -o /tmp/ode_facts tools/ode_facts.cpp -lode && /tmp/ode_facts
#include <ode/ode.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

struct Sim
{
  dWorldID w;
  dSpaceID s;
  dJointGroupID cg;
  std::vector<dBodyID> bodies;
  std::vector<dGeomID> geoms;
  Sim(bool autodisable)
  {
    w = dWorldCreate();
    s = dSimpleSpaceCreate(nullptr);
    cg = dJointGroupCreate(0);
    dWorldSetGravity(w, 0, 0, -9.81);
    dWorldSetContactSurfaceLayer(w, 0.001);
    dWorldSetContactMaxCorrectingVel(w, 0.1);
    dWorldSetAutoDisableFlag(w, autodisable ? 1 : 0);
    dCreatePlane(s, 0, 0, 1, 0);
  }
  ~Sim()
  {
    dJointGroupDestroy(cg);
    dSpaceDestroy(s);
    dWorldDestroy(w);
  }
  dBodyID cube(double x, double y, double z, double size = 0.2)
  {
    dBodyID b = dBodyCreate(w);
    dMass m;
    dMassSetBoxTotal(&m, 1.0, size, size, size);
    dBodySetMass(b, &m);
    dGeomID g = dCreateBox(s, size, size, size);
    dGeomSetBody(g, b);
    dBodySetPosition(b, x, y, z);
    bodies.push_back(b);
    geoms.push_back(g);
    return b;
  }
  static void near(void* data, dGeomID a, dGeomID b)
  {
    Sim* self = static_cast<Sim*>(data);
    dContact c[8];
    int n = dCollide(a, b, 8, &c[0].geom, sizeof(dContact));
    for (int k = 0; k < n; ++k)
    {
      c[k].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c[k].surface.mu = 0.8;
      c[k].surface.soft_erp = 0.2;
      c[k].surface.soft_cfm = 1e-5;
      dJointAttach(dJointCreateContact(self->w, self->cg, &c[k]), dGeomGetBody(a), dGeomGetBody(b));
    }
  }
  void step(double dt = 0.002, bool quick = true)
  {
    dSpaceCollide(s, this, &near);
    quick ? dWorldQuickStep(w, dt) : dWorldStep(w, dt);
    dJointGroupEmpty(cg);
  }
};

double dist(dBodyID b, const double* p0)
{
  const dReal* p = dBodyGetPosition(b);
  return std::sqrt((p[0] - p0[0]) * (p[0] - p0[0]) + (p[1] - p0[1]) * (p[1] - p0[1]) + (p[2] - p0[2]) * (p[2] - p0[2]));
}

// Two 20 cm cubes on the ground 2 mm apart; a third on top whose centre is e (m) beyond the right
// cube's outer edge, so it tips over that edge.
double timeToMove(double overhang, double distance, bool autodisable, double max_t = 3.0)
{
  Sim sim(autodisable);
  sim.cube(-0.101, 0, 0.1);
  sim.cube(0.101, 0, 0.1);
  dBodyID top = sim.cube(0.201 + overhang, 0, 0.3);
  const double p0[3] = {dBodyGetPosition(top)[0], 0, 0.3};
  dRandSetSeed(0);
  for (int k = 1; k * 0.002 <= max_t; ++k)
  {
    sim.step();
    if (dist(top, p0) > distance)
      return k * 0.002;
  }
  return -1;
}

int main()
{
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  int precision = dCheckConfiguration("ODE_double_precision");
  std::printf("ODE %s, double precision: %d\n", dGetConfiguration(), precision);
  // 1. A resting 20 cm cube sinks into the ground by about the surface layer's half.
  {
    Sim sim(false);
    dBodyID b = sim.cube(0, 0, 0.1);
    for (int k = 0; k < 500; ++k)
      sim.step();
    std::printf("resting cube after 1 s: centre z = %.5f m (sinks %.2f mm)\n", dBodyGetPosition(b)[2],
                (0.1 - dBodyGetPosition(b)[2]) * 1000);
  }
  // 2. A cube hovering 1 cm above the ground drops 1 cm after t.
  {
    Sim sim(false);
    dBodyID b = sim.cube(0, 0, 0.11);
    const double p0[3] = {0, 0, 0.11};
    double t = -1;
    for (int k = 1; k < 500; ++k)
    {
      sim.step();
      if (dist(b, p0) > 0.0099)
      {
        t = k * 0.002;
        break;
      }
    }
    std::printf("hovering cube 1 cm up: has dropped 1 cm after %.3f s\n", t);
  }
  // 3. A top cube overhanging its support's edge by e: time to move 1 cm (auto-disable off).
  for (double e : {0.0001, 0.001, 0.005, 0.02})
    std::printf("top cube, centre %.1f mm beyond its support's edge: moves 1 cm after %.3f s (auto-disable off)\n",
                e * 1000, timeToMove(e, 0.01, false));
  // 4. Auto-disable with ODE's defaults freezes the same overhanging cube.
  for (double e : {0.0001, 0.001, 0.005})
  {
    double t = timeToMove(e, 0.01, true);
    std::printf("same with ODE default auto-disable, e = %.1f mm: %s %.3f s\n", e * 1000,
                t < 0 ? "never moves 1 cm in 3 s" : "moves 1 cm after", t);
  }
  // 5. A zero quaternion aborts the process (debug checks).
  std::fflush(stdout);
  pid_t pid = fork();
  if (pid == 0)
  {
    Sim sim(false);
    dBodyID b = sim.cube(0, 0, 0.1);
    dQuaternion q = {0, 0, 0, 0};
    dBodySetQuaternion(b, q);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  std::printf("dBodySetQuaternion with a zero quaternion: %s (signal %d)\n",
              WIFSIGNALED(status) ? "process killed" : "returned", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  // 6. Determinism: a reused world, reset, with and without dSpaceClean before reseeding.
  for (int clean = 0; clean < 2; ++clean)
  {
    Sim sim(false);
    for (int k = 0; k < 10; ++k)
      sim.cube(0.003 * (k % 3), 0.002 * (k % 2), 0.1 + 0.2 * k);
    auto run = [&](bool disturb)
    {
      if (disturb)
        for (int k = 9; k >= 0; --k)
          dGeomSetPosition(sim.geoms[k], 5, 5, 5);  // move in another order
      if (clean)
        dSpaceClean(sim.s);
      for (int k = 0; k < 10; ++k)
      {
        dBodySetPosition(sim.bodies[k], 0.003 * (k % 3), 0.002 * (k % 2), 0.1 + 0.2 * k);
        dBodySetLinearVel(sim.bodies[k], 0, 0, 0);
        dBodySetAngularVel(sim.bodies[k], 0, 0, 0);
        dQuaternion q = {1, 0, 0, 0};
        dBodySetQuaternion(sim.bodies[k], q);
      }
      dRandSetSeed(7);
      for (int s = 0; s < 500; ++s)
        sim.step();
      std::vector<double> out;
      for (dBodyID b : sim.bodies)
        for (int a = 0; a < 3; ++a)
          out.push_back(dBodyGetPosition(b)[a]);
      return out;
    };
    std::vector<double> first = run(false), second = run(true);
    double worst = 0;
    for (size_t k = 0; k < first.size(); ++k)
      worst = std::fmax(worst, std::fabs(first[k] - second[k]));
    std::printf("10-cube tower, reused world reset and reseeded %s dSpaceClean: largest difference %.3g m\n",
                clean ? "with" : "without", worst);
  }
  // 7. Cost of one step, QuickStep against WorldStep: the 3-cube pyramid and a 10-box pyramid
  // (4-3-2-1 rows of 20 cm cubes, 2 mm gaps), 500 steps after 100 to settle the contacts.
  for (int rows : {2, 4})
  {
    for (int quick = 1; quick >= 0; --quick)
    {
      Sim sim(false);
      for (int r = 0; r < rows; ++r)
        for (int k = 0; k < rows - r; ++k)
          sim.cube(-0.101 * (rows - r - 1) + 0.202 * k, 0, 0.1 + 0.2 * r);
      dRandSetSeed(0);
      for (int k = 0; k < 100; ++k)
        sim.step(0.002, quick);
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 500; ++k)
        sim.step(0.002, quick);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 500;
      std::printf("%zu-cube pyramid: %s %.0f us per 2 ms step\n", sim.bodies.size(), quick ? "QuickStep" : "WorldStep",
                  us);
    }
  }
  // 8. Step size and solver against the verdict: 300 random stacks of three 20 cm cubes (each
  // shifted by up to 6 cm in x and y on the one below, resting contacts), settled 0.5 s;
  // unstable when a cube moves more than 2 cm.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> shift(-0.06, 0.06);
  int differ_step = 0, differ_solver = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t)
  {
    double x[3], y[3];
    x[0] = y[0] = 0;
    for (int k = 1; k < 3; ++k)
    {
      x[k] = x[k - 1] + shift(rng);
      y[k] = y[k - 1] + shift(rng);
    }
    auto unstable = [&](double dt, bool quick)
    {
      Sim sim(false);
      for (int k = 0; k < 3; ++k)
        sim.cube(x[k], y[k], 0.1 + 0.2 * k);
      dRandSetSeed(0);
      for (int k = 0; k < static_cast<int>(std::lround(0.5 / dt)); ++k)
        sim.step(dt, quick);
      for (int k = 0; k < 3; ++k)
      {
        const double p0[3] = {x[k], y[k], 0.1 + 0.2 * k};
        if (dist(sim.bodies[k], p0) > 0.02)
          return true;
      }
      return false;
    };
    const bool quick_1ms = unstable(0.001, true);
    differ_step += quick_1ms != unstable(0.005, true) ? 1 : 0;
    differ_solver += quick_1ms != unstable(0.001, false) ? 1 : 0;
  }
  std::printf(
      "%d random 3-cube stacks: QuickStep 1 ms vs 5 ms steps differ on %d verdicts; QuickStep vs WorldStep at 1 ms on "
      "%d\n",
      trials, differ_step, differ_solver);
  return 0;
}
