cmake_minimum_required(VERSION 3.25)
project(mcdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(MCDEM_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)
option(MCDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MCDEM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MCDEM_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
option(MCDEM_LAMMPS "Build the LAMMPS styles of lammps/ and their launcher (tools/setup-lammps)" OFF)
# ccache caches no file built with a precompiled header unless its sloppiness says so, and a cached
# build needs none: where the compiler launcher is ccache they are off.
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(precompile_default OFF)
else()
  set(precompile_default ON)
endif()
option(MCDEM_PRECOMPILE_HEADERS "Precompile the third-party headers of the readers and the tests"
       ${precompile_default})

find_package(OpenMP REQUIRED)
find_package(fmt 9 REQUIRED)
# The principal values of the outputs' 3×3 tensors (kernel/contact_tensors.cpp).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(mcdem_warnings INTERFACE)
target_compile_options(mcdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
# Both sides of a pair must round identically; contraction into FMA may differ between call sites.
target_compile_options(mcdem_warnings INTERFACE -ffp-contract=off)
# Neither changes a result in the default floating-point environment; both let the vectoriser
# turn the branch-free selects and square roots of the multiple-contact sums into SIMD.
target_compile_options(mcdem_warnings INTERFACE -fno-math-errno -fno-trapping-math)
if(MCDEM_NATIVE)
  target_compile_options(mcdem_warnings INTERFACE -march=native)
endif()
if(MCDEM_SANITIZE)
  target_compile_options(mcdem_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  # Linked as position-dependent executables: as PIE each start relocates about a million
  # pointers in the sanitizers' metadata, 0.15 s of CPU of the 0.35 s an instrumented `mcdem
  # --version` takes, and the sanitizer suite starts its programs about a thousand times.
  target_link_options(mcdem_warnings INTERFACE -fsanitize=address,undefined -no-pie)
endif()

add_subdirectory(kernel)
add_subdirectory(integrator)
add_subdirectory(packing)
add_subdirectory(io)
# The seeded packing generator serves the tests and the benchmarks alike.
add_subdirectory(tests/support)
if(MCDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MCDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MCDEM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MCDEM_LAMMPS)
  add_subdirectory(lammps)
endif()
