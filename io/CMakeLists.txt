find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt 9 REQUIRED)

add_library(mcdem_io
  csv_particles.cpp
  input_error.cpp
  lammps_data.cpp
  lattice_particles.cpp
  probes.cpp
  progress.cpp
  run_driver.cpp
  scene.cpp
  scene_checks.cpp
  text_lines.cpp
  toml_table.cpp)
add_library(mcdem::io ALIAS mcdem_io)
target_link_libraries(mcdem_io PUBLIC mcdem::integrator tomlplusplus::tomlplusplus fmt::fmt)

add_executable(mcdem command_line.cpp)
target_link_libraries(mcdem PRIVATE mcdem::io CLI11::CLI11)
target_compile_definitions(mcdem PRIVATE MCDEM_VERSION="${PROJECT_VERSION}")
set_target_properties(mcdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
