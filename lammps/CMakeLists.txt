# mcdem's contact models as LAMMPS styles (docs/lammps.md), against Debian's liblammps and the
# source tree of the same version, for the headers the -dev package lacks (tools/setup-lammps).
set(MCDEM_LAMMPS_SOURCE "" CACHE PATH
    "The source tree of the linked LAMMPS version (tools/setup-lammps fetches Debian's)")
if(NOT EXISTS "${MCDEM_LAMMPS_SOURCE}/src/fix_neigh_history.h")
  message(FATAL_ERROR "MCDEM_LAMMPS needs MCDEM_LAMMPS_SOURCE, the source tree of the linked "
                      "LAMMPS (no src/fix_neigh_history.h under \"${MCDEM_LAMMPS_SOURCE}\"); "
                      "tools/setup-lammps fetches it")
endif()
find_package(LAMMPS REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

# The engine's law tables and walls, position-independent so that the plugin can hold them too.
add_library(mcdem_lammps_laws OBJECT ${PROJECT_SOURCE_DIR}/kernel/materials.cpp
            ${PROJECT_SOURCE_DIR}/kernel/model/registry.cpp
            ${PROJECT_SOURCE_DIR}/kernel/model/model_choice.cpp
            ${PROJECT_SOURCE_DIR}/kernel/walls.cpp ${PROJECT_SOURCE_DIR}/kernel/servo.cpp)
target_include_directories(mcdem_lammps_laws PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcdem_lammps_laws PUBLIC fmt::fmt OpenMP::OpenMP_CXX mcdem_warnings)

# The styles see the source tree's headers before the installed ones, which are the same files
# for the classes both have; LAMMPS bundles its own fmt, which the styles therefore never mix
# with the system's.
add_library(mcdem_lammps_styles OBJECT pair_mcdem.cpp pair_mcdem_induced.cpp fix_mcdem_wall.cpp
                                       fix_mcdem_contacts.cpp)
target_include_directories(mcdem_lammps_styles BEFORE PUBLIC ${MCDEM_LAMMPS_SOURCE}/src)
target_include_directories(mcdem_lammps_styles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcdem_lammps_styles PUBLIC LAMMPS::lammps MPI::MPI_CXX OpenMP::OpenMP_CXX
                                                 mcdem_warnings)
set_target_properties(mcdem_lammps_laws mcdem_lammps_styles PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)

add_executable(lmp_mcdem lmp_mcdem.cpp mcdem_styles.cpp)
target_link_libraries(lmp_mcdem PRIVATE mcdem_lammps_styles mcdem_lammps_laws fmt::fmt)

add_library(mcdem_plugin MODULE mcdem_plugin.cpp)
set_target_properties(mcdem_plugin PROPERTIES PREFIX "")
target_link_libraries(mcdem_plugin PRIVATE mcdem_lammps_styles mcdem_lammps_laws fmt::fmt)

if(MCDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
