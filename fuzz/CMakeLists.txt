# libFuzzer targets (clang only): fuzz_scenario (scenario YAML text), fuzz_overrides (`--set`
# lines applied to scenarios/paper.yaml) and fuzz_urdf (URDF text, coop::parse_urdf()). Added by
# the top-level CMakeLists.txt when COOP_BUILD_FUZZERS=ON; configure with CC=clang CXX=clang++
# in a build folder of its own (scripts/fuzz uses build-fuzz).
#
# coop's loader sources are compiled again into coop_fuzz_lib with coverage instrumentation
# (-fsanitize=fuzzer-no-link) plus ASan/UBSan, so that libFuzzer sees coverage inside the loader.
# yaml-cpp, fmt, urdfdom etc. are Debian's (gcc-built, uninstrumented) libraries: clang on
# Debian uses libstdc++ too, so they link as is.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COOP_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "CC=clang CXX=clang++ (got ${CMAKE_CXX_COMPILER_ID})")
endif()

# The same sources as the coop library target.
get_target_property(coop_sources coop SOURCES)
list(TRANSFORM coop_sources PREPEND "${PROJECT_SOURCE_DIR}/"
     REGEX "^[^/]")  # relative to the top-level directory
# Only what the loaders reach: not the sweeps (nor the MPI engine, for which clang would need
# MPI's include paths), the analyses or the results writer. A loader that comes to need one of
# them fails to link here.
list(FILTER coop_sources EXCLUDE REGEX "/src/(sweep|analysis)/|/src/io/results\\.cpp$")

set(COOP_FUZZ_SANITIZERS address,undefined)

add_library(coop_fuzz_lib STATIC ${coop_sources})
target_include_directories(coop_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_features(coop_fuzz_lib PUBLIC cxx_std_20)
target_compile_options(coop_fuzz_lib PRIVATE
  -fsanitize=fuzzer-no-link,${COOP_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -gline-tables-only)
target_link_libraries(coop_fuzz_lib PUBLIC Eigen3::Eigen PRIVATE Boost::boost yaml-cpp fmt::fmt
                      nlohmann_json::nlohmann_json urdfdom::urdfdom_model)
target_compile_definitions(coop_fuzz_lib PRIVATE COOP_VERSION="${PROJECT_VERSION}")

foreach(name IN ITEMS fuzz_scenario fuzz_overrides fuzz_urdf)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE
    -fsanitize=fuzzer,${COOP_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -gline-tables-only)
  target_link_options(${name} PRIVATE
    -fsanitize=fuzzer,${COOP_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined)
  target_link_libraries(${name} PRIVATE coop_fuzz_lib)
endforeach()
target_compile_definitions(fuzz_overrides PRIVATE
  COOP_PAPER_YAML="${PROJECT_SOURCE_DIR}/scenarios/paper.yaml")
