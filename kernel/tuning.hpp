#pragma once
// Every size the engine's speed was tuned by, in one place: what each controls, the value, and
// the benchmark that chose it (build/bench/…; docs/performance.md has the current numbers). The
// values were measured on a 2-core AMD EPYC with AVX-512 (the -march=native build of
// tools/setup); on another machine rerun the named benchmark before changing one. None of them
// changes a result: every one only regroups independent work.
#include <cstddef>

namespace mcdem::tuning {

// Grains per contact block, aimed at: a pair with both grains in one block is evaluated once, for
// both (kernel/contact_blocks.hpp), and blocks are the unit handed to threads. Large enough that
// most pairs fall inside a block (grains are in Morton order, so a block is a compact lump), small
// enough that a few dozen blocks share the cores of a 10⁵-grain run.
// Benchmark: mcdem_stages --benchmark_filter='step/hertz_mindlin/grains:100000'
inline constexpr std::size_t contact_block_grains = 2048;

// The block count is a multiple of this (the blocks grow or shrink from the size aimed at to
// make it so), so that 2, 4 or 8 threads of the static schedule get equal numbers of blocks:
// blocks of exactly 2048 would cut 10⁴ grains into five, three for one thread and two for the
// other, and 10⁵ grains into 49.
// Benchmark: mcdem_stages --benchmark_filter='step/hertz_mindlin/grains:(10000|100000)' on 1 and
// 2 threads
inline constexpr std::size_t contact_block_multiple = 8;

// Grains per batch of the force loop (kernel/contact_forces.hpp): their few thousand contact
// items and the batch's arrays stay in the L2 cache between the passes over them.
// Benchmark: mcdem_stages --benchmark_filter='contact_forces/hertz_mindlin/grains:100000'
inline constexpr std::size_t contact_batch_grains = 256;

// How many items ahead the scalar passes of the classical loop ask for a partner's centre,
// radius and motion (kernel/contact_batch.cpp), so that they have arrived from memory when the
// pass gets there: at 10⁵ grains the step waits on those loads. 32 measured faster than 8 and 16,
// and no slower than 64.
// Benchmark: bench/peers/run_peers.py (200 steps of a 10⁵-grain packing), mcdem's time
inline constexpr std::size_t partner_prefetch_distance = 32;

// Cells of the grid per chunk of the neighbour rows' one pass (kernel/neighbor_list.cpp): the
// unit the threads share out; each thread appends its chunks' rows to its own buffer, in cell
// order, and notes where each chunk's rows begin, so that they are copied into place once every
// row's length is known. Enough chunks (about 80 at 10⁵ grains) for the threads to share, few
// enough that noting their places costs nothing.
// Benchmark: mcdem_stages --benchmark_filter='neighbor_list_build/grains:100000'
inline constexpr std::size_t neighbor_chunk_cells = 512;

// Targets of one grain's multiple-contact sums taken at a time (kernel/multi_contact.cpp): a
// fixed trip count that the compiler turns into whole vector instructions (8 doubles: one
// AVX-512 register), with no remainder loop for the short rows of a dense packing.
// Benchmark: mcdem_stages --benchmark_filter='multi_contact_stage/lagged'
inline constexpr std::size_t multi_contact_target_lanes = 8;

// A grain's last chunk of at most this many targets is taken at half width: two in five grains of
// a settled packing have 9 to 12 row entries, and a half-width instruction costs half as much on
// cores that split the wide ones (AMD's Zen 4): 3 % of the sums stage.
// Benchmark: mcdem_stages --benchmark_filter='multi_contact_stage/lagged'
inline constexpr std::size_t multi_contact_half_lanes = multi_contact_target_lanes / 2;

// The same two widths for the mixed-precision sums, whose terms are floats: 16 fill one AVX-512
// register, and each target's double sum then takes two.
// Benchmark: mcdem_stages --benchmark_filter='multi_contact_stage/lagged_mixed'
inline constexpr std::size_t multi_contact_mixed_target_lanes = 16;
inline constexpr std::size_t multi_contact_mixed_half_lanes = multi_contact_mixed_target_lanes / 2;

// Loops over fewer indices than this run on the calling thread: for a few thousand grains a
// parallel region costs about what it saves, and on a busy machine its spinning workers take
// cores from other processes (kernel/parallel.hpp; tests lower it to exercise the threads).
// Benchmark: mcdem_stages --benchmark_filter='step/hertz_mindlin/grains:10000/threads:2'
inline constexpr std::size_t minimum_parallel_count = 4096;

// Arrays of at least this many bytes are mapped from the operating system on their own, in
// 2 MiB pages (kernel/mapped_arrays.hpp), instead of coming from the heap: freed, their memory
// goes back, so a rebuild's freed list and contact state do not stay resident. One huge page: a
// smaller array could use none, and would pay a small page's fault per 4 KiB each time it is
// made again. At 10⁶ grains every per-grain and per-entry array is above it; at 10⁵ the
// per-entry arrays and the larger per-grain ones.
// Benchmark: memory_per_grain 1000000 2 (peak and the rebuilds' time), mcdem_stages
// --benchmark_filter='cell_grid_build'
inline constexpr std::size_t mapped_array_bytes = std::size_t{2} << 20;

} // namespace mcdem::tuning
