# the packing generator: its radius distributions and its minimisation
mcdem_add_test_suite(packing_tests
  overlap_relaxation_test.cpp
  radius_distribution_test.cpp)
target_link_libraries(packing_tests PRIVATE mcdem::packing)
