#include "hydrofrac/core/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "hydrofrac/core/fracture_stats.hpp"
#include "hydrofrac/core/io/atomic_file.hpp"
#include "hydrofrac/core/io/checkpoint.hpp"
#include "hydrofrac/core/io/csv_writer.hpp"
#include "hydrofrac/core/io/io_error.hpp"
#include "hydrofrac/core/io/run_directory.hpp"
#include "hydrofrac/core/io/snapshot_writer.hpp"
#include "hydrofrac/core/io/stop_signal.hpp"
#include "hydrofrac/core/io/run_pictures.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace hf {

namespace fs = std::filesystem;

std::filesystem::path default_run_directory(const Scene& scene) {
  return fs::path("runs") / scene.scene.name;
}

namespace {

using clock_type = std::chrono::steady_clock;

// Displacements since the start, for snapshots.
struct SnapshotFields {
  std::vector<real> ux, uy, ratio;
};

class RunLoop {
 public:
  RunLoop(const io::RunDirectory& dir, std::unique_ptr<Simulation> sim, const RunOptions& opt,
          bool resumed)
      : dir_(dir), sim_(std::move(sim)), opt_(opt), snaps_(dir.root),
        history_(dir.history_csv(), io::history_columns(), resumed),
        events_(dir.events_csv(), io::event_columns(), resumed),
        progress_(total_steps(), sim_->step_index(), opt.progress),
        checkpoint_step_(resumed ? sim_->step_index() : -1), resumed_(resumed) {}

  RunStatus run() {
    io::install_stop_handlers();
    io::clear_stop_request();
    last_checkpoint_ = clock_type::now();
    const Scene& sc = sim_->scene();
    progress_.message(
        std::string("hydrofrac: ") + (resumed_ ? "resuming '" : "running '") + sc.scene.name +
        "' in " + dir_.root.string() +
        (resumed_ ? " from step " + std::to_string(sim_->step_index()) + " to " : " (") +
        std::to_string(total_steps()) + (resumed_ ? "" : " steps)"));
    try {
      if (sim_->step_index() == 0) {
        sim_->settle();
        outputs(true, opt_.images && image_due(0));
        checkpoint();
      }
      while (sim_->step_index() < total_steps()) {
        const std::size_t before = sim_->events().size();
        const StepRecord r = sim_->step();
        write_history(r);
        write_events(before);
        const std::int64_t n = sim_->step_index();
        const bool last = n == total_steps();
        outputs(last || (sc.output.every > 0 && n % sc.output.every == 0),
                opt_.images && (last || image_due(n)));
        if (last || checkpoint_due(n)) checkpoint();
        else flush_tables_if_due();
        progress_.update({n, sim_->time(), sim_->broken_count()});
        if (io::stop_requested() && !last) {  // at the last step: just complete
          checkpoint();
          progress_.finish({n, sim_->time(), sim_->broken_count()});
          progress_.diagnosis(std::string("hydrofrac: stopped by ") + io::stop_signal_name() +
                            " at step " + std::to_string(n) + "; checkpoint written. Resume with:\n" +
                            "  hydrofrac resume " + dir_.root.string());
          io::uninstall_stop_handlers();
          return RunStatus::interrupted;
        }
      }
    } catch (const SimulationError& e) {
      history_.flush();
      events_.flush();
      progress_.finish({sim_->step_index(), sim_->time(), sim_->broken_count()});
      progress_.diagnosis(
          std::string("hydrofrac: run stopped: ") + e.what() +
          (checkpoint_step_ >= 0
               ? "\n  the last good checkpoint (step " + std::to_string(checkpoint_step_) +
                     ") is kept in " + dir_.checkpoint().string()
               : std::string("\n  no checkpoint was written (the run failed before its first)")));
      io::atomic_write_file(dir_.root / "FAILED", std::string(e.what()) + "\n");
      io::uninstall_stop_handlers();
      return RunStatus::failed;
    }
    progress_.finish({sim_->step_index(), sim_->time(), sim_->broken_count()});
    write_analysis();
    io::uninstall_stop_handlers();
    return RunStatus::completed;
  }

 private:
  std::int64_t total_steps() const {
    return opt_.steps >= 0 ? opt_.steps : sim_->scene().time.steps;
  }

  bool image_due(std::int64_t n) const {
    const auto& o = sim_->scene().output;
    for (auto s : o.images)
      if (s == n) return true;
    return o.image_every > 0 && n % o.image_every == 0;
  }

  // history.csv and events.csv reach the disk at least every 10 s, so a long run can be
  // followed (plot_run.py) between checkpoints; resume still drops rows past its checkpoint.
  void flush_tables_if_due() {
    const auto now = clock_type::now();
    if (std::chrono::duration<double>(now - last_flush_).count() < 10.0) return;
    history_.flush();
    events_.flush();
    last_flush_ = now;
  }

  bool checkpoint_due(std::int64_t n) const {
    const auto& o = sim_->scene().output;
    if (o.checkpoint_every > 0 && n % o.checkpoint_every == 0) return true;
    const double minutes =
        std::chrono::duration<double>(clock_type::now() - last_checkpoint_).count() / 60.0;
    return o.checkpoint_minutes > 0 && minutes >= o.checkpoint_minutes;
  }

  void write_history(const StepRecord& r) {
    history_.row({r.time, static_cast<double>(r.step), static_cast<double>(r.broken_total),
                  r.mean_stress, r.differential_stress, r.source_pressure, r.seepage_fx,
                  r.seepage_fy, static_cast<double>(r.relax_iterations), r.relax_residual,
                  r.relax_displacement, r.wall_time});
  }

