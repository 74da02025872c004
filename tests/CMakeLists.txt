find_package(GTest REQUIRED)
include(GoogleTest)

# coop_add_test(<area>/<name>): builds tests/<area>/test_<name>.cpp into test_<area>_<name>.
function(coop_add_test area name)
  set(target test_${area}_${name})
  add_executable(${target} ${area}/test_${name}.cpp)
  target_link_libraries(${target} PRIVATE coop coop_planar_reference GTest::gtest_main nlohmann_json::nlohmann_json
                        coop_warnings)
  add_dependencies(${target} coop_cli)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    COOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COOP_CLI="$<TARGET_FILE:coop_cli>"
    $<$<BOOL:${COOP_HAVE_MPI}>:COOP_MPIEXEC="${MPIEXEC_EXECUTABLE}">)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

file(GLOB_RECURSE coop_test_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test_*.cpp)
# tests/external/ links third-party libraries and has its own CMakeLists.txt.
list(FILTER coop_test_sources EXCLUDE REGEX "^external/")
foreach(src IN LISTS coop_test_sources)
  get_filename_component(area ${src} DIRECTORY)
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${stem})
  coop_add_test(${area} ${name})
endforeach()

# find_package(coop) from an installed tree, used by a downstream project.
add_test(NAME Install.DownstreamProjectFindsCoop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.DownstreamProjectFindsCoop PROPERTIES TIMEOUT 300)

# Python bindings, figures and report (pytest with Debian's interpreter).
if(COOP_BUILD_PYTHON)
  add_test(NAME Python.pytest
           COMMAND ${COOP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/bindings/python/tests)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${COOP_PYTHON_DIR};COOP_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg")
endif()

# Cross-checks against Orocos KDL and MuJoCo, when both are installed.
add_subdirectory(external)
