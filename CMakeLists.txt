cmake_minimum_required(VERSION 3.25)
project(balsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(SUNDIALS REQUIRED COMPONENTS cvode arkode nvecserial)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost REQUIRED COMPONENTS unit_test_framework)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
# GeographicLib (Debian libgeographiclib-dev): geodetic conversions, normal gravity and geodesics
# of the WGS-84 Earth (physics/earth.hpp). Debian ships its Find module, not a config file.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# No fused multiply-add contraction: keeps results identical between builds (legacy parity).
add_compile_options(-ffp-contract=off)

# Hardening builds (scripts/sanitize-and-fuzz.sh; docs/hardening.md):
#   -DBALSIM_SANITIZE=address,undefined  every target compiled and linked with these sanitizers
#   -DBALSIM_FUZZ=ON                     (clang) the libFuzzer targets of fuzz/, the library
#                                        instrumented for them (-fsanitize=fuzzer-no-link)
set(BALSIM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(BALSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(BALSIM_SANITIZE)
  add_compile_options(-fsanitize=${BALSIM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)  # -g1: line tables (stack traces)
  add_link_options(-fsanitize=${BALSIM_SANITIZE})
endif()
if(BALSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BALSIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

file(GLOB_RECURSE BALSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER BALSIM_SOURCES EXCLUDE REGEX ".*/src/cli/.*")
file(GLOB BALSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_library(balsim_core STATIC ${BALSIM_SOURCES})
add_library(balsim::balsim ALIAS balsim_core)
target_include_directories(balsim_core PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(balsim_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial)
target_include_directories(balsim_core PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(balsim_core PRIVATE ${GeographicLib_LIBRARIES})
# Position-independent so that the Python module (python/) can link it; installed as balsim::balsim.
set_target_properties(balsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME balsim OUTPUT_NAME balsim)

add_executable(balsim ${BALSIM_CLI_SOURCES})
target_link_libraries(balsim PRIVATE balsim_core CLI11::CLI11)
# The CLI finds its plotting scripts relative to its executable (src/cli/data_dir.cpp): installed,
# PREFIX/bin/balsim → PREFIX/share/balsim; in the build tree, BUILD/balsim → BUILD/share/balsim,
# links made here to the source tree's scripts/ and vehicles/.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/balsim)
foreach(d scripts vehicles)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/balsim/${d})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${d} ${CMAKE_BINARY_DIR}/share/balsim/${d} SYMBOLIC)
  endif()
endforeach()
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/api/vehicle_spec.cpp PROPERTIES
                            COMPILE_DEFINITIONS BALSIM_LIBRARY_VERSION="${PROJECT_VERSION}")

# Optional MPI for `balsim montecarlo` (src/cli/mpi_world.cpp); Debian: libopenmpi-dev. The MPI
# calls are a plugin, BUILD/balsim-mpi.so (installed in LIBDIR/balsim), that the CLI dlopens only
# when started by mpirun: the executable does not link Open MPI, so that no other command pays
# for loading it (docs/performance.md §9).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(balsim_mpi MODULE ${CMAKE_SOURCE_DIR}/src/cli/mpi/mpi_plugin.cpp)
  target_link_libraries(balsim_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(balsim_mpi PROPERTIES PREFIX "" OUTPUT_NAME balsim-mpi
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
  add_dependencies(balsim balsim_mpi)
  target_link_libraries(balsim PRIVATE ${CMAKE_DL_LIBS})
  target_compile_definitions(balsim PRIVATE BALSIM_HAVE_MPI BALSIM_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
  set(BALSIM_HAVE_MPI ON)
endif()

if(BALSIM_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
if(EXISTS ${CMAKE_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)  # the Python module, when pybind11 and Python 3 are found
endif()
include(cmake/BalsimInstall.cmake)
