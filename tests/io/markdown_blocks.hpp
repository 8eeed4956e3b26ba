#pragma once
// The first ```toml block of a Markdown page, for the tests that run what the pages print.
#include <filesystem>
#include <fstream>
#include <string>

namespace mcdem::io::testing {

inline std::string first_toml_block(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string text, line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "```toml")
      inside = true;
    else if (inside && line == "```")
      break;
    else if (inside)
      text += line + "\n";
  }
  return text;
}

} // namespace mcdem::io::testing
