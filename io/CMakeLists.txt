find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
enable_language(C) # FindHDF5 probes the C library with a C compiler
find_package(HDF5 REQUIRED COMPONENTS C)

# A library per folder (docs/architecture.md, "io/ by role"), each linking only the folders it
# includes, which come before it here.
add_library(mcdem_io_files
  files/hdf5_file.cpp
  files/input_error.cpp
  files/input_file.cpp
  files/whole_file.cpp)
# toml++ for every library above files/, so that they all compile with its definitions and can
# share one precompiled header (below).
target_link_libraries(mcdem_io_files PUBLIC mcdem::kernel ${HDF5_C_LIBRARIES}
                                            tomlplusplus::tomlplusplus)
target_include_directories(mcdem_io_files PUBLIC ${HDF5_C_INCLUDE_DIRS})

add_library(mcdem_io_system
  system/interrupt.cpp
  system/memory_limit.cpp
  system/wait_policy.cpp)
target_link_libraries(mcdem_io_system PUBLIC mcdem::kernel)

add_library(mcdem_io_particles
  particles/csv_particles.cpp
  particles/lammps_data.cpp
  particles/lammps_data_writer.cpp
  particles/lattice_particles.cpp
  particles/text_lines.cpp)
target_link_libraries(mcdem_io_particles PUBLIC mcdem_io_files)

add_library(mcdem_io_output
  output/cell_measures.cpp
  output/coordination.cpp
  output/frame_fields.cpp
  output/hdf5_frames.cpp
  output/probes.cpp
  output/run_summary.cpp
  output/xdmf.cpp)
target_link_libraries(mcdem_io_output PUBLIC mcdem_io_files mcdem::integrator
                                             tomlplusplus::tomlplusplus)

# What `mcdem analyze` reads back from a run's frames and probes and measures there.
add_library(mcdem_io_analysis
  analysis/compression.cpp
  analysis/contact_measures.cpp
  analysis/frames_reader.cpp
  analysis/least_squares.cpp)
target_link_libraries(mcdem_io_analysis PUBLIC mcdem_io_output)

add_library(mcdem_io_checkpoint
  checkpoint/checkpoint.cpp
  checkpoint/checkpoint_checks.cpp
  checkpoint/run_identity.cpp
  checkpoint/scene_fingerprint.cpp)
target_link_libraries(mcdem_io_checkpoint PUBLIC mcdem_io_files mcdem::integrator
                                                 tomlplusplus::tomlplusplus)

add_library(mcdem_io_scene
  scene/frame_output_settings.cpp
  scene/scene.cpp
  scene/scene_checks.cpp
  scene/scene_control.cpp
  scene/scene_domain.cpp
  scene/toml_table.cpp)
target_link_libraries(mcdem_io_scene PUBLIC mcdem_io_output mcdem_io_particles mcdem_io_system
                                            tomlplusplus::tomlplusplus)

add_library(mcdem_io
  app/analyze_command.cpp
  app/output_folder.cpp
  app/pack_command.cpp
  app/progress.cpp
  app/run_driver.cpp
  app/start_warnings.cpp)
add_library(mcdem::io ALIAS mcdem_io)
target_link_libraries(mcdem_io PUBLIC mcdem_io_scene mcdem_io_checkpoint mcdem_io_analysis
                                      mcdem::packing)
# The figures of `mcdem analyze`, drawn by the script in the source tree.
set_source_files_properties(app/analyze_command.cpp PROPERTIES COMPILE_DEFINITIONS
  MCDEM_PLOT_ANALYSIS_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_analysis.py")

# `mcdem fit`: the measured curve, its match with the scene's, the search, the fit's folder.
add_library(mcdem_io_fit
  fit/curve_match.cpp
  fit/fit_command.cpp
  fit/fit_folder.cpp
  fit/levenberg_marquardt.cpp
  fit/measured_curve.cpp)
target_link_libraries(mcdem_io_fit PUBLIC mcdem_io)
target_compile_definitions(mcdem_io_fit
                           PRIVATE MCDEM_PLOT_FIT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_fit.py")

add_executable(mcdem app/command_line.cpp)
target_link_libraries(mcdem PRIVATE mcdem::io mcdem_io_fit CLI11::CLI11)
target_compile_definitions(mcdem PRIVATE MCDEM_VERSION="${PROJECT_VERSION}")
set_target_properties(mcdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(MCDEM_PRECOMPILE_HEADERS)
  # toml++, fmt, HDF5 and the standard headers the readers and writers share, parsed once for io/
  # instead of once per file.
  target_precompile_headers(mcdem_io_files PRIVATE <toml++/toml.h> <hdf5.h> <fmt/format.h>
                            <algorithm> <cmath> <cstdint> <filesystem> <optional> <string>
                            <string_view> <vector>)
  # Every library above files/ (system/ stands beside it and needs none of these headers).
  foreach(library mcdem_io_particles mcdem_io_output mcdem_io_analysis mcdem_io_checkpoint mcdem_io_scene mcdem_io
                  mcdem_io_fit)
    target_precompile_headers(${library} REUSE_FROM mcdem_io_files)
  endforeach()
endif()
