#!/usr/bin/env python3
"""Writes the Spindrift case of SPlisHSPlasH's 3D dam break (Akinci boundaries):
particle radius r = 1/76 m (37^3 fluid particles) or 1/128 m (63^3), fluid spacing 2r, a
1 m block at x from -1.95, y from 0.05, centred in z, in the closed 4 x 3 x 1.5 m tank;
rest density 1000, viscosity 0.01.

- WCSPH: Tait stiffness 5e5 with exponent 7, and SPlisHSPlasH's fixed step of the 50k scene
  (cflMaxTimeStepSize 1.7792721152179295e-4 s, which its CFL never undercuts there).
- DFSPH, IISPH, PCISPH, PBF: the scenes' CFL factor 1.0 (SPlisHSPlasH's step is
  cflFactor * 0.4 * 2r / |v|max, our `cfl` lambda with d = 2r is therefore 0.4), dt at most
  5 ms, average density error 0.1 %, at least 2 and at most 100 iterations; DFSPH also
  solves for a divergence-free velocity to 0.1 % (its maxErrorV).

Usage: makeCase.py CASEDIR ENDTIME [METHOD=WCSPH] [N=37]
"""
import os
import sys

case, end_time = sys.argv[1], sys.argv[2]
method = sys.argv[3] if len(sys.argv) > 3 else "WCSPH"
n = int(sys.argv[4]) if len(sys.argv) > 4 else 37
r = {37: 1 / 76, 63: 1 / 128}[n]
d = 2 * r
lo = (-1.95 + d / 2, 0.05 + d / 2, -0.5 + d / 2)   # sphSample fills cell centres
hi = tuple(v + n * d for v in lo)

iterative = "maxDensityError 0.1; errorNorm average; minIterations 2; maxIterations 100;"
solutions = {
    "WCSPH": "pressureSolver { type SESPH; splitting off; "
             "equationOfState { type tait; k 5e5; gamma 7; } }\ntimeStep { type fixed; }",
    "DFSPH": "pressureSolver { type DFSPH; " + iterative +
             " divergenceFree on; maxDivergenceError 0.1; maxIterationsV 100; }",
    "IISPH": "pressureSolver { type IISPH; " + iterative + " omega 0.5; }",
    "PCISPH": "pressureSolver { type PCISPH; " + iterative + " }",
    "PBF": "pressureSolver { type PBF; " + iterative + " }",
}
solution = solutions[method]
first_dt = 1.7792721152179295e-4   # WCSPH: the fixed step; else the scenes' first step
if method != "WCSPH":
    first_dt = 0.001
    solution += "\ntimeStep { type cfl; cfl 0.4; maxDeltaT 0.005; }"


def header(obj, cls="dictionary"):
    return ("FoamFile { version 2.0; format ascii; class %s; object %s; }\n" % (cls, obj))


files = {
    "system/sampleDict": header("sampleDict") + f"""
particleSpacing {d!r};
domain {{ min (-2 0 -0.75); max (2 3 0.75); }}
fluid {{ column {{ type box; min ({lo[0]!r} {lo[1]!r} {lo[2]!r}); max ({hi[0]!r} {hi[1]!r} {hi[2]!r}); }} }}
boundaries {{ tank {{ type box; min (-2 0 -0.75); max (2 3 0.75); inverted true; }} }}
""",
    "system/controlDict": header("controlDict") + f"""
application sphSolve; startFrom latestTime; endTime {end_time}; deltaT {first_dt!r};
writeControl adjustableRunTime; writeInterval 10; writeFormat binary; runTimeModifiable false;
""",
    "system/sphSchemes": header("sphSchemes") + """
kernel { type cubicSpline; }                      // support 4r = 2d (SPlisHSPlasH's)
neighbourSearch { type compactHashing; sortInterval 100; }
boundary { type akinci2012; viscosity 0; }        // no wall friction, as the scene
viscosity { type laplacian; }
""" + (f"models {{ tension {{ type akinci2013; gamma {os.environ['TENSION']}; }} }}\n"
       if os.environ.get("TENSION") else "")
      + (f"models {{ extra {{ {os.environ['MODEL']} }} }}\n" if os.environ.get("MODEL") else ""),
    "system/sphSolution": header("sphSolution") + solution + "\n",
    "constant/fluidProperties": header("fluidProperties") +
    "phases (water); water { rho0 1000; nu 0.01; }\n",
    "constant/g": header("g", "uniformDimensionedVectorField") +
    "dimensions [0 1 -2 0 0 0 0]; value (0 -9.81 0);\n",
}
for name, text in files.items():
    path = os.path.join(case, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
