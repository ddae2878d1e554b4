# Installation and packaging, included by CMakeLists.txt after the targets exist:
#   cmake --install build --prefix P   P/bin/wristlab, P/lib/libwristlab.a, P/include/wristlab/,
#                                      P/lib/cmake/wristlab/ (find_package(wristlab)),
#                                      P/share/wristlab/{configs,data,scripts}
#   cpack -G DEB (in the build folder) the same as a Debian package under /usr.
# The installed programs find P/share/wristlab from their own location (io/share_dir.hpp).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(WRISTLAB_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wristlab)

# The installed library: every module and every hypothesis in one archive, libwristlab.a, linked
# as a plain archive: a program registers the hypotheses by calling register_builtin_hypotheses()
# (hypotheses/builtin.hpp), which pulls their objects in.
set(WRISTLAB_ARCHIVE_OBJECTS)
set(WRISTLAB_ARCHIVE_EXTERNALS)
foreach(module IN LISTS WRISTLAB_LIBRARY_MODULES ITEMS hypotheses)
  list(APPEND WRISTLAB_ARCHIVE_OBJECTS $<TARGET_OBJECTS:wristlab_${module}>)
  list(APPEND WRISTLAB_ARCHIVE_EXTERNALS ${WRISTLAB_EXTERNAL_${module}})
endforeach()
# MPI first, as for wristlab_core (CMakeLists.txt): Ipopt's dummy MPI must not shadow OpenMPI.
if(MPI_CXX_FOUND)
  list(PREPEND WRISTLAB_ARCHIVE_EXTERNALS MPI::MPI_CXX)
endif()
list(REMOVE_DUPLICATES WRISTLAB_ARCHIVE_EXTERNALS)
add_library(wristlab_archive STATIC ${WRISTLAB_ARCHIVE_OBJECTS})
set_target_properties(wristlab_archive PROPERTIES OUTPUT_NAME wristlab EXPORT_NAME archive)

# wristlab::wristlab: the archive, then the libraries it needs, the headers and C++20.
add_library(wristlab_package INTERFACE)
set_target_properties(wristlab_package PROPERTIES EXPORT_NAME wristlab)
target_link_libraries(wristlab_package INTERFACE
  "$<BUILD_INTERFACE:wristlab_archive>"
  "$<INSTALL_INTERFACE:wristlab::archive>"
  ${WRISTLAB_ARCHIVE_EXTERNALS})
target_include_directories(wristlab_package INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wristlab_package INTERFACE cxx_std_20)

install(TARGETS wristlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS wristlab_archive wristlab_package EXPORT wristlabTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/wristlab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wristlabTargets NAMESPACE wristlab:: DESTINATION ${WRISTLAB_CMAKE_INSTALL_DIR})

set(WRISTLAB_PACKAGE_WITH_MPI OFF)
if(MPI_CXX_FOUND)
  set(WRISTLAB_PACKAGE_WITH_MPI ON)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wristlabConfig.cmake.in
  ${PROJECT_BINARY_DIR}/wristlabConfig.cmake INSTALL_DESTINATION ${WRISTLAB_CMAKE_INSTALL_DIR})
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wristlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wristlabConfig.cmake ${PROJECT_BINARY_DIR}/wristlabConfigVersion.cmake
  DESTINATION ${WRISTLAB_CMAKE_INSTALL_DIR})

# The share folder: ready configs, the thesis's reference data and the plot scripts. The configs
# name the data as ../data/..., so the two keep their relative places.
set(WRISTLAB_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/wristlab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/data DESTINATION ${WRISTLAB_SHARE_DIR})
file(GLOB WRISTLAB_PLOT_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${WRISTLAB_PLOT_SCRIPTS} DESTINATION ${WRISTLAB_SHARE_DIR}/scripts)
# The Python package, when it is built, installs itself beside these (python/CMakeLists.txt:
# P/lib/python3/dist-packages/wristlab, which finds P/share/wristlab from its own folder).

# Debian package: `cpack -G DEB` in the build folder. Its Depends are computed from the installed
# binary's shared libraries (dpkg-shlibdeps), so they are Debian's runtime packages; building
# against the CMake package needs the -dev packages it suggests.
set(CPACK_PACKAGE_NAME wristlab)
set(CPACK_PACKAGE_VENDOR wristlab)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Dynamics and control of wrist and forearm movements (Peaden 2013)")
set(CPACK_PACKAGE_CONTACT "wristlab maintainers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libsundials-dev, libnlopt-cxx-dev, coinor-libipopt-dev, libtomlplusplus-dev, nlohmann-json3-dev, libboost-dev, libopenmpi-dev, pkg-config, cmake, libmatio-dev")
include(CPack)

# Tests of the installation (tests/install/): a consumer project built against a fresh prefix,
# and the default study run from a relocated prefix with the source and build folders hidden.
# Both install this build rather than build anew. Not under the sanitizers: a plain consumer
# program lacks their runtime.
if(WRISTLAB_BUILD_TESTS AND NOT WRISTLAB_SANITIZE)
  foreach(test consumer relocated)
    add_test(NAME install.${test}
      COMMAND ${PROJECT_SOURCE_DIR}/tests/install/${test}.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  endforeach()
  set_tests_properties(install.relocated PROPERTIES SKIP_RETURN_CODE 77)
endif()
