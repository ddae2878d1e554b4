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
option(WRISTLAB_PYTHON "Build the Python package (python/) when pybind11 is found" ON)
option(WRISTLAB_PRECOMPILE_HEADERS "Precompile the third-party headers of the larger targets" ON)
option(WRISTLAB_UNITY_BUILD "Compile the command line, each module's tests and the Python module as few translation units" ON)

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
# MATLAB .mat files (v5, v7.3 through HDF5): io/mat_file.hpp.
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
if(WRISTLAB_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# The Python package links the library into an extension module, so everything is compiled
# position-independent when it is built.
if(WRISTLAB_PYTHON)
  include(python/python.cmake)
endif()

add_library(wristlab_warnings INTERFACE)
target_compile_options(wristlab_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${WRISTLAB_WERROR}>:-Werror>)
if(WRISTLAB_SANITIZE)
  target_compile_options(wristlab_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(wristlab_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Settings every module compiles with: warnings, the public headers, the version, and the source
# and build folders (a program run from the build folder finds the configs, data and plot
# scripts in the source tree; an installed one never does: io/share_dir.hpp).
add_library(wristlab_settings INTERFACE)
target_include_directories(wristlab_settings INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(wristlab_settings INTERFACE
  WRISTLAB_VERSION="${PROJECT_VERSION}"
  WRISTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WRISTLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(wristlab_settings INTERFACE wristlab_warnings)

# The external libraries each module uses itself (it gets those of the modules it includes
# through them).
set(WRISTLAB_EXTERNAL_common Threads::Threads)
set(WRISTLAB_EXTERNAL_numerics Eigen3::Eigen NLopt::nlopt PkgConfig::IPOPT Boost::headers)
set(WRISTLAB_EXTERNAL_model Eigen3::Eigen
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
set(WRISTLAB_EXTERNAL_io tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::MATIO)
set(WRISTLAB_EXTERNAL_study nlohmann_json::nlohmann_json)
set(WRISTLAB_EXTERNAL_recordings nlohmann_json::nlohmann_json)
set(WRISTLAB_EXTERNAL_execution)
if(MPI_CXX_FOUND)
  set(WRISTLAB_EXTERNAL_execution MPI::MPI_CXX)
  message(STATUS "wristlab: MPI execution of studies enabled")
endif()

# One object library per module of cmake/modules.txt (src/<module>/, hypotheses/ for
# `hypotheses`), linked to the modules it may include: the build and scripts/check-includes
# read the same list of directions.
file(STRINGS ${PROJECT_SOURCE_DIR}/cmake/modules.txt WRISTLAB_MODULE_LINES REGEX "^[a-z]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/modules.txt)
set(WRISTLAB_LIBRARY_MODULES)
foreach(line IN LISTS WRISTLAB_MODULE_LINES)
  string(REGEX REPLACE "#.*" "" line "${line}")
  separate_arguments(words UNIX_COMMAND "${line}")
  list(POP_FRONT words module)
  if(module STREQUAL "cli" OR module STREQUAL "python")
    continue()  # the command line is the executable below, the bindings are python/
  elseif(module STREQUAL "hypotheses")
    file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hypotheses/*.cpp)
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${module}/*.cpp)
    list(APPEND WRISTLAB_LIBRARY_MODULES ${module})
  endif()
  add_library(wristlab_${module} OBJECT ${sources})
  list(TRANSFORM words PREPEND wristlab_)
  target_link_libraries(wristlab_${module} PUBLIC wristlab_settings ${words} ${WRISTLAB_EXTERNAL_${module}})
endforeach()
if(MPI_CXX_FOUND)
  target_compile_definitions(wristlab_execution PUBLIC WRISTLAB_HAVE_MPI=1)
endif()

# Parsing Eigen, nlohmann-json, toml++ and GoogleTest is 40 % of compiling a typical source
# (5.5 s of 13.4 s for a test at -O3), so the larger targets precompile them once. Only
# third-party headers go in, so a missing include of the project's own headers still fails.
set(WRISTLAB_PRECOMPILED <Eigen/Dense> <algorithm> <cmath> <filesystem> <functional> <map>
  <memory> <optional> <sstream> <string> <vector>)
function(wristlab_precompile target)
  if(WRISTLAB_PRECOMPILE_HEADERS)
    target_precompile_headers(${target} PRIVATE ${WRISTLAB_PRECOMPILED} ${ARGN})
  endif()
endfunction()
wristlab_precompile(wristlab_numerics)
wristlab_precompile(wristlab_model)
foreach(module io study recordings hypotheses)  # the modules that see io's TOML and JSON
  wristlab_precompile(wristlab_${module} <nlohmann/json.hpp> <toml++/toml.h>)
endforeach()

# The library: every module but the hypotheses, as one static library.
add_library(wristlab_core STATIC)
# MPI comes first: Ipopt's sequential MUMPS carries a dummy MPI (libmpiseq) whose C symbols
# would otherwise shadow OpenMPI's (the dynamic linker takes the first library that defines one).
if(MPI_CXX_FOUND)
  target_link_libraries(wristlab_core PUBLIC MPI::MPI_CXX)
endif()
list(TRANSFORM WRISTLAB_LIBRARY_MODULES PREPEND wristlab_ OUTPUT_VARIABLE WRISTLAB_MODULE_TARGETS)
target_link_libraries(wristlab_core PUBLIC ${WRISTLAB_MODULE_TARGETS})

# A program on the library with every hypothesis of hypotheses/ (registered by its call of
# register_builtin_hypotheses()).
function(wristlab_link_program target)
  target_link_libraries(${target} PRIVATE wristlab_hypotheses wristlab_core)
endfunction()

file(GLOB WRISTLAB_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(wristlab ${WRISTLAB_CLI_SOURCES})
wristlab_link_program(wristlab)
target_link_libraries(wristlab PRIVATE CLI11::CLI11)
wristlab_precompile(wristlab <nlohmann/json.hpp> <toml++/toml.h>)
if(WRISTLAB_UNITY_BUILD)
  # Two translation units instead of fourteen: CLI11's inline code is compiled twice (each
  # command's helpers live in a namespace named after it).
  set_target_properties(wristlab PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
endif()

if(WRISTLAB_BUILD_TESTS)
  enable_testing()
endif()
if(WRISTLAB_PYTHON)
  add_subdirectory(python)
endif()

if(WRISTLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/<module>/*_test.cpp, and the helpers at the top of tests/.
  file(GLOB_RECURSE WRISTLAB_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(wristlab_tests ${WRISTLAB_TESTS} ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
  wristlab_link_program(wristlab_tests)
  target_link_libraries(wristlab_tests PRIVATE GTest::gtest GTest::gtest_main)
  wristlab_precompile(wristlab_tests <gtest/gtest.h> <nlohmann/json.hpp> <toml++/toml.h>)
  if(WRISTLAB_PRECOMPILE_HEADERS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # With a precompiled header GCC 12 reports its known false -Warray-bounds and
    # -Wstringop-overflow in libstdc++'s inlined string concatenation (bug 105651) at tests that
    # build paths with operator+, and, in the unity build's larger translation units, the
    # -Wrestrict of the same bug; the library keeps all three, and the sanitizer build checks the
    # tests' bounds at run time.
    target_compile_options(wristlab_tests PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-restrict)
  endif()
  if(WRISTLAB_UNITY_BUILD)
    # The tests of a module compile as one translation unit: the code that the headers they
    # share (GoogleTest's, Eigen's, the library's templates) generate is compiled once per
    # module instead of once per file, about 40 % of the tests' compile time. So the helpers in
    # a test file's anonymous namespace need names distinct within its module.
    set_target_properties(wristlab_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    foreach(test_source ${WRISTLAB_TESTS})
      get_filename_component(test_module ${test_source} DIRECTORY)
      get_filename_component(test_module ${test_module} NAME)
      set_source_files_properties(${test_source} PROPERTIES UNITY_GROUP ${test_module})
    endforeach()
  endif()
  target_include_directories(wristlab_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(wristlab_tests PRIVATE
    WRISTLAB_CLI_PATH="$<TARGET_FILE:wristlab>")
  add_dependencies(wristlab_tests wristlab)
  gtest_discover_tests(wristlab_tests DISCOVERY_TIMEOUT 60)
  # docs/options.md is `wristlab options`: the documented option tables are the declarations.
  add_test(NAME docs_options COMMAND wristlab options --check ${PROJECT_SOURCE_DIR}/docs/options.md)
endif()

if(WRISTLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # bench/<module>/<name>_bench.cpp becomes build/<name>_bench.
  file(GLOB_RECURSE WRISTLAB_BENCHES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(src ${WRISTLAB_BENCHES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    wristlab_link_program(${name})
    target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main)
  endforeach()
endif()

# cmake --install, find_package(wristlab), cpack -G DEB; the tests of the installation.
include(${PROJECT_SOURCE_DIR}/cmake/install.cmake)
