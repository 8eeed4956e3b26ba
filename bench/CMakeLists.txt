find_package(benchmark REQUIRED)

add_library(mcdem_bench_support settled_packing.cpp)
target_link_libraries(mcdem_bench_support PUBLIC mcdem::packing mcdem_packing)

# One Google Benchmark file per stage of the step, in one program.
add_executable(mcdem_stages cell_grid.cpp neighbor_list.cpp contact_forces.cpp multi_contact.cpp
                            integration.cpp step.cpp)
target_link_libraries(mcdem_stages PRIVATE mcdem_bench_support benchmark::benchmark_main)

# The streaming bandwidth and arithmetic rates of the machine it runs on: the bound the stages are
# compared with.
add_executable(machine_bounds machine_bounds.cpp)
target_link_libraries(machine_bounds PRIVATE mcdem_kernel benchmark::benchmark_main)

# What the multiple-contact model costs against the classical step, as a table of ratios.
add_executable(multi_contact_cost multi_contact_cost.cpp)
target_link_libraries(multi_contact_cost PRIVATE mcdem_bench_support)

# Peak resident memory per grain of a run through two rebuilds, and the engine's arrays per grain.
add_executable(memory_per_grain memory_per_grain.cpp)
target_link_libraries(memory_per_grain PRIVATE mcdem_packing)

# What slabs along x of a packing file would exchange per step (docs/beyond-one-machine.md).
add_executable(slab_exchange slab_exchange.cpp)
target_link_libraries(slab_exchange PRIVATE mcdem::io)
