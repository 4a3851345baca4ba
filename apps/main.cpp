// The hydrofrac command-line program (thin: parse arguments, call core).
//   hydrofrac run SCENE [--out DIR] [--steps N] [--threads N] [--force] [--quiet]
//   hydrofrac resume DIR [--steps N] [--threads N] [--quiet]
//   hydrofrac scenes [NAME]       list the built-in scenes, or print one as TOML
//   hydrofrac validate FILE...    check scene files without running them
//   hydrofrac analyze DIR         fracture statistics of a run as JSON
//   hydrofrac study [--quick]     the speed/accuracy trade-off study
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "hydrofrac/core/fracture_stats.hpp"
#include "hydrofrac/core/io/checkpoint.hpp"
#include "hydrofrac/core/io/io_error.hpp"
#include "hydrofrac/core/run.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"
#include "hydrofrac/core/study.hpp"
#include "hydrofrac/exec/space.hpp"

namespace fs = std::filesystem;

namespace {

int run_command(const std::string& scene_arg, hf::RunOptions opt) {
  const hf::Scene scene = hf::load_scene(scene_arg);
  if (hf::sweep_size(scene) == 0) return static_cast<int>(hf::run_scene(scene, opt));
  // A sweep: one run per variant, in DIR/<variant name>.
  const fs::path root = opt.out.empty() ? hf::default_run_directory(scene) : opt.out;
  int status = 0;
  for (const hf::Scene& v : hf::expand_sweep(scene)) {
    hf::RunOptions o = opt;
    o.out = root / v.scene.name;
    status = static_cast<int>(hf::run_scene(v, o));
    if (status != 0) break;
  }
  return status;
}

// The statistics of one run directory, from its checkpoint (the complete final state).
std::string analyze_run(const fs::path& dir) {
  const hf::io::CheckpointReader r(dir / "checkpoint.h5");
  const hf::Scene scene =
      hf::parse_scene_string(r.text("scene"), (dir / "checkpoint.h5").string() + ":scene");
  hf::Simulation sim(scene);
  sim.restore(r);
  const auto [xs, ys] = sim.source_position();
  return hf::to_json(hf::fracture_stats(sim.particles(), sim.bonds(), xs, ys,
                                        sim.breaks_per_step()));
}

int analyze_command(const fs::path& dir) {
  if (fs::exists(dir / "checkpoint.h5")) {
    std::cout << analyze_run(dir);
    return 0;
  }
  // A sweep directory: one object per variant run.
  std::string out = "{\n";
  bool any = false;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!fs::exists(e.path() / "checkpoint.h5")) continue;
    out += std::string(any ? ",\n" : "") + "\"" + e.path().filename().string() + "\": " +
           analyze_run(e.path());
    any = true;
  }
  if (!any) throw hf::io::IoError(dir, "not a run directory (no checkpoint.h5)");
  std::cout << out << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hydrofrac - hybrid lattice/continuum simulator of natural hydrofracturing\n"
               "(Ghani, Koehn, Toussaint & Passchier 2013)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every command");

  int threads = 0;
  hf::RunOptions opt;
  bool quiet = false, no_images = false;
  std::int64_t steps = -1;

  auto* run = app.add_subcommand("run", "run a scene (a built-in name or a TOML file)");
  std::string scene_arg;
  run->add_option("SCENE", scene_arg, "built-in scene name or scene file")->required();
  run->add_option("--out,-o", opt.out, "run directory (default runs/<scene name>)");
  run->add_option("--steps", steps, "number of coupled steps (overrides the scene)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  run->add_flag("--force", opt.force, "overwrite the outputs of an existing run directory");
  run->add_flag("--quiet,-q", quiet, "no progress lines (a failure's diagnosis is still printed)");
  run->add_flag("--no-images", no_images, "do not draw PNG pictures");

  auto* resume = app.add_subcommand("resume", "continue a run from its checkpoint");
  fs::path resume_dir;
  resume->add_option("DIR", resume_dir, "run directory holding checkpoint.h5")->required();
  resume->add_option("--steps", steps, "total steps (extends the run)")->check(CLI::NonNegativeNumber);
  resume->add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  resume->add_flag("--quiet,-q", quiet, "no progress lines (a failure's diagnosis is still printed)");
  resume->add_flag("--no-images", no_images, "do not draw PNG pictures");

  auto* scenes = app.add_subcommand("scenes", "list the built-in scenes, or print one as TOML");
  std::string scene_name;
  scenes->add_option("NAME", scene_name, "a built-in scene to print as an editable file");

  auto* validate = app.add_subcommand("validate", "check scene files without running them");
  std::vector<std::string> files;
  validate->add_option("FILE", files, "scene files (or built-in names)")->required();

  auto* analyze = app.add_subcommand("analyze", "fracture statistics of a run, as JSON");
  fs::path analyze_dir;
  analyze->add_option("DIR", analyze_dir, "run directory (or a sweep's directory)")->required();

  auto* study = app.add_subcommand(
      "study", "measure the cost and error of every accuracy knob (study.csv, study.md, PNGs)");
  hf::StudyOptions study_opt;
  study->add_flag("--quick", study_opt.quick, "a few minutes on two cores (smaller cases)");
  study->add_option("--out,-o", study_opt.out, "output directory (default: study)");
  study->add_option("--scene", study_opt.scene, "base scene of the coupled group");
  study->add_option("--steps", study_opt.steps, "coupled steps (default: the scene's; quick: 60 %)");
  study->add_option("--nx", study_opt.nx, "lattice size of the coupled group (quick: 50)");
  study->add_option("--group", study_opt.groups,
                    "run only these groups: relaxation, diffusion, elastic, lithostatic, coupled");
  study->add_flag("--quiet,-q", quiet, "no progress lines");

  CLI11_PARSE(app, argc, argv);
  try {
    hf::set_thread_count(threads);
    opt.progress = quiet ? hf::io::ProgressMode::quiet : hf::io::ProgressMode::automatic;
    opt.images = !no_images;
    opt.steps = steps;
    if (*run) return run_command(scene_arg, opt);
    if (*resume) return static_cast<int>(hf::resume_run(resume_dir, opt));
    if (*scenes) {
      if (scene_name.empty()) {
        for (const auto& n : hf::builtin_scene_names()) {
          const hf::Scene s = hf::load_scene(n);
          std::printf("%-26s %s\n", n.c_str(), s.scene.description.c_str());
        }
      } else {
        std::fputs(std::string(hf::builtin_scene_text(scene_name)).c_str(), stdout);
      }
      return 0;
    }
    if (*validate) {
      for (const auto& f : files) {
        const hf::Scene s = hf::load_scene(f);
        hf::Simulation check(hf::sweep_size(s) ? hf::sweep_variant(s, 0) : s);
        std::printf("%s: ok (%s: %d particles%s, %lld steps)\n", f.c_str(),
                    s.scene.name.c_str(), check.particles().size(),
                    check.has_fluid() ? ", fluid grid" : "",
                    static_cast<long long>(s.time.steps));
      }
      return 0;
    }
    if (*analyze) return analyze_command(analyze_dir);
    if (*study) {
      const auto rows = hf::run_study(study_opt, [&](const std::string& line) {
        if (!quiet) std::fprintf(stderr, "study: %s\n", line.c_str());
      });
      std::fputs(hf::write_study(study_opt.out, rows).c_str(), stdout);
      std::fprintf(stderr, "study: wrote %s/study.csv, study.md and plots\n",
                   study_opt.out.string().c_str());
      return 0;
    }
  } catch (const hf::SceneError& e) {
    std::fprintf(stderr, "hydrofrac: invalid scene:\n%s\n", e.what());
    return 2;
  } catch (const hf::io::IoError& e) {
    std::fprintf(stderr, "hydrofrac: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydrofrac: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
