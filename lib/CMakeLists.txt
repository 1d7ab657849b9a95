# One static library per module, its sources found by glob so that adding a concept is
# adding a file. `*_test.cpp` files live under tests/, never here. Each module links
# exactly the modules it includes (tests/cases/moduleLinks.py checks it): models and solvers
# reach sph through models, surface and render reach core through geometry.
function(spindrift_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_library(spindrift_${name} STATIC ${sources})
  add_library(spindrift::${name} ALIAS spindrift_${name})
  target_include_directories(spindrift_${name} PUBLIC ${CMAKE_SOURCE_DIR}/lib
                             ${CMAKE_BINARY_DIR}/generated)
  target_link_libraries(spindrift_${name} PUBLIC ${M_DEPS} PRIVATE spindrift_warnings)
endfunction()

spindrift_module(core DEPS Eigen3::Eigen TBB::tbb OpenMP::OpenMP_CXX)
spindrift_module(geometry DEPS spindrift_core OpenVDB::openvdb assimp::assimp embree
                 PkgConfig::FFTW3 ${FFTW3_THREADS_LIBRARY})
spindrift_module(sph DEPS spindrift_core)
spindrift_module(models DEPS spindrift_sph)
spindrift_module(bodies DEPS spindrift_geometry PkgConfig::BULLET)
spindrift_module(solvers DEPS spindrift_models spindrift_bodies SuiteSparse::SuiteSparse)
spindrift_module(surface DEPS spindrift_geometry OpenVDB::openvdb)
spindrift_module(whitewater DEPS spindrift_sph)
spindrift_module(render DEPS spindrift_geometry embree OpenVDB::openvdb PNG::PNG
                 PkgConfig::OPENEXR)
