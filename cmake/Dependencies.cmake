# Every dependency is a Debian 12 package (`make deps`). A missing one stops the configure
# step with the hint below instead of a linker error later.
set(CMAKE_FIND_PACKAGE_PREFER_CONFIG ON)  # keep TBBConfig, not OpenVDB's FindTBB
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)

set(SPINDRIFT_DEPS_HINT "run `make deps` (installs the Debian packages listed in the Makefile)")

macro(spindrift_require what found)
  if(NOT ${found})
    message(FATAL_ERROR "Spindrift needs ${what}, which was not found: ${SPINDRIFT_DEPS_HINT}")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET)
spindrift_require("Eigen 3.4 (libeigen3-dev)" Eigen3_FOUND)
find_package(TBB QUIET)
spindrift_require("oneTBB (libtbb-dev)" TBB_FOUND)
find_package(OpenMP QUIET)
spindrift_require("OpenMP" OpenMP_CXX_FOUND)
find_package(embree 3.13 QUIET)
spindrift_require("Embree 3 (libembree-dev)" embree_FOUND)
find_package(Boost QUIET COMPONENTS iostreams)
spindrift_require("Boost iostreams (libboost-iostreams-dev, needed by OpenVDB)" Boost_FOUND)
find_package(OpenVDB QUIET)
spindrift_require("OpenVDB 10 (libopenvdb-dev)" OpenVDB_FOUND)
find_package(assimp 5.2 QUIET)
spindrift_require("assimp 5.2 (libassimp-dev)" assimp_FOUND)
find_package(GTest QUIET)
spindrift_require("GoogleTest (libgtest-dev)" GTest_FOUND)
find_package(PNG QUIET)
spindrift_require("libpng (libpng-dev)" PNG_FOUND)
find_package(PkgConfig QUIET)
spindrift_require("pkg-config" PKG_CONFIG_FOUND)
pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3 fftw3f)
spindrift_require("FFTW 3 (libfftw3-dev)" FFTW3_FOUND)
find_library(FFTW3_THREADS_LIBRARY fftw3_threads)
spindrift_require("FFTW 3 threads (libfftw3-dev)" FFTW3_THREADS_LIBRARY)
pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet)  # rigid-body contact (sphSolve)
spindrift_require("Bullet (libbullet-dev)" BULLET_FOUND)
pkg_check_modules(OPENEXR QUIET IMPORTED_TARGET OpenEXR)  # sphRender's `format exr`
spindrift_require("OpenEXR 3 (libopenexr-dev)" OPENEXR_FOUND)

# SuiteSparse 5.12 ships neither a CMake config nor a .pc file.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
spindrift_require("SuiteSparse (libsuitesparse-dev)" SUITESPARSE_INCLUDE_DIR)
foreach(lib cholmod umfpack spqr suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib})
  spindrift_require("SuiteSparse ${lib} (libsuitesparse-dev)" SUITESPARSE_${lib}_LIBRARY)
endforeach()
add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
target_include_directories(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_spqr_LIBRARY}
  ${SUITESPARSE_umfpack_LIBRARY} ${SUITESPARSE_cholmod_LIBRARY}
  ${SUITESPARSE_suitesparseconfig_LIBRARY})

include(GoogleTest)
