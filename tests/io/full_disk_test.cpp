// The `mcdem` executable when an output file cannot grow mid-run, as on a full disk: the run
// stops with status 6 and a message naming the file and the reason, keeps the probes to their
// last whole row and the last good checkpoint, writes its summary, and says how to continue; a
// packing that cannot be written leaves no file behind. A file-size limit (ulimit -f, with
// SIGXFSZ ignored, so that writes fail with EFBIG as they fail with ENOSPC on a full disk) makes
// the failure happen at the same byte on every machine; it limits each file on its own.
#include "base_scene.hpp"
#include "mcdem_process.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string_view>

using namespace mcdem::io::testing;

namespace {

// HDF5 loses the buffers of a file whose flush failed; the leak checker of a sanitized build
// would fail the run for what is HDF5's, so its allocations are left out of the report there.
std::string leak_suppression(const ScratchFolder& folder) {
#ifdef MCDEM_SANITIZED
  const auto file = folder.write("hdf5.supp", "leak:libhdf5\n");
  return fmt::format("LSAN_OPTIONS=suppressions='{}' ", file.string());
#else
  static_cast<void>(folder);
  return "";
#endif
}

// std::system's /bin/sh counts ulimit -f in blocks of 512 bytes, as POSIX has it (dash, and bash
// started as sh).
Outcome run_with_file_limit(const ScratchFolder& folder, const std::string& arguments,
                            long kibibytes) {
  const auto out = folder.path() / "stdout.txt", err = folder.path() / "stderr.txt";
  const std::string command =
      fmt::format("cd '{}' && trap '' XFSZ && ulimit -f {} && {}'{}' {} > '{}' 2> '{}'",
                  folder.path().string(), 2 * kibibytes, leak_suppression(folder), MCDEM_EXECUTABLE,
                  arguments, out.string(), err.string());
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, contents(out), contents(err)};
}

// The eight-grain scene run for 2000 steps with `output` as its [output] table's body.
std::string scene_with_output(std::string_view output) {
  std::string text = replaced(std::string(base_scene), "steps = 100", "steps = 2000");
  return replaced(text, "every = 10", std::string(output));
}

// Status 6 and a message that starts by naming out/FILE and the limit's reason.
void expect_cannot_write(const Outcome& outcome, std::string_view file) {
  EXPECT_EQ(outcome.status, 6) << outcome.err;
  EXPECT_EQ(outcome.err.rfind(fmt::format("mcdem: out/{}: cannot write: File too large", file), 0),
            0u)
      << outcome.err;
}

// The same, for a run that stopped before its last step.
void expect_stopped_for(const Outcome& outcome, std::string_view file) {
  expect_cannot_write(outcome, file);
  EXPECT_NE(outcome.err.find("the run stopped in step "), std::string::npos) << outcome.err;
  EXPECT_NE(outcome.out.find("contact forces"), std::string::npos) << "the timing table";
}

// Every line of a CSV file ends with a newline and has the header's number of fields.
void expect_whole_rows(const std::string& csv) {
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  const auto fields = std::count(header.begin(), header.end(), ',');
  while (std::getline(lines, line))
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
}

TEST(HostileDisk, AProbesFileThatCannotGrowEndsTheRunAtItsLastWholeRow) {
  ScratchFolder folder;
  // About 90 bytes a row: 64 KiB hold some 700 of the 2001 rows, and the row that does not fit
  // is cut inside a number.
  folder.write("scene.toml", scene_with_output("every = 1"));
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml", 64);
  expect_stopped_for(outcome, "probes.csv");
  const std::string probes = contents(folder.path() / "out" / "probes.csv");
  expect_whole_rows(probes);
  EXPECT_GT(std::count(probes.begin(), probes.end(), '\n'), 500) << "rows before the limit";
  EXPECT_NE(contents(folder.path() / "out" / "summary.toml").find("ending = 'output_failed'"),
            std::string::npos);
}