  void write_events(std::size_t from) {
    const auto& ev = sim_->events();
    for (std::size_t k = from; k < ev.size(); ++k) {
      const auto& e = ev[k];
      events_.row({static_cast<double>(e.event.step), e.time, static_cast<double>(e.event.bond),
                   e.event.x, e.event.y, e.event.angle * 180.0 / 3.14159265358979323846,
                   e.event.ratio});
    }
  }

  // The snapshot and the pictures due at this step; the stress field (computed on demand,
  // not kept between steps) is computed once for both.
  void outputs(bool snap, bool pictures) {
    if (!snap && !pictures) return;
    const StressField s = sim_->stress();
    if (snap) snapshot(s);
    if (pictures) images(s);
  }

  void snapshot(const StressField& s) {
    const ParticleStore& p = sim_->particles();
    const auto n = static_cast<std::size_t>(p.size());
    SnapshotFields& f = fields_;
    sim_->displacements(f.ux, f.uy);
    f.ratio = sim_->mechanics().strength_ratios();
    io::SnapshotFrame fr;
    fr.step = sim_->step_index();
    fr.time = sim_->time();
    fr.particles = &p;
    fr.particle_fields = {{"stress_xx", s.sxx}, {"stress_yy", s.syy}, {"stress_xy", s.sxy},
                          {"mean_stress", s.mean}, {"differential_stress", s.differential},
                          {"s1_angle", s.angle}};
    fr.particle_vectors = {{"displacement", f.ux.data(), f.uy.data(), n}};
    fr.bonds = &sim_->bonds();
    fr.bond_fields = {{"tension_ratio", f.ratio}};
    fr.grid = sim_->grid();
    snaps_.write(fr);
  }

  void images(const StressField& s) {
    io::write_run_pictures(dir_.images(), sim_->step_index(), sim_->time(), sim_->particles(),
                           sim_->bonds(), sim_->grid(), s.differential.data());
  }

  void checkpoint() {
    // The tables on disk hold at least every row up to the checkpoint (resume drops the rest).
    history_.flush();
    events_.flush();
    io::CheckpointWriter w(dir_.checkpoint());
    w.text("scene", scene_to_toml(sim_->scene()));
    w.scalar("total_steps", static_cast<std::int64_t>(total_steps()));
    sim_->save(w);
    w.commit();
    checkpoint_step_ = sim_->step_index();
    last_checkpoint_ = clock_type::now();
  }

  void write_analysis() {
    const auto [xs, ys] = sim_->source_position();
    const FractureStats st = fracture_stats(sim_->particles(), sim_->bonds(), xs, ys,
                                            sim_->breaks_per_step());
    io::atomic_write_file(dir_.root / "analysis.json", to_json(st));
  }

  io::RunDirectory dir_;
  std::unique_ptr<Simulation> sim_;
  RunOptions opt_;
  io::SnapshotWriter snaps_;
  io::CsvWriter history_, events_;
  io::ProgressReporter progress_;
  SnapshotFields fields_;
  clock_type::time_point last_checkpoint_;
  clock_type::time_point last_flush_ = clock_type::now();
  std::int64_t checkpoint_step_;
  bool resumed_;
};

}  // namespace

RunStatus run_scene(const Scene& scene, const RunOptions& options) {
  validate_scene(scene);
  RunOptions opt = options;
  if (opt.out.empty()) opt.out = default_run_directory(scene);
  Scene resolved = scene;  // records the number of steps this run was asked for
  if (opt.steps >= 0) resolved.time.steps = opt.steps;
  opt.steps = -1;
  auto sim = std::make_unique<Simulation>(resolved);  // builds (and checks) before touching disk
  const io::RunDirectory dir = io::create_run_directory(opt.out, opt.force);
  io::atomic_write_file(dir.scene(), scene_to_toml(resolved));
  RunLoop loop(dir, std::move(sim), opt, false);
  return loop.run();
}

RunStatus resume_run(const std::filesystem::path& root, const RunOptions& options) {
  const io::RunDirectory dir = io::open_run_directory(root);
  std::unique_ptr<Simulation> sim;
  std::int64_t step = 0;
  std::int64_t total = 0;
  {
    const io::CheckpointReader r(dir.checkpoint());
    Scene scene = parse_scene_string(r.text("scene"), dir.checkpoint().string() + ":scene");
    total = r.scalar_int("total_steps");
    step = r.scalar_int("sim/step");
    if (options.steps < 0 && step >= total)
      throw io::IoError(dir.root, "the run is complete (step " + std::to_string(step) + " of " +
                                      std::to_string(total) +
                                      "); to extend it, resume with --steps N, N > " +
                                      std::to_string(step));
    if (options.steps >= 0 && options.steps <= step)
      throw io::IoError(dir.root, "--steps " + std::to_string(options.steps) +
                                      " does not extend the run: its checkpoint is at step " +
                                      std::to_string(step));
    scene.time.steps = options.steps >= 0 ? options.steps : total;
    sim = std::make_unique<Simulation>(scene);
    sim->restore(r);
    step = sim->step_index();
  }
  // Drop what was written after the checkpoint, so the resumed run's output is exactly an
  // uninterrupted run's.
  io::truncate_csv_after(dir.history_csv(), "step", static_cast<double>(step));
  io::truncate_csv_after(dir.events_csv(), "step", static_cast<double>(step));
  io::SnapshotWriter(dir.root).discard_after(step);
  std::remove((dir.root / "FAILED").c_str());
  RunOptions opt = options;
  opt.steps = -1;
  RunLoop loop(dir, std::move(sim), opt, true);
  return loop.run();
}

}  // namespace hf
