# HDF5 frames, XDMF, checkpoints and interrupts (issue 6), part of mcdem_io.
find_package(HDF5 REQUIRED COMPONENTS C)
target_sources(mcdem_io PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/checkpoint.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_output_settings.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hdf5_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hdf5_frames.cpp
  ${CMAKE_CURRENT_LIST_DIR}/interrupt.cpp
  ${CMAKE_CURRENT_LIST_DIR}/xdmf.cpp)
target_include_directories(mcdem_io PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(mcdem_io PUBLIC ${HDF5_C_LIBRARIES})
target_compile_definitions(mcdem_io PUBLIC ${HDF5_C_DEFINITIONS})
