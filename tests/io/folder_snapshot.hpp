#pragma once
// Every file under a folder with its contents, to assert that a refused command left the folder
// exactly as it was.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace mcdem::io::testing {

using FolderSnapshot = std::map<std::filesystem::path, std::string>;

inline FolderSnapshot snapshot(const std::filesystem::path& folder) {
  FolderSnapshot files;
  if (!std::filesystem::exists(folder)) return files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    files[std::filesystem::relative(entry.path(), folder)] = s.str();
  }
  return files;
}

} // namespace mcdem::io::testing
