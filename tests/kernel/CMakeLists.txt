# cell grid and neighbour lists against a brute-force oracle, reordering, invariances
mcdem_add_test_suite(kernel_tests
  action_reaction_test.cpp
  contact_blocks_test.cpp
  loop_failure_test.cpp
  materials_test.cpp
  blow_up_test.cpp
  neighbor_list_test.cpp
  neutral_effects_test.cpp
  mapped_arrays_test.cpp
  packing_test.cpp
  parallel_count_test.cpp
  parallel_rebuild_test.cpp
  periodic_cell_test.cpp
  reorder_test.cpp
  serial_environment.cpp
  stage_timer_test.cpp
  stress_control_test.cpp
  thread_invariance_test.cpp
  time_step_test.cpp
  wall_motion_test.cpp)
target_link_libraries(kernel_tests PRIVATE mcdem_packing)
