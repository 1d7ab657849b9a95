# libFuzzer targets, built only with -DSPINDRIFT_FUZZ=ON and clang (`make fuzz`):
#   fuzz_dictionary  the dictionary parser, writer and typed getters
#   fuzz_field       the field-file reader (tests/fuzz/fuzz_field.cpp, when present)
#   fuzz_options     the command-line parser (Args, TimeSelector)
#   fuzz_ply         the PLY header, direct and general readers
#   fuzz_mesh        TriangleMesh::load: OBJ and STL through assimp, OFF (readOff), PLY
#   fuzz_vdb         readFloatGrid on a .vdb file
# The core library and the geometry readers are compiled a second time with coverage
# instrumentation and the address and undefined-behaviour sanitizers, so that the fuzzer
# sees into them; assimp and OpenVDB are the distribution's (uninstrumented) libraries.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPINDRIFT_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(make fuzz does this)")
endif()

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
check_cxx_source_compiles(
  "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  SPINDRIFT_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT SPINDRIFT_HAVE_LIBFUZZER)
  message(FATAL_ERROR "clang's libFuzzer runtime is missing: apt-get install libclang-rt-14-dev "
                      "(and libomp-14-dev for OpenMP with clang)")
endif()

set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)

file(GLOB fuzz_core_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/core/*.cpp)
add_library(spindrift_core_fuzz STATIC ${fuzz_core_sources})
target_include_directories(spindrift_core_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/lib
                           ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(spindrift_core_fuzz PUBLIC Eigen3::Eigen TBB::tbb OpenMP::OpenMP_CXX)
target_compile_options(spindrift_core_fuzz PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})

# Only the readers of the geometry module: the rest (Embree, FFTW, the samplers) is not
# reached from a file and would only lengthen the build.
add_library(spindrift_geometry_fuzz STATIC
            ${CMAKE_SOURCE_DIR}/lib/geometry/PlyReader.cpp
            ${CMAKE_SOURCE_DIR}/lib/geometry/MeshImport.cpp
            ${CMAKE_SOURCE_DIR}/lib/geometry/OffReader.cpp
            ${CMAKE_SOURCE_DIR}/lib/geometry/TriangleMesh.cpp
            ${CMAKE_SOURCE_DIR}/lib/geometry/OpenVdb.cpp)
target_link_libraries(spindrift_geometry_fuzz PUBLIC spindrift_core_fuzz OpenVDB::openvdb
                      assimp::assimp)
target_compile_options(spindrift_geometry_fuzz PRIVATE -fsanitize=fuzzer-no-link
                       ${fuzz_sanitizers})

# spindrift_fuzzer(name [LIBRARY]): tests/fuzz/<name>.cpp linked with the core library, or
# with LIBRARY (which brings core along).
function(spindrift_fuzzer name)
  set(library spindrift_core_fuzz)
  if(ARGC GREATER 1)
    set(library ${ARGV1})
  endif()
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${library} spindrift_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

spindrift_fuzzer(fuzz_dictionary)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_field.cpp)
  spindrift_fuzzer(fuzz_field)
endif()
spindrift_fuzzer(fuzz_options)
spindrift_fuzzer(fuzz_ply spindrift_geometry_fuzz)
spindrift_fuzzer(fuzz_mesh spindrift_geometry_fuzz)
spindrift_fuzzer(fuzz_vdb spindrift_geometry_fuzz)
