#include "io/fit/fit_command.hpp"

#include "integrator/blow_up.hpp"
#include "integrator/time_step.hpp"
#include "io/checkpoint/scene_fingerprint.hpp"
#include "io/files/input_error.hpp"
#include "io/files/input_file.hpp"
#include "io/files/output_error.hpp"
#include "io/files/whole_file.hpp"
#include "io/fit/fit_folder.hpp"
#include "io/fit/levenberg_marquardt.hpp"
#include "io/fit/measured_curve.hpp"
#include "io/scene/scene.hpp"
#include "io/system/interrupt.hpp"
#include "kernel/parallel.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <new>
#include <set>
#include <sstream>

namespace mcdem::io {

namespace {

// A signal asked the fit to stop; the runs done so far are in the folder.
struct Interrupted {};

// What tools/plot_fit.py ends with when python3 cannot import matplotlib.
constexpr int missing_matplotlib = 3;

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// FNV-1a, 64 bits: a digest that tells two inputs apart, not a guard against forgery.
class Digest {
public:
  void add(std::string_view bytes) {
    for (unsigned char c : bytes)
      hash_ = (hash_ ^ c) * 0x100000001b3ull;
  }
  void add(std::uint64_t value) { add(std::string_view(reinterpret_cast<char*>(&value), 8)); }
  std::string hex() const { return fmt::format("{:016x}", hash_); }

private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

// The scene's text and what it reads (the particle file, through the fingerprint's hashes).
std::string scene_digest(const Scene& scene) {
  Digest digest;
  digest.add(file_bytes(scene.file));
  for (const FingerprintEntry& entry : scene_fingerprint(scene.setup))
    digest.add(entry.field), digest.add(entry.hash);
  return digest.hex();
}

std::string curve_digest(const std::filesystem::path& curve) {
  Digest digest;
  digest.add(file_bytes(curve));
  return digest.hex();
}

std::size_t wall_index(const Scene& scene, const std::string& name) {
  const auto& walls = scene.setup.walls;
  std::string names;
  for (const Wall& w : walls)
    names += (names.empty() ? "" : ", ") + w.name;
  if (name.empty()) {
    std::vector<std::size_t> moving;
    for (std::size_t k = 0; k < walls.size(); ++k)
      if (walls[k].motion.moves() || walls[k].servo) moving.push_back(k);
    if (moving.size() == 1) return moving[0];
    throw InputError(fmt::format("--wall: {} has {} moving walls; name the one whose force the "
                                 "curve measures (its walls: {})",
                                 scene.file.string(), moving.size(),
                                 names.empty() ? "none" : names));
  }
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].name == name) return k;
  throw InputError(fmt::format("--wall {}: {} has no wall of that name (its walls: {})", name,
                               scene.file.string(), names.empty() ? "none" : names));
}

std::uint32_t material_index(const Scene& scene, const std::string& name) {
  const MaterialTable& table = scene.setup.materials;
  if (name.empty()) {
    const Particles& p = scene.setup.particles;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p.material[i] != p.material[0])
        throw InputError(fmt::format("--material: the grains of {} have several materials; name "
                                     "the one whose Young's modulus the fit finds",
                                     scene.file.string()));
    return p.material[0];
  }
  for (std::uint32_t m = 0; m < table.size(); ++m)
    if (table.material(m).name == name) return m;
  throw InputError(
      fmt::format("--material {}: {} has no material of that name", name, scene.file.string()));
}

// What the fit is, for its folder: running it again with the same text continues it.
std::string setup_text(const FitArguments& a, const Scene& scene, const Wall& wall,
                       const std::vector<SearchParameter>& parameters,
                       const std::string& material) {
  std::string names, starts;
  for (const SearchParameter& p : parameters) {
    names += fmt::format("{}\"{}\"", names.empty() ? "" : ", ", p.name);
    starts += fmt::format("{}{}", starts.empty() ? "" : ", ", p.start);
  }
  std::string text = fmt::format(
      "# mcdem fit: running it again with these settings continues the fit in this folder\n"
      "# scene {}\n# curve {}\n"
      "scene_digest = \"{}\"\ncurve_digest = \"{}\"\nwall = \"{}\"\nabscissa = \"{}\"\n"
      "branch = \"{}\"\nparameters = [{}]\nstart = [{}]\n",
      a.scene.string(), a.curve.string(), scene_digest(scene), curve_digest(a.curve), wall.name,
      to_string(a.abscissa), to_string(a.branch), names, starts);
  if (a.fit_modulus) text += fmt::format("material = \"{}\"\n", material);
  text += fmt::format("tolerance = {}\ndifference_step = {}\nmost_iterations = {}\n", a.tolerance,
                      a.difference_step, a.most_iterations);
  return text;
}

