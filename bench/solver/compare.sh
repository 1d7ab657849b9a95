#!/usr/bin/env bash
# SPlisHSPlasH 2.19 (pip install pysplishsplash) and sphSolve on the same 3D dam break with
# the same method, back to back, same thread count and simulated time; prints, for each,
# wall time per simulated second, steps, mean iterations, peak memory, and the ratio.
#
#   bench/solver/compare.sh BUILD_DIR [THREADS=2] [SIMULATED_SECONDS=0.1] [METHOD=WCSPH] [N=37]
#
# METHOD: WCSPH (our SESPH), DFSPH, IISPH, PCISPH, PBF, or DFSPH_volmap (the peer's volume-map
# walls; ours still runs DFSPH with boundary particles). N: 37 (50,653 fluid particles) or 63
# (250,047). PEER=0 skips SPlisHSPlasH, OURS=0 skips sphSolve. TENSION=GAMMA adds Akinci
# et al. 2013's surface tension with that coefficient to both (the peer's
# surfaceTensionMethod 2, our akinci2013 model), to measure what the model costs a step.
# MODEL="type pairwise; sigma 0.0728;" adds that fluid model of ours (the peer has no
# counterpart: run it with PEER=0). SOURCES=1 adds a nozzle pouring down from (1 2 0) (a
# disc of 0.1 m at 2 m/s) to both, and to ours a sink over the far end of the floor (the
# peer has none), to measure what emitting and deleting cost a step (our `sources` line).
# BODY=1 adds to ours a crate of 500 kg/m^3, 0.3 x 0.2 x 0.3 m, on the floor in the surge's
# path, moved by the water and Bullet (our `rigidBodies` line; the peer's dynamic bodies
# need its PositionBasedDynamics build, which the pip wheel lacks: run it with PEER=0).
set -euo pipefail
build=$(cd "$1" && pwd)
threads=${2:-2}
seconds=${3:-0.1}
method=${4:-WCSPH}
n=${5:-37}
scale=$([ "$n" = 63 ] && echo 250k || echo 50k)
here=$(cd "$(dirname "$0")" && pwd)
shared=$(cd "$here/../../../shared/bench" && pwd)
work=$(mktemp -d /tmp/benchSolver.XXXXXX)
trap 'rm -rf "$work"' EXIT
ours_method=${method%_volmap}
scene=dambreak_${scale}_${method}
[ "$method" = "${method%_volmap}" ] && scene=${scene}_akinci

if [ "${PEER:-1}" = 1 ]; then
    # The peer writes its boundary sampling cache next to the scene: work on a copy.
    cp -r "$shared/splishsplash" "$work/"
    if [ -n "${TENSION:-}" ]; then
        python3 - "$work/splishsplash/scenes/$scene.json" "$TENSION" <<'PY'
import json, sys
path, gamma = sys.argv[1], float(sys.argv[2])
scene = json.load(open(path))
for m in scene["Materials"]:
    m["surfaceTensionMethod"] = 2  # the registry's order: None, Becker 2007, Akinci 2013
    m["surfaceTension"] = gamma
json.dump(scene, open(path, "w"), indent=2)
PY
    fi
    if [ "${SOURCES:-0}" = 1 ]; then
        # The same nozzle: a circle of 8 particles across (0.21 m) at (1 2 0) emitting
        # down (the peer emits along its local x: turned by -90 degrees about z) at 2 m/s.
        # The peer has no sink region (only its reuse box for emitted particles).
        python3 - "$work/splishsplash/scenes/$scene.json" <<'PY'
import json, math, sys
path = sys.argv[1]
scene = json.load(open(path))
scene["Emitters"] = [{"width": 8, "translation": [1, 2, 0], "rotationAxis": [0, 0, 1],
                      "rotationAngle": -math.pi / 2, "velocity": 2, "type": 1}]
for m in scene["Materials"]:
    m["maxEmitterParticles"] = 10000
    m["emitterReuseParticles"] = False
