cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()

project(impinge CXX)

# Debian's deal.II passes on its own package build's "-g" in
# DEAL_II_CXX_FLAGS. Debug information makes each translation unit about
# 30 % slower to compile (33 s instead of 25 s for a test) and its object ten
# times larger; Release builds leave it out unless asked for.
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
set_target_properties(impinge_lib PROPERTIES CXX_STANDARD 17)
deal_ii_setup_target(impinge_lib)

add_executable(impinge ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(impinge impinge_lib)
deal_ii_setup_target(impinge)

option(IMPINGE_ENABLE_TESTS "Configure the test suite" ON)
if(IMPINGE_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
