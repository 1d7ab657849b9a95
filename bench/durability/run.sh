#!/bin/bash
# The cost of durable writes (fsync before and after each time folder's rename, issue 16):
# sphSolve on the damBreak tutorial at particleSpacing 0.027 (50,653 fluid particles),
# alternately with fsync (the default) and without (SPINDRIFT_FSYNC=0), 3 times each, in
# two write patterns: the tutorial's (writeInterval 0.04 s, endTime 0.12: 3 writes in
# ~560 steps) and a write every step (endTime 0.01: 47 writes). Prints one line per run:
# wall seconds, the log's total, and its `write` timer (seconds, calls).
#
# Usage: bench/durability/run.sh BINDIR [WORKDIR]
set -e
bin=$(cd "$1" && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
here=$(cd "$(dirname "$0")/../.." && pwd)
case=$work/damBreak50k
rm -rf "$case"
cp -r "$here/tutorials/damBreak" "$case"
cd "$case"
sed -i 's/^particleSpacing 0.05;/particleSpacing 0.027;/' system/sampleDict
"$bin/sphSample" -case . > log.sphSample
cp "$bin/sphSolve" "$work/sphSolve"  # one binary for every run, whatever is rebuilt meanwhile

measure() {  # LABEL ENDTIME WRITECONTROL WRITEINTERVAL
  sed -i "s/^endTime .*/endTime         $2;/; s/^writeControl .*/writeControl    $3;/;
          s/^writeInterval .*/writeInterval   $4;/" system/controlDict
  for rep in 1 2 3; do
    for mode in fsync nofsync; do
      find . -maxdepth 1 -name '[0-9]*' ! -name 0 -exec rm -rf {} +
      rm -rf postProcessing
      sync
      if [ $mode = nofsync ]; then export SPINDRIFT_FSYNC=0; else unset SPINDRIFT_FSYNC; fi
      log=$work/log.$1.$mode.$rep
      start=$(date +%s.%N)
      "$work/sphSolve" -case . -threads 2 > "$log" 2>&1
      stop=$(date +%s.%N)
      echo "$1 $mode rep$rep wall $(echo "$stop - $start" | bc)" \
           "total $(awk '$1=="total"{print $2}' "$log")" \
           "write $(awk '$1=="write"{print $2, $4}' "$log")"
    done
  done
}
measure everyStep 0.01 timeStep 1
measure tutorial 0.12 adjustableRunTime 0.04
