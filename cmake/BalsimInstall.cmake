# balsim — install rules, the exported CMake package and the Debian packages (CPack).
#
#   cmake --install build --prefix P      installs
#     P/bin/balsim                                   the CLI (finds P/share/balsim relative to itself)
#     P/lib/<multiarch>/balsim/balsim-mpi.so         its MPI plugin (with MPI), loaded under mpirun
#     P/lib/<multiarch>/libbalsim.a, P/include/balsim/   the library balsim::balsim and its headers
#     P/lib/<multiarch>/cmake/balsim/                the package config: find_package(balsim CONFIG)
#     P/share/balsim/scripts/, P/share/balsim/vehicles/   plotting scripts, shipped vehicles
#     P/lib/python3/dist-packages/balsim*.so         the Python module (when it is built, python/)
#   cd build && cpack -G DEB                 builds balsim_*.deb (CLI, scripts, vehicles),
#                                            balsim-dev_*.deb (library, headers, CMake package) and,
#                                            with the module, python3-balsim_*.deb (docs/api.md).
include(CMakePackageConfigHelpers)
set(BALSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/balsim)

install(TARGETS balsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(TARGET balsim_mpi)  # the MPI plugin of `mpirun balsim montecarlo` (src/cli/mpi_world.cpp looks here)
  install(TARGETS balsim_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/balsim COMPONENT runtime)
endif()
install(TARGETS balsim_core EXPORT balsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
# Public headers only: the CLI's header (balsim/cli) is not part of the library.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/balsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT dev PATTERN cli EXCLUDE)
install(EXPORT balsimTargets NAMESPACE balsim:: DESTINATION ${BALSIM_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/balsimConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/balsimConfig.cmake INSTALL_DESTINATION ${BALSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/balsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/balsimConfig.cmake ${CMAKE_BINARY_DIR}/balsimConfigVersion.cmake
        DESTINATION ${BALSIM_CMAKE_DIR} COMPONENT dev)

file(GLOB BALSIM_PLOT_SCRIPTS ${CMAKE_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${BALSIM_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/balsim/scripts COMPONENT runtime)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/vehicles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/balsim/vehicles
        COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

# Debian packages (Debian 12 package names). The runtime libraries' versions come from
# dpkg-shlibdeps; the -dev package needs the development packages its CMake config finds.
set(CPACK_PACKAGE_NAME balsim)
set(CPACK_PACKAGE_VENDOR "balsim project")
set(CPACK_PACKAGE_CONTACT "balsim maintainers <balsim@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "six-degree-of-freedom trajectories of multistage ballistic rockets")
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME balsim)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# (the shared libraries it needs — SUNDIALS CVODE and ARKODE, yaml-cpp, fmt, GeographicLib, OpenMPI, libstdc++ —
# come from dpkg-shlibdeps; scripts/test-deb.sh installs the .deb on a bare Debian 12 and runs it)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME balsim-dev)
# libgeographiclib-dev: the static library's link interface names libGeographicLib.so.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "balsim (= ${PROJECT_VERSION}), libsundials-dev, libeigen3-dev, libyaml-cpp-dev, nlohmann-json3-dev, libfmt-dev, librandom123-dev, libgeographiclib-dev")
set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-balsim)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
set(CPACK_COMPONENTS_ALL runtime dev)
if(TARGET balsim_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()
include(CPack)
