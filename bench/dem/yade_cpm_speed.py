# SPDX-License-Identifier: GPL-3.0-or-later
# YADE's concrete model (CPM) on a packing that bench_dem_speed exported, timed as bench_dem_speed
# times tomodem: interaction updates per second = real interactions x steps / wall seconds over
# `steps` steps after a warm-up, the links created in the first step with the same interaction
# radius as tomodem's lambda_coh (lambda (R_a + R_b) >= D), then uniaxial compression between
# clamped end layers (UniaxialStrainer). Run by the benchmark as
#   yade -j THREADS -n -x yade_cpm_speed.py PACKING.txt LAMBDA STEPS WARMUP E KS_KN T DUCTILITY PHI_DEG
# and prints one line: "yade_cpm interactions=N steps=S seconds=W updates_per_second=U".
import sys
import time

from yade import O, ymport
from yade.wrapper import (
    Bo1_Sphere_Aabb,
    CpmMat,
    ForceResetter,
    Ig2_Sphere_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    Ip2_CpmMat_CpmMat_CpmPhys,
    Law2_ScGeom_CpmPhys_Cpm,
    NewtonIntegrator,
    UniaxialStrainer,
)
from yade import utils

packing, lam, steps, warmup = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
young, ks_kn, tensile, ductility, phi = (float(a) for a in sys.argv[5:10])

mat = O.materials.append(
    CpmMat(
        young=young,
        poisson=ks_kn,  # CPM's "poisson" is K_S/K_N
        frictionAngle=phi * 3.141592653589793 / 180,
        sigmaT=tensile,
        epsCrackOnset=tensile / young,
        relDuctility=ductility,  # u_r / u_e
        density=2250,
    )
)
O.bodies.append(ymport.text(packing, material=mat))

# Links are the interactions found in the first step with the enlarged radius.
bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=lam, label="bo1")
ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=lam, label="ig2")
O.engines = [
    ForceResetter(),
    InsertionSortCollider([bo1]),
    InteractionLoop([ig2], [Ip2_CpmMat_CpmMat_CpmPhys()], [Law2_ScGeom_CpmPhys_Cpm()]),
    NewtonIntegrator(damping=0.8),
    UniaxialStrainer(
        strainRate=-20,
        axis=2,
        asymmetry=0,
        posIds=[],
        negIds=[],
        crossSectionArea=1,
        blockDisplacements=False,
        blockRotations=False,
        setSpeeds=True,
        label="strainer",
    ),
]
# The end layers: the spheres within one largest diameter of the low and high z faces.
zs = [b.state.pos[2] for b in O.bodies]
rmax = max(b.shape.radius for b in O.bodies)
lo, hi = min(zs), max(zs)
strainer = O.engines[-1]
strainer.negIds = [b.id for b in O.bodies if b.state.pos[2] < lo + 2 * rmax]
strainer.posIds = [b.id for b in O.bodies if b.state.pos[2] > hi - 2 * rmax]
strainer.crossSectionArea = 1.0
O.dt = 0.8 * utils.PWaveTimeStep()
O.step()
bo1.aabbEnlargeFactor = 1.0
ig2.interactionDetectionFactor = 1.0
O.run(warmup, True)
start = time.time()
O.run(steps, True)
seconds = time.time() - start
n = O.interactions.countReal()
print(
    "yade_cpm interactions=%d steps=%d seconds=%.6g updates_per_second=%.6g"
    % (n, steps, seconds, n * steps / seconds),
    flush=True,
)
