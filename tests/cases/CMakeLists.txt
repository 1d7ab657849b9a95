# Script tests: whole applications on small cases, checked with the tools users open the
# results in. Each add_test is self-contained.

find_program(SPINDRIFT_PYTHON3 NAMES python3)

# spindrift_script_test(NAME TIMEOUT TARGET...): tests/cases/NAME.py run with the bin and
# source directories, when python3 and every TARGET (the applications it runs) are built.
# The timeout doubles as ctest's COST, so that on a clean checkout (no recorded timings) the
# long scripts start first and the short tests fill the other cores beside them.
function(spindrift_script_test name timeout)
  if(NOT SPINDRIFT_PYTHON3)
    return()
  endif()
  foreach(target ${ARGN})
    if(NOT TARGET ${target})
      return()
    endif()
  endforeach()
  add_test(NAME ${name}
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} COST ${timeout})
endfunction()

# sphToVTK output read by ParaView's own readers (pvpython) and by meshio; skipped (77)
# when pvpython is not installed.
if(TARGET sphToVTK AND SPINDRIFT_PYTHON3)
  add_test(NAME paraviewRead
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/paraviewRead.py
                   $<TARGET_FILE:sphToVTK>)
  set_tests_properties(paraviewRead PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS interop)
endif()

# Command-line behaviour of sphListTimes (-time, -latestTime, -rm, -withZero) and sphToVTK
# (-fields, series, error messages).
if(TARGET sphListTimes AND TARGET sphToVTK AND SPINDRIFT_PYTHON3)
  add_test(NAME ioUtilities
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ioUtilities.py
                   ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(ioUtilities PROPERTIES TIMEOUT 60)
endif()

# OpenFOAM's foamDictionary reads every dictionary in etc/ and tutorials/ (and the valid
# dictionary corpus) as sphDictionary does, and reads what sphDictionary -set rewrites;
# skipped (77) when foamDictionary is not installed.
if(TARGET sphDictionary)
  add_test(NAME foamDictionary
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/foamDictionary.sh $<TARGET_FILE:sphDictionary>
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(foamDictionary PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS interop)
endif()

# sphSample on small cases made from etc/sampleDict: what it writes (counts, ascii and binary
# per writeFormat, a case sphToVTK converts), and that each kind of bad input is one clear
# error naming the dictionary entry and writes nothing.
find_program(SPINDRIFT_PYTHON3 NAMES python3)
spindrift_script_test(sphSample 120 sphSample)

# sphRender on a small case made by the script: PNGs decoded by Pillow (the system python's;
# skipped, 77, without it), -view/-latestTime, missing-input and renderDict errors.
find_program(SPINDRIFT_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(TARGET sphRender AND SPINDRIFT_SYSTEM_PYTHON3)
  add_test(NAME sphRenderCase
           COMMAND ${SPINDRIFT_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sphRender.py
                   $<TARGET_FILE:sphRender>)
  set_tests_properties(sphRenderCase PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# sphSolve on the dam break of etc/sampleDict at 0.1 m (sampled by sphSample, with
# etc/sphSchemes and etc/sphSolution): per-step log and solverInfo.dat, SIGINT/SIGTERM write
# the current time and exit 0, restart from it, a controlDict edit while running, bad input.
spindrift_script_test(sphSolve 180 sphSolve sphSample)

# sphSurface on a small case made by the script (from etc/surfaceDict): -latestTime and all
# times, binary PLY read back and checked closed and oriented, OBJ, the .vdb's grids and
# classes as OpenVDB's vdb_print lists them, the per-time log line, and a
# surfaceDict typo as one error that writes nothing.
if(TARGET sphSurface AND SPINDRIFT_PYTHON3)
  add_test(NAME sphSurfaceCase
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sphSurface.py
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(sphSurfaceCase PROPERTIES TIMEOUT 120)
endif()

# sphToVTK turns <time>/surface/*.ply meshes (written here by python struct) into polygon
# .vtp/.vtk/.pvd, read back by ParaView's readers and meshio; skipped (77) without pvpython.
if(TARGET sphToVTK AND SPINDRIFT_PYTHON3)
  add_test(NAME sphToVTKSurface
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sphToVTKSurface.py
                   $<TARGET_FILE:sphToVTK>)
  set_tests_properties(sphToVTKSurface PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS interop)
endif()

# tutorials/damBreakMartinMoyce by its own Allrun in a temporary copy at a/12, to T = 3.7:
# Z(0) = 1, the front only advances, and within 12% of Martin & Moyce (1952) at every
# experimental T <= 3.5 (the bound is defended in the script).
spindrift_script_test(damBreakMartinMoyce 300 sphSample sphSolve sphFront sphDictionary)

# The waveTank tutorial at 1.6x its spacing, cut to 1.2 s, in a temporary directory:
# its own Allrun (sphSample to sphRender and sphToVTK, small frames); a frame and a VTK
# series entry per time, spray, foam and bubbles all appear, and
# postProcessing/sphFoam/foamInfo.dat agrees with every <t>/whitewater written.
if(TARGET sphSample AND TARGET sphSolve AND TARGET sphSurface AND TARGET sphFoam
   AND TARGET sphRender AND TARGET sphToVTK AND SPINDRIFT_PYTHON3)
  add_test(NAME waveTank
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/waveTank.py
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(waveTank PROPERTIES TIMEOUT 180 LABELS tutorial)
endif()

# A position of inf, nan or 1e30 (ascii and binary) in a time folder: sphSolve, sphSurface,
# sphFoam, sphToVTK and sphRender each refuse it in one line naming the file and particle,
# exit status 1, never a signal (issue 16).
spindrift_script_test(hostilePositions 120 sphSample sphSolve sphSurface sphFoam sphRender
                      sphToVTK)

# Control bytes and bytes that are not UTF-8 in a dictionary key reach no terminal raw: each
# application's one error line spells them as \xNN (issue 16).
spindrift_script_test(hostileBytes 120 sphSample sphSolve sphSurface sphFoam sphRender)

# Numbers that parse but mean nothing for their key (non-finite, outside the key's range, an
# end before the start, 4e7 time folders) are one error line with file:line, key, range
# and value, for every application (issue 16).
spindrift_script_test(hostileValues 180 sphSample sphSolve sphSurface sphFoam sphRender)

# The damBreak tutorial's Allrun (make demo) cut to 0.16 s in a copy, sample to rendered
# PNGs and VTK/, and every .pvd series it writes opened with ParaView's PVDReader: every
# point and array at every time against the case's field files and meshes (issue 14: the
# series must open whatever libexpat1 the machine has); skipped (77) without pvpython.
if(TARGET sphSample AND TARGET sphSolve AND TARGET sphSurface AND TARGET sphFoam
   AND TARGET sphRender AND TARGET sphToVTK AND TARGET sphDictionary AND SPINDRIFT_PYTHON3)
  add_test(NAME damBreakParaView
           COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/damBreakParaView.py
                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(damBreakParaView PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                       LABELS "interop;tutorial")
endif()

# lib/CMakeLists.txt's module links against lib/'s includes: everything used is linked,
# nothing linked is unused.
if(SPINDRIFT_PYTHON3)
  add_test(NAME moduleLinks COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/moduleLinks.py
                                    ${CMAKE_SOURCE_DIR})
  set_tests_properties(moduleLinks PROPERTIES TIMEOUT 30)
endif()

# docs/reference.md is what the Usage tables of lib/'s headers say (docs/reference.py
# writes it; this fails with the diff when a header changed and the page was not rewritten).
if(SPINDRIFT_PYTHON3)
  add_test(NAME referenceDocs COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_SOURCE_DIR}/docs/reference.py
                                      --check ${CMAKE_SOURCE_DIR})
  set_tests_properties(referenceDocs PROPERTIES TIMEOUT 30)
endif()

# A tank filled to its walls (box, cylinder, sphere, mesh) under each pressure solver: the
# default gap and lattice phase give a quiet start, with no leak and no blow-up; a smaller
# gap that crowds the walls is a warning.
spindrift_script_test(filledTank 180 sphSample sphSolve)

# Surface tension and adhesion (akinci2013, issue 17): a cube without gravity becomes a
# sphere under every pressure solver (sphericity of sphSurface's mesh), and a drop on a
# plate spreads wider as adhesion rises. About 75 s.
spindrift_script_test(surfaceTension 400 sphSample sphSolve sphSurface)

# Phases of their own density and viscosity (issue 17): layers at density ratios 2 and 10
# at rest, a rising light sphere, DFSPH's refusal of density ratios, two viscosities in one
# run. About 75 s.
spindrift_script_test(twoPhases 400 sphSample sphSolve)

# The twoFluids tutorial (issue 17) by its own Allrun in a temporary copy at 1.25 times its
# spacing, to 1.6 s: frames and VTK for every time, the kick sloshes the layers, the oil
# stays on top, each phase keeps its volume, the frames show both phases' colours.
spindrift_script_test(twoFluids 300 sphSample sphSolve sphRender sphToVTK)

# Two-way air bubbles (issue 17): a column of bubbles scattered through water by sphSample's
# `fraction` rises at the model's riseSpeed through the water, lifts the surface above it,
# bursts, and the level falls back by the bubbles' volume; DFSPH refuses. About 65 s.
spindrift_script_test(bubbles 400 sphSample sphSolve)

# The bubbleColumn tutorial (issue 17) by its own Allrun in a temporary copy, to 1 s:
# frames and VTK for every time, the plume lifts the surface, every bubble bursts (the
# particle count falls by their number), the frames show them rising and then none.
spindrift_script_test(bubbleColumn 300 sphSample sphSolve sphRender sphToVTK)

# The fountain tutorial (issue 18) by its own Allrun in a temporary copy, to 2 s: the
# nozzle emits rate x time within half a particle, ids stay unique and fresh, the overflow
# keeps the level, every tool (and ParaView) follows the changing count; a restart across
# emission and removal gives the same bytes; every solver emits; bad input is refused.
# About 90 s.
spindrift_script_test(fountain 400 sphSample sphSolve sphSurface sphFoam sphRender sphToVTK)

# The shipWake tutorial (issue 18) by its own Allrun in a temporary copy, its basin cut to
# 1.6 m, to 1 s: the hull's particles follow its motion, no fluid inside it, a bow wave
# above the water beside it, whitewater along its track. About 50 s.
spindrift_script_test(shipWake 300 sphSample sphSolve sphSurface sphFoam sphRender sphToVTK)

# Laplace's pressure jump of a resting drop of 10 spacings' radius under the pairwise
# surface tension (issue 17), held for 0.45 s. About 80 s.
spindrift_script_test(laplacePressure 600 sphSample sphSolve)

# Writers and readers of one case at once (issue 16), each on a 1000-particle dam break:
# - concurrentWriters: sphSolve with purgeWrite 2 writing every step while sphSurface,
#   sphFoam, sphRender and sphToVTK loop over the case (no reader fails, no folder without
#   its fluid, no staging left); a second sphSolve on a running case refuses in one line
#   naming the holder.
# - killedWriters: SIGKILL of sphSolve after delays, mid-write (0 to 7 files staged) and
#   mid-purge, and of sphSurface and sphFoam mid-write: every time folder left is whole and
#   read by sphToVTK; the restart takes the stale lock over with one warning.
# - diskFull: RLIMIT_FSIZE (unprivileged) makes sphSolve's and sphSurface's writes fail:
#   one error line naming the file, nothing half-written; and, where root may mount in a
#   private namespace, sphSolve filling a small tmpfs (said when not run).
if(TARGET sphSample AND TARGET sphSolve AND TARGET sphSurface AND TARGET sphFoam
   AND TARGET sphRender AND TARGET sphToVTK AND SPINDRIFT_PYTHON3)
  foreach(script concurrentWriters killedWriters diskFull)
    add_test(NAME ${script}
             COMMAND ${SPINDRIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py
                     ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
    set_tests_properties(${script} PROPERTIES TIMEOUT 180)
  endforeach()
endif()

# Two-way rigid bodies (issue 18): a crate thrown into a ball of water in zero gravity
# hands it its momentum without making or losing any.
spindrift_script_test(rigidMomentum 120 sphSample sphSolve)

# Floating crates of 250 and 750 kg/m^3 placed at their draughts stay near them
# (Archimedes; issue 18). About 60 s.
spindrift_script_test(rigidFloating 300 sphSample sphSolve)

# The floatingBox tutorial (issue 18) by its own Allrun in a temporary copy, to 1 s: the
# bodies' particles follow their written poses, no water inside them, the crates float in
# the order of their densities, the heavy ball lies on the floor. About 90 s.
spindrift_script_test(floatingBox 400 sphSample sphSolve sphSurface sphRender sphToVTK)
