cmake_minimum_required(VERSION 3.25)
project(troupe VERSION 0.1.0 DESCRIPTION "Client-server simulator for minimalist multi-robot systems" LANGUAGES CXX)

option(TROUPE_BUILD_TESTS "Build the GoogleTest unit tests and ctest scenarios" ON)
option(TROUPE_BUILD_BENCHMARKS "Build the benchmarks behind 'tools/troupe bench'" ON)
option(TROUPE_BUILD_JAVA "Build the Java jar of the LCM types (for lcm-spy)" ON)
option(TROUPE_WARNINGS_AS_ERRORS "Make compiler warnings errors (CI does)" OFF)
option(TROUPE_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; tests/fuzz)" OFF)
option(TROUPE_BUILD_PYTHON "Build troupe_engine, the in-process trial library for Python (pybind11)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Bit-for-bit repeatable trials need the compiler not to fuse a*b+c differently
# from one build site to another.
add_compile_options(-ffp-contract=off)

# Debug information names the sources relative to the clone, not by absolute path, so that
# two clones compile the same objects: a compiler cache then serves the sanitizer and fuzz
# builds of one clone from another's (ccache leaves the build directory out of its hash with
# this flag).
add_compile_options("-fdebug-prefix-map=${PROJECT_SOURCE_DIR}=.")

# The libraries are linked into the Python extension module too, so they are
# position-independent; without semantic interposition the compiler still
# inlines and calls them directly, as in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
pkg_check_modules(LIBCRYPTO REQUIRED IMPORTED_TARGET libcrypto)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)       # floor-plan images: PNG
pkg_check_modules(NETPBM REQUIRED IMPORTED_TARGET netpbm)    # floor-plan images: PBM/PGM/PPM/PAM
find_program(LCM_GEN lcm-gen REQUIRED)

# The scripts the programs start live beside them, in bin/../share/troupe, in
# the build tree as in an installed one: no source path is baked into a binary.
set(TROUPE_SHARE_DIR ${CMAKE_BINARY_DIR}/share/troupe)
foreach(script in_netns.sh plot_results.py)
  configure_file(tools/${script} ${TROUPE_SHARE_DIR}/${script} COPYONLY)
endforeach()

include(GNUInstallDirs)

add_subdirectory(proto_lcm)
add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools/inprocess)
add_subdirectory(tools/runner)
add_subdirectory(tools/viewer)
if(TROUPE_BUILD_PYTHON)
  add_subdirectory(client/python/engine)
endif()

if(TROUPE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(TROUPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TROUPE_BUILD_BENCHMARKS)
  add_subdirectory(tools/bench)
endif()

install(TARGETS troupe-server troupe-robot troupe-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS tools/in_netns.sh tools/plot_results.py DESTINATION ${CMAKE_INSTALL_DATADIR}/troupe)
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/troupe/worlds)
install(DIRECTORY tools/experiments/ DESTINATION ${CMAKE_INSTALL_DATADIR}/troupe/experiments)

# Warnings, target by target (the LCM types' generated headers come in as
# system headers, so their warnings are not ours).
set(TROUPE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's -Wrestrict misfires inside std::string at -O2 and above (GCC bug 105329);
  # -Wmaybe-uninitialized fires inside LCM's generated decode functions where they
  # are inlined into our code: shown, but not an error.
  # Its -Wmissing-field-initializers also flags C++20 designated initializers that
  # leave members to their defaults, which is what they are for (fixed in GCC 13).
  list(APPEND TROUPE_WARNINGS -Wno-restrict -Wno-error=maybe-uninitialized -Wno-missing-field-initializers)
endif()
if(TROUPE_WARNINGS_AS_ERRORS)
  list(APPEND TROUPE_WARNINGS -Werror)
endif()
foreach(target troupe_core troupe_trial troupe_server_io troupe-server troupe-import-stage troupe_client troupe_control troupe-robot
               troupe_inprocess troupe_trial_picture troupe_runner troupe-run troupe_viewer_frame troupe_viewer troupe-view troupe_engine
               troupe-bench-core troupe-bench-controllers troupe-bench-soak troupe-bench-lcm-floor troupe-bench-round
               troupe-scripted-robot troupe_unit_tests troupe_scenario_tests)
  if(TARGET ${target})
    target_compile_options(${target} PRIVATE ${TROUPE_WARNINGS})
  endif()
endforeach()