json.dump(scene, open(path, "w"), indent=2)
PY
    fi
    echo "== SPlisHSPlasH $scene, $threads threads, $seconds s simulated"
    ( cd "$work" && /usr/bin/time -f "peer wall %e s, cpu %U s, peak %M kB" \
      env LD_PRELOAD=/usr/lib/x86_64-linux-gnu/libGLdispatch.so.0 OMP_NUM_THREADS="$threads" \
      python3 -c "
import os, time, pysplishsplash as sph
b = sph.Exec.SimulatorBase()
b.init(['x', '--no-gui', '--no-initial-pause', '--stopAt', '$seconds', '--output-dir',
        '$work/out', os.path.abspath('splishsplash/scenes/$scene.json')], 'b')
b.initSimulation()
t0 = time.time(); b.runSimulation(); print('peer loop %.3f s' % (time.time() - t0))
try:
    print('peer active particles %d' % sph.Simulation.getCurrent().getFluidModel(0).numActiveParticles())
except Exception as e:
    print('peer active particles unknown (%s)' % e)
b.cleanup()" ) > "$work/peer.log" 2>&1
    grep -E "Number of (fluid|boundary) particles|peer wall|peer loop|peer active" "$work/peer.log" || true
fi

if [ "${OURS:-1}" = 1 ]; then
    echo "== sphSolve $ours_method, N = $n, $threads threads, $seconds s simulated"
    python3 "$here/makeCase.py" "$work/ours" "$seconds" "$ours_method" "$n"
    if [ "${SOURCES:-0}" = 1 ]; then
        cat >> "$work/ours/system/sphSolution" <<'EOF'
emitters { nozzle { type disc; centre (1 2 0); direction (0 -1 0); radius 0.1; speed 2; } }
sinks { end { type box; min (1.7 0 -1); max (3 0.4 1); } }
EOF
    fi
    if [ "${BODY:-0}" = 1 ]; then
        python3 - "$work/ours/system/sampleDict" <<'PY'
import sys
path = sys.argv[1]
text = open(path).read()
crate = ("crate { type box; min (0.5 0.01 -0.15); max (0.8 0.21 0.15); "
         "motion { type rigidBody; density 500; } }")
text = text.replace("inverted true; } }", "inverted true; } " + crate + " }")
assert crate in text, "bench/solver/makeCase.py's boundaries line changed"
open(path, "w").write(text)
PY
    fi
    "$build/bin/sphSample" -case "$work/ours" > "$work/ours/log.sphSample" 2>&1
    grep -E "particles" "$work/ours/log.sphSample" | head -3
    /usr/bin/time -f "ours wall %e s, cpu %U s, peak %M kB" \
      "$build/bin/sphSolve" -case "$work/ours" -threads "$threads" > "$work/ours/log.sphSolve" 2>&1 || true
    tail -1 "$work/ours/log.sphSolve"
    grep -E "^ +(solve|checks|sources|rigidBodies) |^Source |^Body " "$work/ours/log.sphSolve" || true
fi

python3 - "$work" "$seconds" <<'PY'
import os, re, sys
work, seconds = sys.argv[1], float(sys.argv[2])
res = {}
if os.path.exists(work + "/peer.log"):
    peer = open(work + "/peer.log").read()
    def num(pattern, default=float("nan")):
        m = re.search(pattern, peer)
        return float(m.group(1)) if m else default
    step = num(r"Average time: SimStep: ([\d.e+-]+) ms")
    steps = num(r"Time sum: SimStep: ([\d.e+-]+) ms") / step
    iters = num(r"Average number: \w+ - iterations: ([\d.e+-]+)")
    iters_v = num(r"Average number: \w+ - iterationsV: ([\d.e+-]+)")
    # The sum of its SimStep timers, as ours is the sum of our steps' wall times: its
    # runSimulation() also builds the volume maps and sampling caches before the first step.
    stepping = num(r"Time sum: SimStep: ([\d.e+-]+) ms") / 1e3
    print("SPlisHSPlasH: runSimulation %.1f s, of which steps %.1f s"
          % (num(r"peer loop ([\d.]+) s"), stepping))
    res["SPlisHSPlasH"] = (stepping / seconds, steps, iters, iters_v, float("nan"),
                           num(r"peak (\d+) kB") / 1024, step)
    print("SPlisHSPlasH: search %.1f ms of a %.1f ms step"
          % (num(r"Average time: neighborhood_search: ([\d.e+-]+) ms"), step))
info = work + "/ours/postProcessing/sphSolve/0/solverInfo.dat"
if os.path.exists(info):
    lines = open(info).read().splitlines()
    cols = lines[0].lstrip("# ").split()
    rows = [dict(zip(cols, map(float, l.split()))) for l in lines if not l.startswith("#")]
    mean = lambda k: sum(r[k] for r in rows) / len(rows)
    log = open(work + "/ours/log.sphSolve").read()
    peak = float(re.search(r"peak (\d+) kB", log).group(1)) / 1024
    wall = sum(r["wallTime"] for r in rows)
    res["sphSolve"] = (wall / seconds, len(rows), mean("iterations"), float("nan"),
                       mean("avgDensityError"), peak, 1e3 * wall / len(rows))
    print("sphSolve: search %.1f ms of a %.1f ms step"
          % (1e3 * mean("neighbourSearch"), 1e3 * wall / len(rows)))
print("%-13s %14s %7s %7s %8s %11s %9s %9s" % ("", "wall s/sim s", "steps", "iters", "itersV",
                                              "avg err %", "peak MB", "ms/step"))
for name, r in res.items():
    print("%-13s %14.1f %7d %7.2f %8.2f %11.4f %9.0f %9.2f" % ((name,) + r))
if len(res) == 2:
    print("ratio SPlisHSPlasH / sphSolve, wall per simulated second: %.2f"
          % (res["SPlisHSPlasH"][0] / res["sphSolve"][0]))
PY
