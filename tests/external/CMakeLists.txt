# Cross-checks of coop's arm kinematics and dynamics against Orocos KDL and MuJoCo.
# Built only when both libraries are installed (Debian: liborocos-kdl-dev, libmujoco-dev);
# otherwise the checks are skipped with a message. GTest and GoogleTest come from tests/.

find_package(orocos_kdl QUIET)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIB mujoco)

if(orocos_kdl_FOUND AND MUJOCO_INCLUDE_DIR AND MUJOCO_LIB)
  add_executable(test_external_dynamics test_external_dynamics.cpp)
  target_include_directories(test_external_dynamics PRIVATE
    ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(test_external_dynamics SYSTEM PRIVATE
    ${orocos_kdl_INCLUDE_DIRS} ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(test_external_dynamics PRIVATE coop coop_planar_reference GTest::gtest_main
                        ${orocos_kdl_LIBRARIES} ${MUJOCO_LIB} coop_warnings)
  gtest_discover_tests(test_external_dynamics DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  # Spatial chains (test_chain_external.cpp): also reads URDF with urdfdom (Debian
  # liburdfdom-dev) for its own URDF -> KDL converter (urdf_to_kdl.hpp).
  find_package(urdfdom QUIET)
  if(urdfdom_FOUND)
    add_executable(test_chain_external test_chain_external.cpp)
    target_include_directories(test_chain_external PRIVATE
      ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
    target_include_directories(test_chain_external SYSTEM PRIVATE
      ${orocos_kdl_INCLUDE_DIRS} ${MUJOCO_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS})
    target_link_libraries(test_chain_external PRIVATE coop coop_planar_reference GTest::gtest_main
                          ${orocos_kdl_LIBRARIES} ${MUJOCO_LIB} urdfdom::urdfdom_model coop_warnings)
    target_compile_definitions(test_chain_external PRIVATE
      COOP_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
    gtest_discover_tests(test_chain_external DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "Spatial-chain cross-checks skipped: urdfdom not found (Debian: liburdfdom-dev)")
  endif()
  message(STATUS "External cross-checks: KDL ${orocos_kdl_VERSION}, MuJoCo ${MUJOCO_LIB}")
else()
  message(STATUS "External cross-checks against Orocos KDL and MuJoCo skipped "
                 "(orocos_kdl_DIR=${orocos_kdl_DIR}, MUJOCO_INCLUDE_DIR=${MUJOCO_INCLUDE_DIR}, MUJOCO_LIB=${MUJOCO_LIB})")
endif()
