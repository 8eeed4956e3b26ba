find_package(GTest REQUIRED)
include(GoogleTest)

add_library(mcdem_test_support INTERFACE)
target_include_directories(mcdem_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdem_test_support INTERFACE mcdem::integrator GTest::gtest GTest::gtest_main)

# GoogleTest, fmt and the standard headers most test files include, parsed once for all the suites
# instead of once per file: parsing them is about 1 s of CPU of the 1 to 4 s a test file takes to
# compile.
if(MCDEM_PRECOMPILE_HEADERS)
  # The suites differ only in definitions none of these headers reads, so one header serves all.
  file(CONFIGURE OUTPUT test_headers.cpp CONTENT "")
  add_library(mcdem_test_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_headers.cpp)
  target_link_libraries(mcdem_test_headers PRIVATE mcdem_test_support)
  target_precompile_headers(mcdem_test_headers PRIVATE <gtest/gtest.h> <fmt/format.h> <algorithm>
                            <cmath> <filesystem> <fstream> <numbers> <sstream> <string> <vector>)
endif()

# One executable per layer folder; each folder lists its own sources.
function(mcdem_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mcdem_test_support)
  if(MCDEM_PRECOMPILE_HEADERS)
    target_precompile_headers(${name} REUSE_FROM mcdem_test_headers)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

add_subdirectory(laws)
add_subdirectory(kernel)
add_subdirectory(physics)
add_subdirectory(multi_contact)
add_subdirectory(io)
add_subdirectory(fit)
add_subdirectory(cases)
add_subdirectory(hdf5)
add_subdirectory(stress)
add_subdirectory(packing)

# The corpus of hostile inputs in hostile/, replayed against the executable: a case that ends
# with another exit status or message than hostile/expected.txt gives it, a refused case that
# changed its folder, any signal, any run over 30 s or 3 GiB fails (tools/replay_hostile.py).
# Sanitizer builds reserve more address space than any limit: their peak memory is checked only.
set(replay_limits)
if(MCDEM_SANITIZE)
  set(replay_limits --no-address-limit)
endif()
add_test(NAME hostile_replay
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/replay_hostile.py
                 --mcdem $<TARGET_FILE:mcdem> --corpus ${CMAKE_CURRENT_SOURCE_DIR}/hostile
                 ${replay_limits})
set_tests_properties(hostile_replay PROPERTIES LABELS hostile TIMEOUT 1200)

# The force stages' vector loops, every model's, still compiled to vector code
# (tools/check_vector_loops.py). Only an optimised build for AVX-512, where all of them vectorise:
# an unoptimised or instrumented build vectorises nothing, for SSE alone GCC judges the law's loop
# not worth vectorising for any model, and for AVX2 (-march=x86-64-v3) it leaves 9 of the 80
# scalar: the multiple-contact model's with rolling resistance (and Walton-Braun's with friction
# and rolling) for several materials, whose pair constants it would gather.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT MCDEM_SANITIZE)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "${CMAKE_CXX_FLAGS}")
  if(MCDEM_NATIVE)
    string(APPEND CMAKE_REQUIRED_FLAGS " -march=native")
  endif()
  unset(MCDEM_TARGET_HAS_AVX512 CACHE) # the flags may have changed since the last configure
  set(avx512_probe "#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }")
  check_cxx_source_compiles("${avx512_probe}" MCDEM_TARGET_HAS_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(MCDEM_TARGET_HAS_AVX512)
    add_test(NAME vector_loops
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_vector_loops.py
                     $<TARGET_FILE:mcdem>)
    set_tests_properties(vector_loops PROPERTIES LABELS vector_loops)
  endif()
endif()