TEST(HostileDisk, AFirstProbeRowThatDoesNotFitEndsTheRunAtStepZero) {
  ScratchFolder folder;
  // Walls of 72-letter names make a header of 136 + 12 × 72 = 1000 bytes, which fits in 1 KiB;
  // step 0's row of zeros (34 bytes) does not.
  std::string text = scene_with_output("every = 1");
  text = replaced(text, "name = \"floor\"", fmt::format("name = \"{}\"", std::string(72, 'f')));
  text = replaced(text, "name = \"lid\"", fmt::format("name = \"{}\"", std::string(72, 'l')));
  folder.write("scene.toml", text);
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml", 1);
  expect_stopped_for(outcome, "probes.csv");
  EXPECT_NE(outcome.err.find("the run stopped in step 0;"), std::string::npos) << outcome.err;
  const std::string probes = contents(folder.path() / "out" / "probes.csv");
  EXPECT_EQ(probes.size(), 1000u);
  EXPECT_EQ(std::count(probes.begin(), probes.end(), '\n'), 1) << "the header alone";
}

TEST(HostileDisk, ASummaryThatCannotBeWrittenEndsAFinishedRunWithSixAndLeavesNone) {
  ScratchFolder folder;
  // Three probe rows fit in 1 KiB, the summary's 2 KB do not.
  folder.write("scene.toml", scene_with_output("every = 1000"));
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml", 1);
  expect_cannot_write(outcome, "summary.toml");
  EXPECT_NE(outcome.out.find("wrote out/probes.csv\n"), std::string::npos) << outcome.out;
  const auto out = folder.path() / "out";
  EXPECT_FALSE(std::filesystem::exists(out / "summary.toml"));
  EXPECT_FALSE(std::filesystem::exists(out / "summary.toml.tmp"));
  expect_whole_rows(contents(out / "probes.csv"));
}

TEST(HostileDisk, AFailedWriteKeepsTheLastCheckpointAndTheRunContinuesFromIt) {
  ScratchFolder folder;
  // A checkpoint of this scene takes about 32 KB, so every one fits under 48 KiB; the probes
  // outgrow that limit in step 500 or so, after the checkpoint of step 400.
  folder.write("scene.toml", scene_with_output("every = 1\n\n[output.checkpoint]\nevery = 200"));
  const Outcome stopped = run_with_file_limit(folder, "run scene.toml", 48);
  expect_stopped_for(stopped, "probes.csv");
  EXPECT_NE(stopped.err.find("continue from the checkpoint of step 400:\nmcdem run scene.toml "
                             "--out out --restart out/checkpoint.h5"),
            std::string::npos)
      << stopped.err;
  const Outcome continued =
      run_mcdem(folder, "run scene.toml --out out --restart out/checkpoint.h5");
  ASSERT_EQ(continued.status, 0) << continued.err;
  const std::string probes = contents(folder.path() / "out" / "probes.csv");
  expect_whole_rows(probes);
  EXPECT_EQ(std::count(probes.begin(), probes.end(), '\n'), 1 + 1601) << "steps 400 to 2000";
  EXPECT_TRUE(std::filesystem::exists(folder.path() / "out" / "probes-until-step-400.csv"));
}

