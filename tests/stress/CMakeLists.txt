# hard cases under both contact models: finite values, energy balance, no tunnelling, the
# time-step bound and the blow-up guard end to end
mcdem_add_test_suite(stress_tests
  coupling_limits_test.cpp
  degenerate_geometry_test.cpp
  glass_cylinder_test.cpp
  large_overlap_test.cpp
  polydispersity_test.cpp
  serial_environment.cpp
  time_step_test.cpp)
target_link_libraries(stress_tests PRIVATE mcdem_packing mcdem::io)
add_dependencies(stress_tests mcdem)
target_compile_definitions(stress_tests PRIVATE MCDEM_EXECUTABLE="$<TARGET_FILE:mcdem>")
