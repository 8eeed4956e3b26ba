# libFuzzer targets for the input readers; configured by the `fuzz` preset (clang only).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MCDEM_BUILD_FUZZ needs clang (configure with CXX=clang++ or the fuzz preset)")
endif()

foreach(target fuzz_scene fuzz_lammps_data fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mcdem::io)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Coverage feedback from the readers themselves: every project target links mcdem_warnings.
target_compile_options(mcdem_warnings INTERFACE -fsanitize=fuzzer-no-link)
