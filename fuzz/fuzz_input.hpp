#pragma once
// Shared by the fuzz targets: the readers take files, so each input is written to a file of its
// own in a per-process folder, which outlives the run only if the fuzzer is killed.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace mcdem::fuzz {

inline std::filesystem::path input_file(const char* name, const std::uint8_t* data,
                                        std::size_t size) {
  static const std::filesystem::path folder = [] {
    auto path = std::filesystem::temp_directory_path() /
                ("mcdem_fuzz_" + std::to_string(static_cast<long>(getpid())));
    std::filesystem::create_directories(path);
    return path;
  }();
  const auto file = folder / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

} // namespace mcdem::fuzz
