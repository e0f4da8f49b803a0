cmake_minimum_required(VERSION 3.25)
project(flexdie VERSION 0.1.0 LANGUAGES CXX)

# flexdie: FEM sheet + element-free Galerkin die co-simulation (see README.md).
# Layout: base/ (plain C++ shared by every process), protocol/ (the only code that
# includes ZeroMQ or protobuf), one folder per process, tests/ mirroring them.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# ./flexdie test --sanitize: AddressSanitizer (with leak detection) and UndefinedBehaviorSanitizer
# on every target of this tree; the Debian libraries it links stay uninstrumented. At -O1 (after
# the build type's -O3, so it wins), as AddressSanitizer recommends: it compiles in about 60 % of
# the time of -O3 with the checks unchanged.
option(FLEXDIE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(FLEXDIE_SANITIZE)
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# ./flexdie fuzz: the libFuzzer harnesses of tests/fuzz/ (clang only, in build-fuzz/); every target
# is instrumented for coverage and built with AddressSanitizer and UndefinedBehaviorSanitizer.
option(FLEXDIE_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(FLEXDIE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FLEXDIE_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)  # Debian liblapack-dev: OpenBLAS's LAPACK once libopenblas0-serial is in

# SuiteSparse 5.12 (Debian 12) ships no CMake package config: find it by hand.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
target_include_directories(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_LIBRARIES})

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# flexdie::warnings: the warnings each target of this tree compiles with (linked PRIVATE as
# $<BUILD_INTERFACE:flexdie::warnings>, so that the installed package does not carry them).
add_library(flexdie_warnings INTERFACE)
add_library(flexdie::warnings ALIAS flexdie_warnings)
target_compile_options(flexdie_warnings INTERFACE -Wall -Wextra)

# Install layout (docs/package.md); the rules themselves are in cmake/flexdieInstall.cmake.
include(GNUInstallDirs)
set(FLEXDIE_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/flexdie)
set(FLEXDIE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/flexdie)
set(FLEXDIE_INSTALL_PYTHONDIR ${CMAKE_INSTALL_DATADIR}/flexdie/python)

add_subdirectory(proto)
add_subdirectory(base)
add_subdirectory(protocol)
add_subdirectory(python)  # the Python participant client, next to the generated bindings
add_subdirectory(coupler)
add_subdirectory(sheet_fem)
add_subdirectory(die_efgm)

# The stand-in participants (flexdie-spring-chain is installed; the integration tests run them).
add_subdirectory(tests/fixtures)

# Testing only: GoogleTest, Google Benchmark (optional) and a Python 3 that imports the modules
# of the Python tests (cmake/flexdiePython.cmake; -DPython3_EXECUTABLE=... to choose one).
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
  include(cmake/flexdiePython.cmake)
  add_subdirectory(tests)
endif()
include(cmake/flexdieInstall.cmake)
