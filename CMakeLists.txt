# 3.16: target_precompile_headers.
cmake_minimum_required(VERSION 3.16)

find_package(deal.II 9.4 REQUIRED
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()

project(impinge CXX)

# Debian's deal.II passes on its own package build's "-g" in
# DEAL_II_CXX_FLAGS. Debug information makes each translation unit about
# 30 % slower to compile (33 s instead of 25 s for a test) and its object
# fifteen times larger; Release builds leave it out unless asked for.
option(IMPINGE_DEBUG_INFO "Compile Release builds with -g" OFF)
if(NOT IMPINGE_DEBUG_INFO)
  string(REGEX REPLACE "(^| )-g( |$)" " " DEAL_II_CXX_FLAGS
    "${DEAL_II_CXX_FLAGS}")
endif()

foreach(_feature TRILINOS P4EST MPI)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "impinge needs deal.II built with ${_feature}.")
  endif()
endforeach()

# The physics library: one translation unit per concern.
file(GLOB_RECURSE IMPINGE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*/*.cc)
add_library(impinge_lib ${IMPINGE_SOURCES})
target_include_directories(impinge_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
# The language standard is deal.II's (-std=c++17 in DEAL_II_CXX_FLAGS), the
# same for the library, the executable and the tests, which share the
# precompiled header below.
deal_ii_setup_target(impinge_lib)

# Precompiled headers: the simulator's header brings in deal.II's
# triangulation, finite element and Trilinos headers, and parsing them is
# most of what a translation unit costs to compile (23 of the 25 s of a
# test). The library precompiles them once; the executable and the .cc
# tests (tests/CMakeLists.txt) reuse its header, which GCC accepts for the
# same compiler flags (-Winvalid-pch says when it does not).
option(IMPINGE_PRECOMPILED_HEADERS "Precompile the common headers" ON)
if(IMPINGE_PRECOMPILED_HEADERS)
  target_precompile_headers(impinge_lib PRIVATE
    <impinge/solver/simulator.h>
    <deal.II/base/quadrature_lib.h>
    <deal.II/fe/fe_values.h>)
endif()

add_executable(impinge ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(impinge impinge_lib)
deal_ii_setup_target(impinge)
if(IMPINGE_PRECOMPILED_HEADERS)
  target_precompile_headers(impinge REUSE_FROM impinge_lib)
endif()

option(IMPINGE_ENABLE_TESTS "Configure the test suite" ON)
if(IMPINGE_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
