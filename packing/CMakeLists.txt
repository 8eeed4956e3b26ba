# The generator of `mcdem pack`: random radii and centres, then a minimisation and a settling run.
add_library(mcdem_packing_generator
  overlap_relaxation.cpp
  packing_generator.cpp
  packing_measures.cpp
  radius_distribution.cpp
  random_placement.cpp)
add_library(mcdem::packing ALIAS mcdem_packing_generator)
target_link_libraries(mcdem_packing_generator PUBLIC mcdem::integrator)
