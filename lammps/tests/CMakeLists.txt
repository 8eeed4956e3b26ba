# The styles against LAMMPS' own granular pair, against `mcdem run` at 1, 2 and 4 ranks (the
# hydrogel case and a periodic packing, each with the classical and the multiple-contact model,
# lagged and iterated; the packing also with rolling resistance and with a Hooke spring), and on
# bad decks (lammps/tests/*.py, with Debian's python3 for h5py).
# They start MPI runs of their own, so they run one at a time.
set(data ${PROJECT_SOURCE_DIR}/cases/hydrogel-compression/data/hydrogel-514.data)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME lammps_granular_agreement
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/granular_agreement.py
                 $<TARGET_FILE:lmp_mcdem> ${data} ${work}/granular)
foreach(model classical lagged iterated)
  add_test(NAME lammps_hydrogel_${model}_agreement
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hydrogel_agreement.py
                   $<TARGET_FILE:mcdem> $<TARGET_FILE:lmp_mcdem> ${work}/hydrogel-${model} ${model}
                   1 2 4)
  list(APPEND agreement_tests lammps_hydrogel_${model}_agreement)
endforeach()
# The periodic packing also with the other laws.
foreach(model classical lagged iterated rolling hooke)
  add_test(NAME lammps_periodic_${model}_agreement
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/periodic_agreement.py
                   $<TARGET_FILE:mcdem> $<TARGET_FILE:lmp_mcdem> ${work}/periodic-${model} ${model}
                   1 2 4)
  list(APPEND agreement_tests lammps_periodic_${model}_agreement)
endforeach()
add_test(NAME lammps_bad_input
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.py
                 $<TARGET_FILE:lmp_mcdem> ${data} ${work}/bad)
set_tests_properties(lammps_granular_agreement ${agreement_tests} lammps_bad_input
                     PROPERTIES RUN_SERIAL TRUE LABELS lammps)
# The plugin, loaded as the PLUGIN package would and run on the hydrogel deck, against the
# launcher's run of the same deck.
add_executable(mcdem_plugin_loader plugin_loader.cpp)
target_include_directories(mcdem_plugin_loader BEFORE PRIVATE ${MCDEM_LAMMPS_SOURCE}/src)
target_link_libraries(mcdem_plugin_loader PRIVATE LAMMPS::lammps MPI::MPI_CXX ${CMAKE_DL_LIBS})
add_test(NAME lammps_plugin
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plugin_check.py
                 $<TARGET_FILE:mcdem_plugin_loader> $<TARGET_FILE:mcdem_plugin>
                 $<TARGET_FILE:lmp_mcdem> ${work}/plugin)
set_tests_properties(lammps_plugin PROPERTIES RUN_SERIAL TRUE LABELS lammps)
# What the tests run, built with them.
add_custom_target(mcdem_lammps_tests DEPENDS lmp_mcdem mcdem mcdem_plugin mcdem_plugin_loader)