struct ThetaKey {
  std::vector<std::uint64_t> bits;
  auto operator<=>(const ThetaKey&) const = default;
};

ThetaKey key_of(const std::vector<double>& theta) {
  ThetaKey key;
  for (double v : theta)
    key.bits.push_back(std::bit_cast<std::uint64_t>(v));
  return key;
}

// The runs of one fit: each from the scene's parsed start with γ (and the modulus) changed.
class FitRuns {
public:
  FitRuns(const Scene& scene, std::size_t wall, const ModelPath& path,
          const std::vector<MatchedPoint>& matched, const MeasuredCurve& curve,
          std::optional<std::uint32_t> material, FitFolder& folder, std::ostream& out)
      : scene_(scene), wall_(wall), path_(path), matched_(matched), curve_(curve),
        material_(material), folder_(folder), out_(out),
        law_(normal_law(scene.setup.model.normal)) {
    for (const FitRun& run : folder.earlier_runs())
      cache_.emplace(key_of(run.theta), run);
  }

  std::optional<std::vector<double>> residuals(const std::vector<double>& theta) {
    const ThetaKey key = key_of(theta);
    auto found = cache_.find(key);
    if (found == cache_.end()) {
      FitRun run = evaluate(theta);
      folder_.append(run);
      found = cache_.emplace(key, std::move(run)).first;
      ++runs_now_, seconds_now_ += found->second.seconds;
      say(found->second, "");
    } else if (said_.insert(key).second) {
      ++runs_earlier_;
      say(found->second, " (from the folder)");
    }
    if (!found->second.forces) return std::nullopt;
    return residuals_of(*found->second.forces);
  }

  std::vector<double> residuals_of(const std::vector<double>& forces) const {
    std::vector<double> r(forces.size());
    for (std::size_t i = 0; i < forces.size(); ++i)
      r[i] = forces[i] - curve_.points[matched_[i].point].force;
    return r;
  }

  const FitRun& run_at(const std::vector<double>& theta) const { return cache_.at(key_of(theta)); }

  std::size_t runs_now_ = 0, runs_earlier_ = 0;
  double seconds_now_ = 0.0;

private:
  void say(const FitRun& run, std::string_view where) {
    std::string values;
    for (std::size_t k = 0; k < run.theta.size(); ++k)
      values += fmt::format("{}{} = {:.9g}", k ? ", " : "",
                            k ? "youngs_modulus" : "geometric_factor", run.theta[k]);
    if (run.forces)
      fmt::print(out_, "mcdem: fit run {}: {}: misfit {:.6g} N^2 ({:.3g} s){}\n", said_count_++ + 1,
                 values, run.misfit, run.seconds, where);
    else
      fmt::print(out_, "mcdem: fit run {}: {}: unstable, the search steps back{}\n",
                 said_count_++ + 1, values, where);
    out_.flush();
  }

