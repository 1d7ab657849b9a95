# One GoogleTest binary per library module (tests/<module>/*_test.cpp mirrors lib/<module>),
# so a module's tests build without the others. CTest sees every TEST.
function(spindrift_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources OR NOT TARGET spindrift_${module})
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE spindrift_${module} ${ARGN} GTest::gtest_main
                        spindrift_warnings)
  target_include_directories(${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${module}_tests PRIVATE
    SPINDRIFT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SPINDRIFT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SPINDRIFT_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set(workdir ${CMAKE_CURRENT_BINARY_DIR}/work/${module})
  file(MAKE_DIRECTORY ${workdir})
  gtest_discover_tests(${module}_tests WORKING_DIRECTORY ${workdir} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(module core geometry sph models bodies solvers surface whitewater render)
  spindrift_tests(${module})
endforeach()

# The solver tests build their tanks' walls with sphSample's volume rule.
if(TARGET solvers_tests)
  target_link_libraries(solvers_tests PRIVATE spindrift_geometry)
endif()

# Script tests (tests/cases/*/Alltest, interop checks) register themselves here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cases/CMakeLists.txt)
  add_subdirectory(cases)
endif()
