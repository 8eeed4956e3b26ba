add_library(mcdem_kernel
  cell_grid.cpp
  contact_batch.cpp
  contact_blocks.cpp
  contact_snapshot.cpp
  contact_state.cpp
  effect_registry.cpp
  effects.cpp
  materials.cpp
  multi_contact.cpp
  neighbor_list.cpp
  particles.cpp
  space_filling_order.cpp
  walls.cpp)
add_library(mcdem::kernel ALIAS mcdem_kernel)
target_include_directories(mcdem_kernel PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcdem_kernel PUBLIC OpenMP::OpenMP_CXX mcdem_warnings)
