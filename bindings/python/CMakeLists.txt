# The Python package `coop`: the _coop extension (pybind11) plus the pure-Python modules,
# assembled in <build>/python/coop so that PYTHONPATH=<build>/python imports it.
# Debian's interpreter is the default: it is where python3-numpy and python3-pybind11 live.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(COOP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(COOP_PYTHON_DIR ${COOP_PYTHON_DIR} PARENT_SCOPE)
set(COOP_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

pybind11_add_module(_coop NO_EXTRAS
  module.cpp expose_arm.cpp expose_chain.cpp expose_object.cpp expose_cooperative.cpp expose_planning.cpp
  expose_control.cpp expose_sim.cpp expose_io.cpp
  expose_sweep.cpp expose_analysis.cpp expose_spatial.cpp)
target_link_libraries(_coop PRIVATE coop fmt::fmt coop_warnings)
target_compile_definitions(_coop PRIVATE COOP_VERSION="${PROJECT_VERSION}")
set_target_properties(_coop PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${COOP_PYTHON_DIR}/coop)

file(GLOB coop_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/coop/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/coop/*.js)
set(coop_python_outputs)
foreach(src IN LISTS coop_python_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${COOP_PYTHON_DIR}/coop/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                             ${COOP_PYTHON_DIR}/coop/${name}
                     DEPENDS ${src})
  list(APPEND coop_python_outputs ${COOP_PYTHON_DIR}/coop/${name})
endforeach()
add_custom_target(coop_python ALL DEPENDS ${coop_python_outputs} _coop)

# Installed where Debian's interpreter looks for packages under a prefix:
# <prefix>/lib/python3.X/dist-packages (/usr/local/lib/python3.11/dist-packages by default).
execute_process(COMMAND ${Python_EXECUTABLE} -c
                "import sys; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages')"
                OUTPUT_VARIABLE COOP_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(COOP_PYTHON_INSTALL_DIR ${COOP_PYTHON_INSTALL_DIR} CACHE STRING
    "Install folder of the Python package, relative to the prefix")
set(COOP_PYTHON_INSTALL_DIR ${COOP_PYTHON_INSTALL_DIR} PARENT_SCOPE)
install(TARGETS _coop LIBRARY DESTINATION ${COOP_PYTHON_INSTALL_DIR}/coop)
install(FILES ${coop_python_sources} DESTINATION ${COOP_PYTHON_INSTALL_DIR}/coop)
