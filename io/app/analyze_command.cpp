#include "io/app/analyze_command.hpp"
#include "io/app/output_folder.hpp"

#include "io/analysis/compression.hpp"
#include "io/analysis/contact_measures.hpp"
#include "io/analysis/frames_reader.hpp"
#include "io/analysis/least_squares.hpp"
#include "io/files/input_error.hpp"
#include "io/files/output_error.hpp"
#include "io/files/whole_file.hpp"
#include "io/output/hdf5_frames.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <toml++/toml.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <sstream>
#include <vector>

namespace mcdem::io {

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

std::vector<std::filesystem::path> analysis_files_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error))
    if (is_analysis_file(entry.path().filename().string())) found.push_back(entry.path());
  std::sort(found.begin(), found.end());
  return found;
}

std::filesystem::path frames_file_of(const std::filesystem::path& target) {
  std::error_code error;
  const auto type = std::filesystem::status(target, error).type();
  if (type == std::filesystem::file_type::not_found)
    throw InputError(fmt::format("{}: no such folder or frames file", target.string()));
  if (type != std::filesystem::file_type::directory) return target;
  const std::filesystem::path file = target / frames_file_name;
  if (!std::filesystem::exists(file, error))
    throw InputError(fmt::format("{}: holds no {}; a run writes it with [output.frames], "
                                 "\"contacts\" among its fields",
                                 target.string(), frames_file_name));
  return file;
}

struct Plate {
  const WallSeries* wall = nullptr;
  PlateSeries series;
  Compression compression;
};

Plate find_plate(const AnalyzeArguments& a, const FramesData& frames,
                 const std::filesystem::path& probes) {
  Plate plate;
  for (const WallSeries& w : frames.walls)
    if (w.name == a.wall) plate.wall = &w;
  if (!plate.wall) {
    if (!a.wall_given) return plate;
    std::string names;
    for (const WallSeries& w : frames.walls)
      names += (names.empty() ? "" : ", ") + w.name;
    throw InputError(fmt::format(
        "--wall {}: {} has no such wall ({})", a.wall, frames.file.string(),
        frames.walls.empty() ? "it holds no /walls: \"walls\" was not among the frames' fields"
                             : "its walls: " + names));
  }
  std::error_code error;
  if (std::filesystem::exists(probes, error)) plate.series = read_plate_probes(probes, a.wall);
  if (plate.series.source.empty()) {
    plate.series.source = frames.file;
    plate.series.step = frames.step;
    plate.series.point = plate.wall->point;
    plate.series.force = plate.wall->force;
  }
  plate.compression = fit_compression(plate.series, plate.wall->normal);
  return plate;
}

struct FrameRow {
  std::size_t frame;
  FrameMeasures m;
  double advance = not_a_number, plate_force = not_a_number;
};

struct OverlapLink {
  LineFit geometric, law; // ln ⟨δ⟩ against ln Δ
};

OverlapLink link_overlaps(const std::vector<FrameRow>& rows, const FramesData& frames,
                          const Plate& plate) {
  std::vector<double> log_advance, log_overlap, log_advance_law, log_law;
  for (const FrameRow& r : rows) {
    if (!plate.compression.on_first_loading(frames.step[r.frame]) || !(r.advance > 0.0)) continue;
    if (r.m.mean_overlap > 0.0)
      log_advance.push_back(std::log(r.advance)), log_overlap.push_back(std::log(r.m.mean_overlap));
    if (r.m.mean_law_overlap > 0.0)
      log_advance_law.push_back(std::log(r.advance)),
          log_law.push_back(std::log(r.m.mean_law_overlap));
  }
  return {fit_line(log_advance, log_overlap), fit_line(log_advance_law, log_law)};
}

std::string table_csv(const std::vector<FrameRow>& rows, const FramesData& frames) {
  std::string text = "frame,step,time,grains,contacts,mean_force,tail_exponent,tail_bins,"
                     "coordination,rattler_free_coordination,rattlers,fabric.xx,fabric.yy,"
                     "fabric.zz,fabric.xy,fabric.xz,fabric.yz,fabric_anisotropy,"
                     "contact_exponent,contact_exponent_geometric,fitted_contacts,"
                     "fitted_contacts_geometric,mean_overlap,mean_law_overlap,plate_advance,"
                     "plate_force\n";
  for (const FrameRow& r : rows) {
    const FrameMeasures& m = r.m;
    text += fmt::format("{},{},{},{},{},{},{},{},{},{},{}", r.frame, frames.step[r.frame],
                        frames.time[r.frame], m.grains, m.contacts, m.mean_force, m.tail_exponent,
                        m.tail_bins, m.coordination, m.rattler_free_coordination, m.rattlers);
    for (double component : m.fabric)
      text += fmt::format(",{}", component);
    text +=
        fmt::format(",{},{},{},{},{},{},{},{},{}\n", m.fabric_anisotropy, m.contact_exponent,
                    m.contact_exponent_geometric, m.fitted_contacts, m.fitted_contacts_geometric,
                    m.mean_overlap, m.mean_law_overlap, r.advance, r.plate_force);
  }
  return text;
}

