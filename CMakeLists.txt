cmake_minimum_required(VERSION 3.25)
project(wristlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WRISTLAB_WERROR "Treat warnings as errors" OFF)
option(WRISTLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WRISTLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WRISTLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WRISTLAB_MPI "Build MPI execution of studies when MPI is found" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(NLopt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(WRISTLAB_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

add_library(wristlab_warnings INTERFACE)
target_compile_options(wristlab_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${WRISTLAB_WERROR}>:-Werror>)
if(WRISTLAB_SANITIZE)
  target_compile_options(wristlab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(wristlab_warnings INTERFACE -fsanitize=address,undefined)
endif()

# The library: one source per concept in src/, and every hypothesis in hypotheses/.
# Hypotheses register themselves, so they are linked as an object library (no file is dropped).
file(GLOB WRISTLAB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
file(GLOB WRISTLAB_HYPOTHESES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hypotheses/*.cpp)
add_library(wristlab_core OBJECT ${WRISTLAB_SOURCES} ${WRISTLAB_HYPOTHESES})
target_include_directories(wristlab_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(wristlab_core PUBLIC
  WRISTLAB_VERSION="${PROJECT_VERSION}"
  WRISTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# MPI comes first: Ipopt's sequential MUMPS carries a dummy MPI (libmpiseq) whose C symbols
# would otherwise shadow OpenMPI's (the dynamic linker takes the first library that defines one).
if(MPI_CXX_FOUND)
  target_link_libraries(wristlab_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(wristlab_core PUBLIC WRISTLAB_HAVE_MPI=1)
  message(STATUS "wristlab: MPI execution of studies enabled")
endif()
target_link_libraries(wristlab_core PUBLIC
  Eigen3::Eigen
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  NLopt::nlopt PkgConfig::IPOPT
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads Boost::headers
  wristlab_warnings)

file(GLOB WRISTLAB_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(wristlab ${WRISTLAB_CLI_SOURCES})
target_link_libraries(wristlab PRIVATE wristlab_core CLI11::CLI11)

if(WRISTLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB WRISTLAB_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(wristlab_tests ${WRISTLAB_TESTS} ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
  target_link_libraries(wristlab_tests PRIVATE wristlab_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(wristlab_tests PRIVATE
    WRISTLAB_CLI_PATH="$<TARGET_FILE:wristlab>")
  add_dependencies(wristlab_tests wristlab)
  gtest_discover_tests(wristlab_tests DISCOVERY_TIMEOUT 60)
endif()

if(WRISTLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB WRISTLAB_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(src ${WRISTLAB_BENCHES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE wristlab_core benchmark::benchmark benchmark::benchmark_main)
  endforeach()
endif()
