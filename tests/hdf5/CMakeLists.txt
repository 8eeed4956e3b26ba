# tests of the HDF5 frames, XDMF, contact network, stress, checkpoints and restarts
mcdem_add_test_suite(hdf5_tests
  analyze_refusal_test.cpp
  analyze_test.cpp
  checkpoint_test.cpp
  contact_record_test.cpp
  frames_test.cpp
  hostile_checkpoint_test.cpp
  hostile_restart_test.cpp
  paraview_test.cpp
  run_test.cpp)
target_link_libraries(hdf5_tests PRIVATE mcdem::io mcdem_packing)
add_dependencies(hdf5_tests mcdem)
target_compile_definitions(hdf5_tests PRIVATE MCDEM_EXECUTABLE="$<TARGET_FILE:mcdem>"
                           CHECK_FRAMES_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/check_frames.py"
                           PARAVIEW_READERS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/paraview_readers.py"
                           SYSTEM_PYTHON="/usr/bin/python3")
