cmake_minimum_required(VERSION 3.22)
project(coop VERSION 0.3.0 LANGUAGES CXX
        DESCRIPTION "Control and simulation of cooperative multi-arm robot systems")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the tests" ON)
option(COOP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(COOP_BUILD_PYTHON "Build the Python bindings (pybind11, numpy)" ON)
option(COOP_BUILD_EXAMPLES "Build the example programs in examples/" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# URDF arms (src/arm/urdf.cpp): urdfdom 3 with console_bridge and TinyXML (Debian liburdfdom-dev).
find_package(urdfdom REQUIRED)

add_library(coop_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside std::string concatenation at -O3
# (GCC bug 105651).
target_compile_options(coop_warnings INTERFACE -Wall -Wextra -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<BOOL:${COOP_WARNINGS_AS_ERRORS}>:-Werror>)

add_library(coop
  src/spatial/spatial.cpp
  src/arm/arm_model.cpp
  src/arm/chain_model.cpp
  src/arm/chain_algorithms.cpp
  src/arm/urdf.cpp
  src/arm/planar_chain.cpp
  src/object/elastic_object.cpp
  src/object/rigid_object.cpp
  src/cooperative/grasp.cpp
  src/cooperative/object_variables.cpp
  src/cooperative/system_model.cpp
  src/cooperative/task_space.cpp
  src/planning/trajectory.cpp
  src/planning/object_trajectory.cpp
  src/planning/object_task.cpp
  src/planning/joint_reference.cpp
  src/planning/task_reference.cpp
  src/planning/kinematic_inversion.cpp
  src/planning/chain_inverse_kinematics.cpp
  src/planning/chain_ik_search.cpp
  src/planning/reference_check.cpp
  src/control/controller.cpp
  src/sim/plant.cpp
  src/sim/simulator.cpp
  src/sim/radau5.cpp
  src/io/yaml_reader.cpp
  src/io/overrides.cpp
  src/io/run_model.cpp
  src/io/scenario.cpp
  src/io/object_space_scenario.cpp
  src/io/health.cpp
  src/io/results.cpp
  src/io/results_folder.cpp
  src/sweep/sweep_spec.cpp
  src/sweep/sweep_metrics.cpp
  src/sweep/sweep_runner.cpp
  src/analysis/linearization.cpp
  src/analysis/equilibrium.cpp
  src/analysis/spectrum.cpp
  src/analysis/sampled_data.cpp
  src/analysis/manipulability.cpp
  src/analysis/scenario_analysis.cpp
)
add_library(coop::coop ALIAS coop)
set_target_properties(coop PROPERTIES EXPORT_NAME coop POSITION_INDEPENDENT_CODE ON)
target_include_directories(coop PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(coop PUBLIC cxx_std_20)
target_link_libraries(coop PUBLIC Eigen3::Eigen PRIVATE Boost::boost yaml-cpp fmt::fmt
                      nlohmann_json::nlohmann_json urdfdom::urdfdom_model
                      $<BUILD_INTERFACE:coop_warnings>)
target_compile_definitions(coop PRIVATE COOP_VERSION="${PROJECT_VERSION}")
# Compile options for coop's own code only (the library and the CLI), not for the tests:
# scripts/sanitize puts UndefinedBehaviorSanitizer here and AddressSanitizer everywhere.
set(COOP_OWN_COMPILE_OPTIONS "" CACHE STRING
    "Extra compile options (a ;-list) for the coop library and the coop CLI only")
target_compile_options(coop PRIVATE ${COOP_OWN_COMPILE_OPTIONS})

# The MPI engine of `coop sweep` (src/sweep/sweep_mpi.cpp): AUTO builds it when MPI is found.
set(COOP_WITH_MPI AUTO CACHE STRING "Build the MPI sweep engine: AUTO, ON or OFF")
set_property(CACHE COOP_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(COOP_HAVE_MPI OFF)
if(NOT COOP_WITH_MPI STREQUAL "OFF")
  if(COOP_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(COOP_HAVE_MPI ON)
    target_sources(coop PRIVATE src/sweep/sweep_mpi.cpp)
    target_link_libraries(coop PRIVATE MPI::MPI_CXX)
    target_compile_definitions(coop PRIVATE COOP_HAVE_MPI=1)
  endif()
endif()
message(STATUS "coop: MPI sweep engine ${COOP_HAVE_MPI}")
if(COOP_HAVE_MPI)
  set(COOP_MPI_DEPENDENCY "find_dependency(MPI COMPONENTS CXX)")
else()
  set(COOP_MPI_DEPENDENCY "")
endif()

add_executable(coop_cli apps/coop/main.cpp apps/coop/cli.cpp apps/coop/run.cpp apps/coop/plot.cpp
  apps/coop/analyze.cpp apps/coop/inspect.cpp apps/coop/complete.cpp apps/coop/sweep.cpp)
set_target_properties(coop_cli PROPERTIES OUTPUT_NAME coop)
target_link_libraries(coop_cli PRIVATE coop CLI11::CLI11 fmt::fmt coop_warnings)
target_compile_definitions(coop_cli PRIVATE COOP_VERSION="${PROJECT_VERSION}")
target_compile_options(coop_cli PRIVATE ${COOP_OWN_COMPILE_OPTIONS})

install(TARGETS coop EXPORT coopTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS coop_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/coop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT coopTargets NAMESPACE coop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coop)
configure_package_config_file(cmake/coopConfig.cmake.in
  ${PROJECT_BINARY_DIR}/coopConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coop)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coopConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coopConfig.cmake ${PROJECT_BINARY_DIR}/coopConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coop)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coop/scenarios)

if(COOP_BUILD_EXAMPLES)
  add_executable(realtime_loop examples/realtime_loop.cpp)
  target_link_libraries(realtime_loop PRIVATE coop coop_warnings)
  target_compile_definitions(realtime_loop PRIVATE
    COOP_EXAMPLE_PAPER="${PROJECT_SOURCE_DIR}/scenarios/paper.yaml")
  add_executable(own_controller examples/own_controller.cpp)
  target_link_libraries(own_controller PRIVATE coop coop_warnings)
  target_compile_definitions(own_controller PRIVATE
    COOP_EXAMPLE_DUAL_ARM_BOX="${PROJECT_SOURCE_DIR}/scenarios/dual_arm_box.yaml")
endif()

if(COOP_BUILD_PYTHON)
  add_subdirectory(bindings/python)
  # `coop plot` runs `python3 -m coop.plot` from the build tree, else from the installed package.
  target_compile_definitions(coop_cli PRIVATE
    COOP_PYTHON_EXECUTABLE="${COOP_PYTHON_EXECUTABLE}"
    COOP_PYTHON_BUILD_DIR="${COOP_PYTHON_DIR}"
    COOP_PYTHON_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${COOP_PYTHON_INSTALL_DIR}")
  add_dependencies(coop_cli coop_python)
endif()

option(COOP_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
if(BUILD_TESTING OR COOP_BUILD_BENCHMARKS)
  # coop 0.1's hand-written planar arm algorithms: an independent reference for the chain
  # algorithms (tests, external cross-checks, benchmarks).
  add_library(coop_planar_reference STATIC tests/support/planar_arm/kinematics.cpp
                                           tests/support/planar_arm/dynamics.cpp)
  target_include_directories(coop_planar_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(coop_planar_reference PUBLIC coop PRIVATE coop_warnings)
endif()

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()

option(COOP_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(COOP_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(COOP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
