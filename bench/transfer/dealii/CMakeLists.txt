# The deal.II peer of bench/transfer (NonMatching::create_coupling_mass_matrix on the meshes of
# ../bench_geometry.hpp). Not part of the fracfsi build: scripts/bench.sh configures it into
# <build>/bench/dealii with the system compiler against Debian's libdeal.ii-dev (>= 9.4).
cmake_minimum_required(VERSION 3.13.4)
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # link the optimised libdeal.ii.so, not libdeal.ii.g.so
endif()
deal_ii_initialize_cached_variables()
project(fracfsi_bench_dealii CXX)
add_executable(dealii_coupling dealii_coupling.cc)
target_include_directories(dealii_coupling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
deal_ii_setup_target(dealii_coupling)