TEST(HostileDisk, ACheckpointThatDoesNotFitLeavesNeitherACheckpointNorATornFile) {
  ScratchFolder folder;
  folder.write("scene.toml", scene_with_output("every = 100\n\n[output.checkpoint]\nevery = 50"));
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml", 24);
  expect_stopped_for(outcome, "checkpoint.h5");
  EXPECT_NE(outcome.err.find("the run stopped in step 50;"), std::string::npos) << outcome.err;
  const auto out = folder.path() / "out";
  EXPECT_FALSE(std::filesystem::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(std::filesystem::exists(out / "checkpoint.h5.tmp"));
  expect_whole_rows(contents(out / "probes.csv"));
}

TEST(HostileDisk, FramesThatCannotGrowStopTheRunNamingTheirFile) {
  ScratchFolder folder;
  // The first frames fit in 120 KiB, the first few hundred steps' do not.
  folder.write("scene.toml", scene_with_output("every = 100\n\n[output.frames]\nevery = 10"));
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml", 120);
  expect_stopped_for(outcome, "frames.h5");
  const auto out = folder.path() / "out";
  EXPECT_FALSE(std::filesystem::exists(out / "frames.xdmf.tmp"));
  EXPECT_NE(contents(out / "summary.toml").find("ending = 'output_failed'"), std::string::npos);
}

TEST(HostileDisk, AnXdmfThatCannotBeWrittenAtTheEndNamesItself) {
  ScratchFolder folder;
  // One grain and its positions alone: the XDMF, about 1 KB of text a frame, outgrows
  // frames.h5, whose frame is the grain's position and the view the XDMF reads it through. The
  // limit lies halfway between the two files' sizes in a run without one, so frames.h5 fits and
  // only the XDMF's rewrite at the end does not (after the tenth frame it is rewritten at most
  // once a second, and the 2000 steps of one grain take a few tens of milliseconds).
  folder.write("scene.toml", replaced(scene_with_output("every = 100\n\n[output.frames]\nevery = "
                                                        "10\nfields = [\"position\"]"),
                                      "counts = [2, 2, 2]", "counts = [1, 1, 1]"));
  ASSERT_EQ(run_mcdem(folder, "run scene.toml --out free").status, 0);
  const auto h5 = std::filesystem::file_size(folder.path() / "free" / "frames.h5");
  const auto xdmf = std::filesystem::file_size(folder.path() / "free" / "frames.xdmf");
  ASSERT_GT(xdmf, h5 + 4096) << "the scene no longer makes the XDMF the larger file";
  const Outcome outcome = run_with_file_limit(folder, "run scene.toml",
                                              static_cast<long>((h5 + xdmf) / 2 / 1024));
  expect_cannot_write(outcome, "frames.xdmf");
  EXPECT_NE(outcome.err.find("the run made all its 2000 steps; out/frames.h5 holds every frame"),
            std::string::npos)
      << outcome.err;
  EXPECT_EQ(outcome.err.find("--restart"), std::string::npos) << "nothing is left to continue";
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "out" / "frames.xdmf.tmp"));
}

TEST(HostileDisk, ARestartThatCannotStartItsFramesLeavesNoFramesFile) {
  ScratchFolder folder;
  folder.write("scene.toml", scene_with_output("every = 100\n\n[output.frames]\nevery = 10\n\n"
                                               "[output.checkpoint]\nevery = 1500"));
  ASSERT_EQ(run_mcdem(folder, "run scene.toml").status, 0);
  const auto out = folder.path() / "out";
  for (const char* name : {"frames.h5", "frames.xdmf"})
    std::filesystem::remove(out / name);
  // A new frames file does not fit in 4 KiB.
  const Outcome outcome =
      run_with_file_limit(folder, "run scene.toml --out out --restart out/checkpoint.h5", 4);
  expect_cannot_write(outcome, "frames.h5");
  EXPECT_FALSE(std::filesystem::exists(out / "frames.h5"));
  // With room to write, the same restart runs.
  EXPECT_EQ(run_mcdem(folder, "run scene.toml --out out --restart out/checkpoint.h5").status, 0);
}

TEST(HostileDisk, APackingThatCannotBeWrittenLeavesNoFile) {
  ScratchFolder folder;
  // 2000 grains make a data file of some 150 KB.
  const Outcome outcome = run_with_file_limit(folder, "pack --count 2000 --seed 1 -o p.data", 32);
  EXPECT_EQ(outcome.status, 6) << outcome.err;
  EXPECT_NE(outcome.err.find("mcdem pack: p.data: cannot write: File too large; nothing was kept"),
            std::string::npos)
      << outcome.err;
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "p.data"));
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "p.toml"));
}

} // namespace