  FitRun evaluate(const std::vector<double>& theta) {
    const auto started = std::chrono::steady_clock::now();
    FitRun run;
    run.theta = theta;
    SimulationSetup setup = scene_.setup;
    setup.record_first_evaluation = false;
    setup.multi_contact.geometric_factor = theta[0];
    if (material_) setup.materials = setup.materials.with_youngs_modulus(*material_, theta[1]);
    bool safe = true;
    if (material_) {
      const double bound = time_step_bound(setup.particles, setup.materials, law_).safe_dt;
      safe = setup.dt <= bound;
      if (!safe)
        fmt::print(stderr,
                   "mcdem: fit: youngs_modulus {:.9g} Pa needs a time step below {:.6g} s, the "
                   "scene's is {:.6g} s: not run\n",
                   theta[1], bound, setup.dt);
    }
    if (safe) try {
        Simulation simulation(std::move(setup));
        std::vector<double> row_forces;
        row_forces.reserve(path_.steps.size());
        row_forces.push_back(wall_push(simulation.walls()[wall_]));
        const std::uint64_t every = scene_.output.every;
        for (std::uint64_t step = 1; step <= scene_.steps; ++step) {
          simulation.step();
          if (step % every == 0 || step == scene_.steps)
            row_forces.push_back(wall_push(simulation.walls()[wall_]));
          if (InterruptGuard::requested()) throw Interrupted{};
        }
        run.forces = model_forces(matched_, row_forces);
      } catch (const BlowUp& blow_up) {
        fmt::print(stderr, "mcdem: fit: {}\n", blow_up.what());
      }
    run.misfit = std::numeric_limits<double>::infinity();
    if (run.forces) {
      run.misfit = 0.0;
      for (double r : residuals_of(*run.forces))
        run.misfit += r * r;
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return run;
  }

  const Scene& scene_;
  std::size_t wall_;
  const ModelPath& path_;
  const std::vector<MatchedPoint>& matched_;
  const MeasuredCurve& curve_;
  std::optional<std::uint32_t> material_;
  FitFolder& folder_;
  std::ostream& out_;
  model::NormalLaw law_;
  std::map<ThetaKey, FitRun> cache_;
  std::set<ThetaKey> said_;
  std::size_t said_count_ = 0;
};

void write_fitted_curve(const std::filesystem::path& file, const MeasuredCurve& curve,
                        const std::vector<MatchedPoint>& matched, const std::vector<double>& forces,
                        Abscissa abscissa) {
  std::string text = fmt::format("line,{},measured_force,fitted_force,residual\n",
                                 abscissa == Abscissa::time ? "time" : "displacement");
  for (std::size_t i = 0; i < matched.size(); ++i) {
    const MeasuredPoint& point = curve.points[matched[i].point];
    text += fmt::format("{},{},{},{},{}\n", point.line, point.abscissa, point.force, forces[i],
                        forces[i] - point.force);
  }
  write_whole_file(file, text);
}

// The figure, when python3 with matplotlib is there; says why when it is not made.
std::optional<std::filesystem::path> draw_figure(const std::filesystem::path& directory,
                                                 std::ostream& out) {
  const std::filesystem::path script = MCDEM_PLOT_FIT_SCRIPT;
  const std::filesystem::path figure = directory / fit_figure_file_name;
  std::error_code error;
  if (!std::filesystem::exists(script, error)) {
    fmt::print(out, "mcdem: skipped the figure: {} is not there\n", script.string());
    return std::nullopt;
  }
  const std::string script_path = script.string(),
                    curve = (directory / fit_curve_file_name).string(),
                    figure_path = figure.string();
  char python[] = "python3";
  char* const argv[] = {python, const_cast<char*>(script_path.c_str()),
                        const_cast<char*>(curve.c_str()), const_cast<char*>(figure_path.c_str()),
                        nullptr};
  pid_t child = 0;
  int status = 127; // what a shell says of a command it cannot find
  if (::posix_spawnp(&child, python, nullptr, nullptr, argv, environ) == 0) {
    int raw = 0;
    while (::waitpid(child, &raw, 0) < 0 && errno == EINTR) {
    }
    status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  if (status == 0) return figure;
  fmt::print(out, "mcdem: skipped the figure: {}\n",
             status == 127 ? "no python3 on the PATH"
             : status == missing_matplotlib
                 ? "python3 has no matplotlib"
                 : fmt::format("{} ended with status {}", script.filename().string(), status));
  return std::nullopt;
}

} // namespace

ExitStatus run_fit(const FitArguments& a, std::ostream& out) {
  set_thread_count(a.threads);
  try {
    require_regular_file(a.scene, "scene file", most_scene_bytes);
    const Scene scene = read_scene(a.scene);
    if (!scene.setup.model.induced_overlap())
      throw InputError(fmt::format("{}: the scene's model has no [model.multi_contact]: its "
                                   "geometric_factor changes nothing to fit",
                                   a.scene.string()));
    const std::size_t wall = wall_index(scene, a.wall);
    const ModelPath path = model_path(scene, wall);
    const MeasuredCurve curve = read_measured_curve(a.curve);
    const std::vector<MatchedPoint> matched = match_curve(curve, path, a.abscissa, a.branch);

    std::vector<SearchParameter> parameters;
    parameters.push_back({"geometric_factor",
                          a.start.value_or(scene.setup.multi_contact.geometric_factor), false,
                          a.difference_step, a.tolerance, 0.0});
    std::optional<std::uint32_t> material;
    std::string material_name;
    if (a.fit_modulus) {
      if (scene.setup.model.normal == "hooke")
        throw InputError("--fit-modulus: the hooke normal law takes its stiffness from [model] "
                         "stiffness, not from a Young's modulus");
      material = material_index(scene, a.material);
      const Material& m = scene.setup.materials.material(*material);
      material_name = m.name;
      parameters.push_back({"youngs_modulus", a.start_modulus.value_or(m.youngs_modulus), true,
                            a.difference_step, a.tolerance, 0.0});
    }
    std::vector<std::string> names;
    for (const SearchParameter& p : parameters)
      names.push_back(p.name);
    FitFolder folder(a.output,
                     setup_text(a, scene, scene.setup.walls[wall], parameters, material_name),
                     names, matched.size());

    const InterruptGuard interrupt;
    FitRuns runs(scene, wall, path, matched, curve, material, folder, out);
    const auto residuals = [&](const std::vector<double>& theta) { return runs.residuals(theta); };
    SearchResult result;
    try {
      result = least_squares(parameters, residuals, {a.most_iterations});
    } catch (const Interrupted&) {
      fmt::print(stderr,
                 "mcdem: stopped by signal {} during a run; the {} runs done are in {}: the same "
                 "command continues the fit\n",
                 InterruptGuard::signal_number(), runs.runs_now_ + runs.runs_earlier_,
                 (a.output / fit_runs_file_name).string());
      return ExitStatus::interrupted;
    } catch (const SearchFailure& error) {
      // The start itself cannot be run (it blew up).
      fmt::print(stderr, "mcdem: fit: {}; try another --start\n", error.what());
      return ExitStatus::unstable;
    }

    const std::size_t n = matched.size();
    const std::vector<double> fitted = *runs.run_at(result.theta).forces;
    write_fitted_curve(a.output / fit_curve_file_name, curve, matched, fitted, a.abscissa);
    std::string result_text = fmt::format(
        "converged = {}\nreason = \"{}\"\niterations = {}\nruns = {}\npoints = {}\n"
        "misfit = {} # N^2, the sum of (fitted - measured force)^2\nrms_residual = {} # N\n",
        result.converged, result.reason, result.iterations, runs.runs_now_ + runs.runs_earlier_, n,
        result.misfit, std::sqrt(result.misfit / static_cast<double>(n)));
    for (std::size_t k = 0; k < parameters.size(); ++k)
      result_text += fmt::format("\n[{}]\nvalue = {}\nsigma = {}\n", parameters[k].name,
                                 result.theta[k], result.sigma[k]);
    write_whole_file(a.output / fit_result_file_name, result_text);

    fmt::print(out, "mcdem: fit {}: {}, after {} iterations\n",
               result.converged ? "converged" : "did not converge", result.reason,
               result.iterations);
    fmt::print(out, "geometric_factor  {:.6f} +- {:.2g} (one standard error)\n", result.theta[0],
               result.sigma[0]);
    if (material)
      fmt::print(out, "youngs_modulus    {:.6g} +- {:.2g} Pa ({})\n", result.theta[1],
                 result.sigma[1], material_name);
    fmt::print(out, "misfit            {:.6g} N^2 over {} points (rms residual {:.3g} N)\n",
               result.misfit, n, std::sqrt(result.misfit / static_cast<double>(n)));
    fmt::print(out, "runs              {} ({} now in {:.3g} s, {} from the folder)\n",
               runs.runs_now_ + runs.runs_earlier_, runs.runs_now_, runs.seconds_now_,
               runs.runs_earlier_);
    std::string written = fmt::format("{}, {}, {}", (a.output / fit_runs_file_name).string(),
                                      (a.output / fit_curve_file_name).string(),
                                      (a.output / fit_result_file_name).string());
    if (a.figure)
      if (const auto figure = draw_figure(a.output, out)) written += ", " + figure->string();
    fmt::print(out, "mcdem: wrote {}\n", written);
    return ExitStatus::done;
  } catch (const InputError& error) {
    fmt::print(stderr, "mcdem: {}\n", error.what());
    return ExitStatus::refused;
  } catch (const OutputError& error) {
    fmt::print(stderr, "mcdem: {}\n", error.what());
    return ExitStatus::output_failed;
  } catch (const std::invalid_argument& error) {
    fmt::print(stderr, "mcdem: {}: {}\n", a.scene.string(), error.what());
    return ExitStatus::refused;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "mcdem: {}: ran out of memory\n", a.scene.string());
    return ExitStatus::out_of_memory;
  }
}

} // namespace mcdem::io
