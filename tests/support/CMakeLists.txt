# the seeded packing generator shared by tests and benchmarks
add_library(mcdem_packing random_packing.cpp)
# `#include "support/random_packing.hpp"` resolves from tests/ and from bench/.
target_include_directories(mcdem_packing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mcdem_packing PUBLIC mcdem::integrator)
