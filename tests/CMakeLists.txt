find_package(GTest REQUIRED)
include(GoogleTest)

add_library(mcdem_test_support INTERFACE)
target_include_directories(mcdem_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mcdem_test_support INTERFACE mcdem::integrator GTest::gtest GTest::gtest_main)

# One executable per layer folder; each folder lists its own sources.
function(mcdem_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mcdem_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

add_subdirectory(laws)
add_subdirectory(kernel)
add_subdirectory(physics)
add_subdirectory(multi_contact)
add_subdirectory(io)
add_subdirectory(cases)
add_subdirectory(hdf5)
add_subdirectory(stress)
add_subdirectory(packing)
