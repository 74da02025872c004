# A downstream project: finds an installed coop and builds examples/run_paper.cpp against it.
cmake_minimum_required(VERSION 3.22)
project(coop_downstream LANGUAGES CXX)
find_package(coop 0.3 REQUIRED)
add_executable(run_paper ${EXAMPLE_SOURCE})
target_link_libraries(run_paper PRIVATE coop::coop)
