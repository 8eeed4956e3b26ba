# each contact law against its closed form
mcdem_add_test_suite(laws_tests
  contact_law_test.cpp
  hertz_test.cpp
  materials_test.cpp
  mindlin_test.cpp
  rolling_resistance_test.cpp
  viscous_damping_test.cpp)
