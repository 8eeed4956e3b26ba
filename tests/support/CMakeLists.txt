# the seeded packing generator shared by tests and benchmarks
