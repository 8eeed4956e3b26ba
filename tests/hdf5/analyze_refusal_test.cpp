// `mcdem analyze` refuses what is not a run's frames, with exit status 2, the file and the
// dataset named, and writes nothing: a folder without frames, a file that is not HDF5, HDF5 that
// is not mcdem's, frames without the contact network, a dataset of the wrong shape, out-of-range
// rows, NaN, a frame that does not exist, a wall that is not there, a bad probes.csv, and an
// earlier analysis without --overwrite. Then the figures, drawn headless where matplotlib is
// (skipped without it, a failure under CI=true).
#include "tests/hdf5/hand_made_frames.hpp"
#include "tests/io/mcdem_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace mcdem;
using namespace mcdem::io::testing;
namespace h5 = mcdem::io::hdf5;

namespace {

HandFrames small_frames() {
  HandFrames h;
  h.radius = {1e-3, 1e-3, 1.1e-3};
  h.frames = {{{0, 1, {0, 0, 0.2}, 1e-5, 1e-5}, {1, 2, {0.1, 0, 0}, 2e-5, 2e-5}},
              {{0, 2, {0, 0.3, 0}, 3e-5, 3e-5}}};
  h.wall_contacts = {{2}, {0, 1}};
  h.walls.push_back({"top", {0, 0, -1}, {{0, 0, 0.01}, {0, 0, 0.009}}, {{}, {0, 0, 0.1}}});
  return h;
}

bool has_analysis(const ScratchFolder& folder) {
  return std::filesystem::exists(folder.path() / "analysis.csv") ||
         std::filesystem::exists(folder.path() / "analysis.toml");
}

void expect_refused(const ScratchFolder& folder, const std::string& arguments,
                    std::initializer_list<std::string_view> parts) {
  const Outcome outcome = run_mcdem(folder, arguments);
  EXPECT_EQ(outcome.status, 2) << arguments << "\n" << outcome.err;
  EXPECT_EQ(outcome.err.rfind("mcdem: ", 0), 0u) << outcome.err;
  for (auto part : parts)
    EXPECT_NE(outcome.err.find(part), std::string::npos) << outcome.err << "\nwanted: " << part;
  EXPECT_FALSE(has_analysis(folder)) << arguments << ": a refusal writes nothing";
}

// The hand-made frames with one change made through the HDF5 API.
void write_changed(const ScratchFolder& folder, const std::function<void(hid_t)>& change) {
  const auto file = folder.path() / "frames.h5";
  write_hand_made_frames(file, small_frames());
  const h5::Handle f = h5::open_file(file, true);
  change(f.get());
}

void replace_doubles(hid_t root, const std::string& name, const std::vector<hsize_t>& dims,
                     const std::vector<double>& values) {
  h5::remove_link(root, name);
  h5::write_fixed(root, name, H5T_NATIVE_DOUBLE, dims, values.data());
}

TEST(AnalyzeRefusal, WhatIsNotARunsFrames) {
  ScratchFolder folder;
  expect_refused(folder, "analyze nowhere", {"nowhere", "no such folder or frames file"});
  expect_refused(folder, "analyze .", {"holds no frames.h5", "[output.frames]"});
  folder.write("text.h5", "step,time\n1,2\n");
  expect_refused(folder, "analyze text.h5", {"text.h5", "cannot be read as HDF5"});
  { h5::create_file(folder.path() / "empty.h5"); }
  expect_refused(folder, "analyze empty.h5", {"empty.h5", "attribute format"});
}

TEST(AnalyzeRefusal, DatasetsOfTheWrongKind) {
  const struct {
    const char* what;
    std::function<void(hid_t)> change;
    std::vector<std::string_view> parts;
  } cases[] = {
      {"no contacts",
       [](hid_t root) { h5::remove_link(root, "contacts"); },
       {"frames.h5: contacts: is missing", "\"contacts\""}},
      {"other version",
       [](hid_t root) {
         H5Adelete(root, "version");
         h5::write_attribute<std::uint32_t>(root, "version", 7);
       },
       {"attribute version", "is 7"}},
      {"no radius",
       [](hid_t root) { h5::remove_link(root, "particles/radius"); },
       {"particles/radius: is missing"}},
      {"forces of two components",
       [](hid_t root) {
         replace_doubles(root, "contacts/normal_force", {3, 2}, {0, 0, 0, 0, 0, 0});
       },
       {"contacts/normal_force: has shape [3, 2], not [at least 3, 3]"}},
      {"overlap nan",
       [](hid_t root) {
         replace_doubles(root, "contacts/overlap", {3}, {1e-5, std::nan(""), 1e-5});
       },
       {"contacts/overlap: value 1 is nan"}},
      {"radius negative",
       [](hid_t root) {
         replace_doubles(root, "particles/radius", {3}, {1e-3, -1e-3, 1e-3});
       },
       {"particles/radius: row 1 is -0.001"}},
      {"wall point infinite",
       [](hid_t root) {
         replace_doubles(root, "walls/point", {2, 1, 3}, {0, 0, 0.01, 0, 0, INFINITY});
       },
       {"walls/point: value 5 is inf"}},
      {"pair row out of range",
       [](hid_t root) {
         const std::uint32_t rows[6] = {0, 1, 1, 9, 0, 2};
         h5::remove_link(root, "contacts/pair_row");
         h5::write_fixed(root, "contacts/pair_row", H5T_NATIVE_UINT32, {3, 2}, rows);
       },
       {"contacts/pair_row: row 1 joins rows 1 and 9"}},
      {"frames past the rows",
       [](hid_t root) {
         const std::uint64_t count[2] = {2, 5};
         h5::remove_link(root, "contacts/frame_count");
         h5::write_fixed(root, "contacts/frame_count", H5T_NATIVE_UINT64, {2}, count);
       },
       {"contacts/frame_count: frame 1 ends at row 7, past the 3 rows"}},
      {"wall contact of an unknown grain",
       [](hid_t root) {
         const std::uint32_t tags[3] = {3, 1, 40};
         h5::remove_link(root, "wall_contacts/grain");
         h5::write_fixed(root, "wall_contacts/grain", H5T_NATIVE_UINT32, {3}, tags);
       },
       {"wall_contacts/grain: row 2 names grain 40, which particles/tag does not hold"}},
      {"more wall names than walls",
       [](hid_t root) {
         h5::remove_link(root, "walls/name");
         h5::write_strings(root, "walls/name", {"top", "floor"});
       },
       {"walls/name: does not hold one name per wall (1)"}},
      {"no wall contacts",
       [](hid_t root) { h5::remove_link(root, "wall_contacts"); },
       {"wall_contacts/frame_start: is missing"}},
      {"forces as text",
       [](hid_t root) {
         h5::remove_link(root, "contacts/overlap");
         h5::write_strings(root, "contacts/overlap", {"a", "b", "c"});
       },
       {"contacts/overlap: cannot be read as numbers"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    ScratchFolder folder;
    write_changed(folder, c.change);
    const Outcome outcome = run_mcdem(folder, "analyze . --no-figures");
    EXPECT_EQ(outcome.status, 2) << outcome.err;
    for (auto part : c.parts)
      EXPECT_NE(outcome.err.find(part), std::string::npos) << outcome.err << "\nwanted: " << part;
    EXPECT_FALSE(has_analysis(folder));
  }
}

TEST(AnalyzeRefusal, OptionsAndFoldersThatDoNotFit) {
  ScratchFolder folder;
  write_hand_made_frames(folder.path() / "frames.h5", small_frames());
  expect_refused(folder, "analyze . --frame 2", {"--frame 2", "frames.h5 holds 2 frames (0 to 1)"});
  expect_refused(folder, "analyze . --wall lid", {"--wall lid", "its walls: top"});
  expect_refused(folder, "analyze . --bin-width 0", {"--bin-width"});
  folder.write("probes.csv",
               "step,time,wall.top.x,wall.top.y,wall.top.z,wall.top.fx,"
               "wall.top.fy,wall.top.fz\n0,0,0,0,0.01,0,0,0\n100,0.001,0,0,0.009,0,0,nan\n");
  expect_refused(folder, "analyze .", {"probes.csv:3: column wall.top.fz is nan"});
  folder.write("probes.csv", "step,time,wall.top.x,wall.top.y,wall.top.z,wall.top.fx,"
                             "wall.top.fy,wall.top.fz\n0,0,0,0,0.01,0,0\n");
  expect_refused(folder, "analyze .", {"probes.csv:2: the row has 7 columns, the header 8"});
  std::filesystem::remove(folder.path() / "probes.csv");

  const Outcome first = run_mcdem(folder, "analyze . --no-figures");
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string written = contents(folder.path() / "analysis.csv");
  const Outcome again = run_mcdem(folder, "analyze . --no-figures --frame 1");
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("holds an earlier analysis"), std::string::npos) << again.err;
  EXPECT_EQ(contents(folder.path() / "analysis.csv"), written) << "kept as it was";
  const Outcome replaced = run_mcdem(folder, "analyze . --no-figures --frame 1 --overwrite");
  EXPECT_EQ(replaced.status, 0) << replaced.err;
  EXPECT_NE(contents(folder.path() / "analysis.csv"), written);
}

bool png(const std::filesystem::path& file) {
  return contents(file).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

// The figure script run by the command, headless (MPLBACKEND=Agg, no display), on the
// hand-made frames with a plate.
TEST(AnalyzeFigures, DrawnHeadlessWhereMatplotlibIs) {
  if (std::system(SYSTEM_PYTHON " -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << "matplotlib is missing under CI=true";
    GTEST_SKIP() << SYSTEM_PYTHON " with matplotlib is not installed";
  }
  ScratchFolder folder;
  write_hand_made_frames(folder.path() / "frames.h5", small_frames());
  const Outcome outcome = run_mcdem(folder, "analyze . --out figures",
                                    "DISPLAY= MPLBACKEND=Agg MCDEM_PYTHON=" SYSTEM_PYTHON);
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  for (const char* name :
       {"analysis-forces.png", "analysis-frames.png", "analysis-compression.png"})
    EXPECT_TRUE(png(folder.path() / "figures" / name)) << name << "\n"
                                                       << outcome.out << outcome.err;
}

TEST(AnalyzeFigures, SkippedWithoutPython) {
  ScratchFolder folder;
  write_hand_made_frames(folder.path() / "frames.h5", small_frames());
  const Outcome outcome = run_mcdem(folder, "analyze .", "MCDEM_PYTHON=/nonexistent/python3");
  ASSERT_EQ(outcome.status, 0) << outcome.err;
  EXPECT_NE(outcome.out.find("figures skipped"), std::string::npos) << outcome.out;
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "analysis.csv"));
}

} // namespace
