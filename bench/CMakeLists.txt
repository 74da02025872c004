# Google Benchmark suite (configure with -DCOOP_BUILD_BENCHMARKS=ON): one binary, bin/coop_bench.
# Compares coop with Orocos KDL and MuJoCo on the same arm (models shared with
# tests/external/external_models.hpp). Run the whole comparison with `cmake --build . -t bench_ratios`.

find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIB mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIB)
  message(FATAL_ERROR "COOP_BUILD_BENCHMARKS needs MuJoCo (Debian: libmujoco-dev)")
endif()
find_package(urdfdom REQUIRED)  # bench_chain.cpp: tests/external/urdf_to_kdl.hpp

add_executable(coop_bench
  bench_arm.cpp
  bench_control.cpp
  bench_scaling.cpp
  bench_case_study.cpp
  bench_chain.cpp
  bench_sweep.cpp
  bench_spatial_scenario.cpp)
target_include_directories(coop_bench PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(coop_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${MUJOCO_INCLUDE_DIR}
                           ${urdfdom_INCLUDE_DIRS})
target_link_libraries(coop_bench PRIVATE coop coop_planar_reference benchmark::benchmark benchmark::benchmark_main
                      ${orocos_kdl_LIBRARIES} ${MUJOCO_LIB} urdfdom::urdfdom_model coop_warnings)
target_compile_definitions(coop_bench PRIVATE COOP_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots"
                           COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_program(COOP_BENCH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT COOP_BENCH_PYTHON)
  find_program(COOP_BENCH_PYTHON python3)
endif()
set(COOP_BENCH_JSON ${PROJECT_BINARY_DIR}/coop_bench.json)
add_custom_target(bench_ratios
  COMMAND $<TARGET_FILE:coop_bench> --benchmark_repetitions=5
          --benchmark_report_aggregates_only=true --benchmark_out=${COOP_BENCH_JSON}
          --benchmark_out_format=json
  COMMAND ${COOP_BENCH_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ratios.py ${COOP_BENCH_JSON}
  DEPENDS coop_bench
  USES_TERMINAL
  COMMENT "Running coop_bench and printing the coop/KDL/MuJoCo ratio table")
