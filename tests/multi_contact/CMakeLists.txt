mcdem_add_test_suite(multi_contact_tests
  boussinesq_test.cpp
  plate_squeeze_test.cpp
  coupling_test.cpp
  degenerate_geometry_test.cpp
  block_forces_test.cpp
  mixed_precision_test.cpp)
target_link_libraries(multi_contact_tests PRIVATE mcdem_packing)
