#pragma once
// Large arrays straight from the operating system, in 2 MiB pages where it allows them
// (kernel/aligned_vector.hpp uses these for arrays of tuning::mapped_array_bytes or more).
//
// A rebuild frees the old list and contact state and makes new ones of about the same sizes. From
// the heap, freed arrays stay resident (glibc keeps freed heap pages), so the process kept each
// rebuild's peak and more; mapped, an array goes back to the system when it is freed. A fresh
// mapping costs a page fault per page on first touch, which on a paravirtualised machine made
// 4 KiB pages several times slower than reused heap pages; a 2 MiB page takes one fault for 512
// of them. Only the 2 MiB-aligned part of a mapping can use such pages, so the mapping starts on
// a 2 MiB boundary; its tail is in ordinary pages, so nothing beyond the array is made resident.
// The tail is made resident when it is mapped, in one call, and so lies on the socket of the
// mapping thread: less than 2 MiB an array, against a fault per 4 KiB page otherwise.
#include <cstddef>

namespace mcdem {

// Whether large arrays are mapped: only where the system gives 2 MiB pages to a mapping that asks
// for them. Transparent huge pages set to "never" would leave the mappings in small pages, whose
// faults cost each rebuild more than the heap's kept memory costs; the heap serves them then.
// Decided once per process from /sys/kernel/mm/transparent_hugepage/enabled, so that every array
// is freed the way it was made.
bool large_arrays_mapped();
// The same decision from that file's text, e.g. "always [madvise] never".
bool huge_pages_on_request(const char* transparent_hugepage_enabled);

// At least `bytes` of zeroed memory aligned to 2 MiB; throws std::bad_alloc when the system has
// none to give.
void* map_array(std::size_t bytes);
// Gives back what map_array(bytes) returned.
void unmap_array(void* pointer, std::size_t bytes) noexcept;

// Gives the heap's free pages back to the system. Reading a particle file makes a small string
// per grain; freed, they leave tens of MB of free heap at 10⁶ grains that glibc keeps resident, and
// that a later peak would add to.
void give_back_free_heap() noexcept;

} // namespace mcdem
