#pragma once
// Grains as a particle file describes them, before the scene assigns materials: each record
// keeps the line it came from, so later checks (a grain outside the walls) can point at it.
#include "kernel/particles.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace mcdem::io {

struct ParticleRecord {
  ParticleInit init;        // material left for the scene to set
  std::uint32_t type = 1;   // LAMMPS atom type; 1 for formats without types
  bool has_density = false; // false: the density comes from the material
  std::size_t line = 0;     // in `source`; 0 for generated grains
};

struct ParticleRecords {
  std::filesystem::path source; // empty for generated grains
  std::vector<ParticleRecord> records;
};

} // namespace mcdem::io
