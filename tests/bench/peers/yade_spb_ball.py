# Yade 2023.02a on bpmcal's SPB benchmark case (b): the 40 mm ball of data/bench/spb_ball_40mm.xyzr,
# every touching pair bonded (CohFrictMat: bond radius = the smaller sphere radius, 36 MPa normal /
# 24 MPa shear cohesion), thesis Table 6 rock (2630 kg/m3, E = 2 G (1 + nu) = 1.504e9 Pa), plates
# closing at 0.05 m/s. Runs STEPS time steps at the time step bpmcal uses for this case (DT) and
# prints particle-steps per second of the time stepping alone (the same figure `bpmcal bench spb`
# prints). Run by run_yade_spb_ball.sh; environment: BALL (path), STEPS, DT.
import math
import os
import time

from yade import O, utils
from yade.wrapper import (CohFrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
                          Bo1_Box_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom6D,
                          Ig2_Box_Sphere_ScGeom6D, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator)

ball = os.environ["BALL"]
steps = int(os.environ.get("STEPS", "20000"))
dt = float(os.environ.get("DT", "3.18e-7"))

young = 2.0 * 5.571e8 * (1.0 + 0.35)
rock = O.materials.append(CohFrictMat(young=young, poisson=0.35, density=2630.0,
                                      frictionAngle=math.atan(0.5), isCohesive=True,
                                      normalCohesion=36e6, shearCohesion=24e6,
                                      momentRotationLaw=True, label="rock"))
steel = O.materials.append(CohFrictMat(young=2.0 * 7e10 * 1.3, poisson=0.3, density=7800.0,
                                       frictionAngle=math.atan(0.7), isCohesive=False,
                                       label="steel"))
zmin, zmax = 1e9, -1e9
with open(ball) as f:
    for line in f:
        p = line.split()
        if len(p) < 4:
            continue
        x, y, z, r = map(float, p[:4])
        O.bodies.append(utils.sphere((x, y, z), r, material=rock))
        zmin, zmax = min(zmin, z - r), max(zmax, z + r)
n = len(O.bodies)
half = 0.03
bottom = O.bodies.append(utils.box((0, 0, zmin - 0.001), (half, half, 0.001), fixed=True, material=steel))
top = O.bodies.append(utils.box((0, 0, zmax + 0.001), (half, half, 0.001), fixed=True, material=steel))
O.bodies[top].state.vel = (0, 0, -0.05)

# bonds between touching pairs: detection up to 1 % beyond touching on the first step only
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.01, label="aabb"), Bo1_Box_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.01, label="ig2"),
                     Ig2_Box_Sphere_ScGeom6D()],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True,
                                                              setCohesionOnNewContacts=False,
                                                              label="ip2")],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                               always_use_moment_law=True)]),
    NewtonIntegrator(damping=0.0),
]
O.dt = dt
O.step()
aabb.aabbEnlargeFactor = -1
ig2.interactionDetectionFactor = -1
bonds = sum(1 for i in O.interactions if i.isReal and i.phys.cohesionBroken is False)
t0 = time.perf_counter()
O.run(steps, True)
wall = time.perf_counter() - t0
broken = bonds - sum(1 for i in O.interactions if i.isReal and hasattr(i.phys, "cohesionBroken")
                     and i.phys.cohesionBroken is False)
print("yade: %d spheres, %d bonds (%d broken), dt %.3g s, %d steps in %.3f s: %.4g particle-steps/s"
      % (n, bonds, broken, dt, steps, wall, n * steps / wall))