std::string forces_csv(const std::vector<FrameRow>& rows) {
  std::string text = "frame,bin_low,bin_high,count,density\n";
  for (const FrameRow& r : rows) {
    const ForceHistogram& h = r.m.histogram;
    for (std::size_t k = 0; k < h.counts.size(); ++k)
      text += fmt::format("{},{},{},{},{}\n", r.frame, static_cast<double>(k) * h.bin_width,
                          static_cast<double>(k + 1) * h.bin_width, h.counts[k], h.density(k));
  }
  return text;
}

std::string plate_csv(const Plate& plate) {
  std::string text = "step,plate_advance,plate_force,first_loading\n";
  const Compression& c = plate.compression;
  const Vec3& n = plate.wall->normal;
  for (std::size_t k = 0; k < plate.series.step.size(); ++k)
    text += fmt::format("{},{},{},{}\n", plate.series.step[k],
                        c.touched ? c.advance(n, plate.series.point[k]) : not_a_number,
                        -dot(n, plate.series.force[k]),
                        c.on_first_loading(plate.series.step[k]) ? 1 : 0);
  return text;
}

std::string summary_toml(const AnalyzeArguments& a, const FramesData& frames,
                         const std::vector<FrameRow>& rows, const Plate& plate,
                         const OverlapLink& link) {
  toml::table analysis{{"frames_file", frames.file.string()},
                       {"multi_contact", frames.multi_contact},
                       {"frames", static_cast<std::int64_t>(rows.size())},
                       {"bin_width", a.bin_width},
                       {"wall", a.wall}};
  toml::table summary{{"analysis", std::move(analysis)}};
  if (plate.wall) {
    const Compression& c = plate.compression;
    toml::table compression{{"source", plate.series.source.string()},
                            {"touched", c.touched},
                            {"beta", c.beta},
                            {"prefactor", c.prefactor},
                            {"rows", static_cast<std::int64_t>(c.rows)}};
    if (c.touched) {
      compression.insert("first_contact_step", static_cast<std::int64_t>(c.first_contact_step));
      compression.insert("turning_step", static_cast<std::int64_t>(c.turning_step));
      compression.insert("reference_point",
                         toml::array{c.reference.x, c.reference.y, c.reference.z});
      compression.insert("largest_advance", c.largest_advance);
    }
    summary.insert("compression", std::move(compression));
    summary.insert("overlap_link",
                   toml::table{{"exponent", link.geometric.slope},
                               {"prefactor", std::exp(link.geometric.intercept)},
                               {"frames", static_cast<std::int64_t>(link.geometric.points)},
                               {"exponent_law", link.law.slope},
                               {"prefactor_law", std::exp(link.law.intercept)},
                               {"frames_law", static_cast<std::int64_t>(link.law.points)}});
  }
  std::ostringstream text;
  text << "# mcdem analyze: the plate's response and the overlaps' link to it (docs/user-guide.md,"
          " \"mcdem analyze\")\n"
       << summary << "\n";
  return text.str();
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The interpreter that draws the figures: MCDEM_PYTHON when set, else the first of python3 on
// the PATH and /usr/bin/python3 that has matplotlib (a python3 of a virtual environment or
// pyenv often lacks it where the system's has it).
std::optional<std::string> plotting_python() {
  std::vector<std::string> candidates{"python3", "/usr/bin/python3"};
  if (const char* chosen = std::getenv("MCDEM_PYTHON")) candidates = {chosen};
  for (const std::string& python : candidates)
    if (std::system((quoted(python) + " -c 'import matplotlib' > /dev/null 2>&1").c_str()) == 0)
      return python;
  return std::nullopt;
}

// The figures, when a python3 with matplotlib is there; a script that fails is an output that
// could not be written.
void draw_figures(const std::filesystem::path& directory, std::ostream& out) {
  const std::filesystem::path script = MCDEM_PLOT_ANALYSIS_SCRIPT;
  std::error_code error;
  if (!std::filesystem::exists(script, error)) {
    fmt::print(out, "mcdem: figures skipped: {} is not there\n", script.string());
    return;
  }
  const std::optional<std::string> python = plotting_python();
  if (!python) {
    fmt::print(out, "mcdem: figures skipped: no python3 with matplotlib was found\n");
    return;
  }
  const std::string command = fmt::format("MPLBACKEND=Agg {} {} {} 1>&2", quoted(*python),
                                          quoted(script), quoted(directory.string()));
  const int raw = std::system(command.c_str());
  if (!WIFEXITED(raw) || WEXITSTATUS(raw) != 0)
    throw OutputError(directory / "analysis-forces.png", 0,
                      fmt::format(" ({} ended with status {})", script.filename().string(),
                                  WIFEXITED(raw) ? WEXITSTATUS(raw) : -1));
  fmt::print(out, "mcdem: wrote the figures {}\n", (directory / "analysis-*.png").string());
}

ExitStatus analyze(const AnalyzeArguments& a, std::ostream& out) {
  const std::filesystem::path frames_file = frames_file_of(a.target);
  const std::filesystem::path folder =
      frames_file.has_parent_path() ? frames_file.parent_path() : std::filesystem::path(".");
  const std::filesystem::path directory = a.out.empty() ? folder : a.out;
  std::error_code error;
  if (!a.out.empty() && std::filesystem::exists(directory, error) &&
      !std::filesystem::is_directory(directory, error))
    throw InputError(fmt::format("--out {}: is not a folder", directory.string()));
  const std::vector<std::filesystem::path> earlier = analysis_files_in(directory);
  if (!earlier.empty() && !a.overwrite)
    throw InputError(fmt::format("{}: holds an earlier analysis ({}); give another --out, or add "
                                 "--overwrite to replace it",
                                 directory.string(), earlier.front().filename().string()));
  const FramesData frames = read_frames(frames_file);
  if (a.frame && *a.frame >= frames.frame_count())
    throw InputError(fmt::format(
        "--frame {}: {} holds {} frames{}", *a.frame, frames_file.string(), frames.frame_count(),
        frames.frame_count() == 0 ? "" : fmt::format(" (0 to {})", frames.frame_count() - 1)));
  if (frames.frame_count() == 0)
    throw InputError(
        fmt::format("{}: step: the file holds no complete frame", frames_file.string()));
  const Plate plate = find_plate(a, frames, folder / "probes.csv");

  std::vector<FrameRow> rows;
  for (std::size_t k = 0; k < frames.frame_count(); ++k) {
    if (a.frame && k != *a.frame) continue;
    FrameRow row{k, measure_frame(frames.contacts[k], frames.radius, a.bin_width)};
    if (plate.wall) {
      row.plate_force = -dot(plate.wall->normal, plate.wall->force[k]);
      if (plate.compression.touched)
        row.advance = plate.compression.advance(plate.wall->normal, plate.wall->point[k]);
    }
    rows.push_back(std::move(row));
  }
  const OverlapLink link = link_overlaps(rows, frames, plate);

  std::filesystem::create_directories(directory, error);
  if (error) throw OutputError(directory, error.value());
  for (const std::filesystem::path& file : earlier)
    std::filesystem::remove(file, error);
  write_whole_file(directory / analysis_table_file, table_csv(rows, frames));
  write_whole_file(directory / analysis_forces_file, forces_csv(rows));
  if (plate.wall) write_whole_file(directory / analysis_plate_file, plate_csv(plate));
  write_whole_file(directory / analysis_summary_file, summary_toml(a, frames, rows, plate, link));

  fmt::print(out, "mcdem: {} frame(s) of {}; wrote {}, {}{}, {}\n", rows.size(),
             frames_file.string(), (directory / analysis_table_file).string(),
             (directory / analysis_forces_file).string(),
             plate.wall ? ", " + (directory / analysis_plate_file).string() : "",
             (directory / analysis_summary_file).string());
  const FrameRow& last = rows.back();
  fmt::print(out,
             "mcdem: frame {}: {} contacts, <f> = {:.4g} N, tail exponent {:.4g}, Z = {:.4g} "
             "({:.4g} without {} rattlers), fabric anisotropy {:.4g}, contact exponent {:.6g} "
             "(geometric {:.6g})\n",
             last.frame, last.m.contacts, last.m.mean_force, last.m.tail_exponent,
             last.m.coordination, last.m.rattler_free_coordination, last.m.rattlers,
             last.m.fabric_anisotropy, last.m.contact_exponent, last.m.contact_exponent_geometric);
  if (!plate.wall)
    fmt::print(out, "mcdem: no wall {} in the frames: the plate's response left out\n", a.wall);
  else if (!plate.compression.touched)
    fmt::print(out, "mcdem: wall {} carries no force in {}: the plate's response left out\n",
               a.wall, plate.series.source.string());
  else
    fmt::print(out,
               "mcdem: wall {} from {}: F ~ Delta^{:.4g} over {} rows of the first loading "
               "(Delta up to {:.4g} m); <delta> ~ Delta^{:.4g} over {} frames\n",
               a.wall, plate.series.source.string(), plate.compression.beta, plate.compression.rows,
               plate.compression.largest_advance, link.geometric.slope, link.geometric.points);
  if (a.figures) draw_figures(directory, out);
  return ExitStatus::done;
}

} // namespace

ExitStatus analyze_frames(const AnalyzeArguments& arguments, std::ostream& out) {
  try {
    return analyze(arguments, out);
  } catch (const InputError& error) {
    fmt::print(stderr, "mcdem: {}\n", error.what());
    return ExitStatus::refused;
  } catch (const OutputError& error) {
    fmt::print(stderr, "mcdem: {}\n", error.what());
    return ExitStatus::output_failed;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "mcdem: memory ran out analysing {}\n", arguments.target.string());
    return ExitStatus::out_of_memory;
  }
}

} // namespace mcdem::io
