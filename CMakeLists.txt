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

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# No fused multiply-add contraction: keeps results identical between builds (legacy parity).
add_compile_options(-ffp-contract=off)

file(GLOB_RECURSE BALSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER BALSIM_SOURCES EXCLUDE REGEX ".*/src/cli/.*")
file(GLOB BALSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_library(balsim_core STATIC ${BALSIM_SOURCES})
target_include_directories(balsim_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(balsim_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial)

add_executable(balsim ${BALSIM_CLI_SOURCES})
target_link_libraries(balsim PRIVATE balsim_core CLI11::CLI11)
# The source tree (plotting scripts, shipped vehicles) for the CLI, tests and benchmarks only: the
# library itself carries no build path.
target_compile_definitions(balsim PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

enable_testing()
add_subdirectory(tests)
if(EXISTS ${CMAKE_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
