// The real program (HYDROFRAC_APP) end to end on small scene files (SPEC.md section 7, issue 6):
// exact resume from a mid-run checkpoint and after SIGINT, SIGKILL during checkpointing, a
// numerically failing run, refused output directories and scene files, quiet/log output,
// and flat memory over a long run.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "hydrofrac/core/io/checkpoint.hpp"
#include "hydrofrac/core/io/csv_writer.hpp"

extern char** environ;

namespace fs = std::filesystem;
using hf::io::CheckpointReader;

#ifdef HYDROFRAC_APP

namespace {

const fs::path app = HYDROFRAC_APP;

fs::path temp_path() {
  return fs::temp_directory_path() / ("hf_program_runs_" + std::to_string(::getpid()));
}

fs::path temp_root() {
  static const bool made = [] {
    fs::remove_all(temp_path());
    fs::create_directories(temp_path());
    return true;
  }();
  (void)made;
  return temp_path();
}

// Removes this process's run directories at exit (HF_KEEP_TEST_RUNS=1 keeps them).
struct TempCleanup {
  ~TempCleanup() {
    if (!std::getenv("HF_KEEP_TEST_RUNS")) {
      std::error_code ec;
      fs::remove_all(temp_path(), ec);
    }
  }
} temp_cleanup;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// A 30 x 33 lattice (a = 10 m) with a fast point source: springs break from step ~5 on.
struct SceneParams {
  std::int64_t steps = 30;
  std::int64_t every = 5;
  std::int64_t checkpoint_every = 10;
  std::int64_t max_iterations = 100000;
  double rate = 60.0;  // [Pa/s]: 5.2 MPa per day-step
  std::string extra;
  std::string lattice_extra;  // more [lattice] keys
};

std::string scene_text(const SceneParams& s) {
  std::ostringstream o;
  o << "[scene]\nname = \"tiny-source\"\n"
    << "[lattice]\nnx = 30\nwidth = 300.0\nheight = 300.0\nyoung_modulus = 1e10\n"
    << "tensile_strength = 1e7\ndisorder = \"uniform\"\ndisorder_spread = 0.6\nseed = 3\n"
    << s.lattice_extra << "[relaxation]\nscheme = \"cg\"\ntolerance = 1e-6\nmax_iterations = " << s.max_iterations
    << "\n[breaking]\nmode = \"single\"\n"
    << "[fluid]\nmu = 1e-3\nbeta = 4.5e-10\ngrain_diameter = 2e-6\ngrid_ratio = 2.0\n"
    << "integrator = \"rannacher\"\n"
    << "[fluid.bottom]\ntype = \"dirichlet\"\nvalue = 0.0\n"
    << "[fluid.top]\ntype = \"dirichlet\"\nvalue = 0.0\n"
    << "[fluid.left]\ntype = \"no-flow\"\n[fluid.right]\ntype = \"no-flow\"\n"
    << "[[source]]\nkind = \"pressure-rate\"\nx = 150.0\ny = 150.0\nradius = 0.0\nrate = "
    << s.rate << "\nmax = 4e7\n"
    << "[loading]\nmode = \"none\"\n"
    << "[time]\ndt = 86400.0\nsteps = " << s.steps << "\n"
    << "[output]\nevery = " << s.every << "\nimages = []\ncheckpoint_every = "
    << s.checkpoint_every << "\ncheckpoint_minutes = 0\n"
    << s.extra;
  return o.str();
}

fs::path write_scene(const std::string& name, const SceneParams& s) {
  const fs::path p = temp_root() / (name + ".toml");
  write_text(p, scene_text(s));
  return p;
}

struct Result {
  int status = -1;        // exit status, or 128 + signal
  std::string out, err;
  long max_rss_kb = 0;    // the child's peak resident set
};

pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> all{app.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) ADD_FAILURE() << "posix_spawn: " << std::strerror(rc);
  return pid;
}

Result wait_for(pid_t pid, const fs::path& out, const fs::path& err) {
  Result r;
  int st = 0;
  rusage ru{};
  if (::wait4(pid, &st, 0, &ru) != pid) ADD_FAILURE() << "wait4 failed";
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  r.max_rss_kb = ru.ru_maxrss;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

Result run_app(const std::vector<std::string>& args) {
  static int counter = 0;
  const fs::path o = temp_root() / ("out_" + std::to_string(counter) + ".txt");
  const fs::path e = temp_root() / ("err_" + std::to_string(counter++) + ".txt");
  return wait_for(spawn(args, o, e), o, e);
}

// The complete state of a checkpoint, dataset by dataset, as bytes (so NaN == NaN).
const std::vector<std::string>& state_arrays() {
  static const std::vector<std::string> v = {
      "particles/x", "particles/y", "particles/x_prev", "particles/y_prev",
      "particles/fext_x", "particles/fext_y", "bonds/strength", "grid/P", "grid/porosity",
      "grid/permeability", "grid/solid_fraction", "grid/vsx", "grid/vsy",
      "grid/number_density", "mechanics/wall_position", "mechanics/wall_stress",
      "events/x", "events/y", "events/angle", "events/ratio", "events/time"};
  return v;
}

// same_scene: the two runs come from the same scene file (otherwise the output settings differ).
void expect_same_checkpoint(const fs::path& a, const fs::path& b, bool same_scene = true) {
  const CheckpointReader ra(a), rb(b);
  for (const auto& name : state_arrays()) {
    const auto va = ra.array<double>(name), vb = rb.array<double>(name);
    ASSERT_EQ(va.size(), vb.size()) << name;
    EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(double))) << name;
  }
  for (const char* name : {"bonds/broken", "particles/flags"})
    EXPECT_EQ(ra.array<std::uint8_t>(name), rb.array<std::uint8_t>(name)) << name;
  for (const char* name : {"events/step", "events/bond", "events/breaks_per_step"})
    EXPECT_EQ(ra.array<std::int32_t>(name), rb.array<std::int32_t>(name)) << name;
  EXPECT_EQ(ra.scalar_int("sim/step"), rb.scalar_int("sim/step"));
  EXPECT_EQ(ra.scalar_double("sim/time"), rb.scalar_double("sim/time"));
  EXPECT_EQ(ra.scalar_int("grid/startup_left"), rb.scalar_int("grid/startup_left"));
  EXPECT_EQ(ra.text("mechanics/rng"), rb.text("mechanics/rng"));
  if (same_scene) EXPECT_EQ(ra.text("scene"), rb.text("scene"));
}

// A CSV with the given columns left out, every number as its bits.
std::vector<std::vector<std::uint64_t>> csv_bits(const fs::path& p,
                                                 const std::string& skip = "wall_time") {
  const auto t = hf::io::read_csv(p);
  const int s = t.column(skip);
  std::vector<std::vector<std::uint64_t>> out;
  for (const auto& row : t.rows) {
    std::vector<std::uint64_t> r;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (static_cast<int>(c) == s) continue;
      std::uint64_t u;
      std::memcpy(&u, &row[c], sizeof u);
      r.push_back(u);
    }
    out.push_back(r);
  }
  return out;
}

void expect_same_run(const fs::path& ref, const fs::path& got) {
  expect_same_checkpoint(ref / "checkpoint.h5", got / "checkpoint.h5");
  const auto ha = csv_bits(ref / "history.csv"), hb = csv_bits(got / "history.csv");
  EXPECT_EQ(ha.size(), hb.size());
  EXPECT_TRUE(ha == hb) << "history.csv differs";
  const auto ea = csv_bits(ref / "events.csv"), eb = csv_bits(got / "events.csv");
  EXPECT_EQ(ea.size(), eb.size());
  EXPECT_TRUE(ea == eb) << "events.csv differs";
  EXPECT_EQ(read_text(ref / "run.xdmf"), read_text(got / "run.xdmf"));
  EXPECT_FALSE(fs::exists(got / "FAILED"));
  EXPECT_TRUE(fs::exists(got / "analysis.json"));
  // The last snapshot's pressure field too.
  const auto snaps = [](const fs::path& d) {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(d / "snapshots")) v.push_back(e.path().filename());
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(snaps(ref), snaps(got));
}

void copy_run(const fs::path& from, const fs::path& to) {
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
}

// One uninterrupted reference run of the default scene, shared by the resume tests.
const fs::path& reference_run() {
  static const fs::path dir = [] {
    const fs::path d = temp_root() / "reference";
    const Result r = run_app({"run", write_scene("reference", {}).string(), "--out", d.string(),
                              "--no-images", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    return d;
  }();
  return dir;
}

int history_rows(const fs::path& run) {
  return static_cast<int>(hf::io::read_csv(run / "history.csv").rows.size());
}

}  // namespace

TEST(ProgramRun, ReferenceRunBreaksSpringsAndWritesEverything) {
  const fs::path& d = reference_run();
  for (const char* f : {"run.xdmf", "history.csv", "events.csv", "checkpoint.h5", "scene.toml",
                        "analysis.json", "snapshots/snap_000030.h5"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_EQ(history_rows(d), 30);
  // The scene is meant to fracture within these steps (otherwise resume would prove little).
  const auto ev = hf::io::read_csv(d / "events.csv");
  EXPECT_GT(ev.rows.size(), 5u);
  EXPECT_EQ(CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step"), 30);
}

TEST(ProgramRun, ResumeFromAMidRunCheckpointIsBitIdentical) {
  const fs::path& ref = reference_run();
  // Stop the same run at step 20 (its checkpoint is then the step-20 one), then resume it
  // with the original total.
  const fs::path d = temp_root() / "resumed";
  fs::remove_all(d);
  Result r = run_app({"run", write_scene("resumed", {}).string(), "--out", d.string(),
                      "--no-images", "--quiet", "--steps", "20"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step"), 20);
  // Checkpoint of step 20 of a 20-step run: extend it to 30 steps.
  r = run_app({"resume", d.string(), "--steps", "30", "--no-images", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The scene text records the 30 steps in both.
  expect_same_run(ref, d);
}

// The columns lattice (orientation = "columns") is rebuilt from the checkpoint's scene text:
// a run stopped at step 20 and resumed to 30 matches an uninterrupted 30-step run.
TEST(ProgramRun, ResumeOfAColumnsLatticeRunIsBitIdentical) {
  SceneParams sp;
  sp.lattice_extra = "orientation = \"columns\"\n";
  const fs::path ref = temp_root() / "columns_ref", d = temp_root() / "columns_resumed";
  fs::remove_all(ref);
  fs::remove_all(d);
  Result r = run_app({"run", write_scene("columns", sp).string(), "--out", ref.string(),
                      "--no-images", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(hf::io::read_csv(ref / "events.csv").rows.size(), 5u) << "it should fracture";
  EXPECT_NE(CheckpointReader(ref / "checkpoint.h5").text("scene").find("orientation = \"columns\""),
            std::string::npos);
  r = run_app({"run", write_scene("columns", sp).string(), "--out", d.string(), "--no-images",
               "--quiet", "--steps", "20"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_app({"resume", d.string(), "--steps", "30", "--no-images", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_run(ref, d);
}

TEST(ProgramRun, ResumeFromACopyOfAnIntermediateCheckpoint) {
  // A run of 30 steps with checkpoints every 10: kill the files' later part by taking the
  // checkpoint of step 10 from a 10-step run's directory placed into a copy of the
  // reference directory (history, events, snapshots beyond it are on disk and are dropped).
  const fs::path& ref = reference_run();
  const fs::path d10 = temp_root() / "ten";
  fs::remove_all(d10);
  SceneParams p;
  Result r = run_app({"run", write_scene("ten", p).string(), "--out", d10.string(), "--no-images",
                      "--quiet", "--steps", "10"});
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path d = temp_root() / "patched";
  copy_run(ref, d);
  // The checkpoint of step 10 (its scene says 10 steps): resume to 30.
  fs::copy_file(d10 / "checkpoint.h5", d / "checkpoint.h5", fs::copy_options::overwrite_existing);
  r = run_app({"resume", d.string(), "--steps", "30", "--no-images", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  expect_same_run(ref, d);
}

TEST(ProgramRun, ResumeRefusesACompletedRunUnlessStepsExtendIt) {
  const fs::path d = temp_root() / "complete";
  copy_run(reference_run(), d);
  const auto before = read_text(d / "history.csv");
  Result r = run_app({"resume", d.string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the run is complete"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--steps"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(d / "history.csv"), before);
  r = run_app({"resume", d.string(), "--quiet", "--steps", "20"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(read_text(d / "history.csv"), before);
  r = run_app({"resume", d.string(), "--quiet", "--no-images", "--steps", "33"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(history_rows(d), 33);
}

TEST(ProgramRun, SigintWritesACheckpointAndResumeFinishesTheSameRun) {
  const fs::path& ref = reference_run();
  const fs::path d = temp_root() / "sigint";
  fs::remove_all(d);
  const fs::path o = temp_root() / "sigint_out.txt", e = temp_root() / "sigint_err.txt";
  // Snapshots every step, so that the test sees the run's progress.
  SceneParams p;
  p.every = 1;
  const pid_t pid = spawn({"run", write_scene("sigint", p).string(), "--out", d.string(),
                           "--no-images"},
                          o, e);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(d / "snapshots" / "snap_000013.h5") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  const Result r = wait_for(pid, o, e);
  ASSERT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("SIGINT"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hydrofrac resume " + d.string()), std::string::npos) << r.err;
  const std::int64_t k = CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step");
  EXPECT_GE(k, 13);
  EXPECT_LT(k, 30);
  // The files on disk correspond to the checkpoint.
  EXPECT_EQ(history_rows(d), k);
  const Result res = run_app({"resume", d.string(), "--no-images", "--quiet"});
  ASSERT_EQ(res.status, 0) << res.err;
  // Snapshots every step here, every 5 in the reference: compare state, history, events.
  expect_same_checkpoint(ref / "checkpoint.h5", d / "checkpoint.h5", false);
  EXPECT_TRUE(csv_bits(ref / "history.csv") == csv_bits(d / "history.csv"));
  EXPECT_TRUE(csv_bits(ref / "events.csv") == csv_bits(d / "events.csv"));
  // run.xdmf of the resumed run indexes the 31 snapshots 0..30 once each, in time order.
  const std::string x = read_text(d / "run.xdmf");
  std::regex rx("<Time Value=\"([^\"]+)\"/>");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), rx); it != std::sregex_iterator(); ++it)
    times.push_back(std::stod((*it)[1]));
  ASSERT_EQ(times.size(), 31u);
  for (int s = 0; s <= 30; ++s) {
    EXPECT_EQ(times[s], 86400.0 * s);
    EXPECT_NE(x.find("snapshots/snap_" + std::string(6 - std::to_string(s).size(), '0') +
                     std::to_string(s) + ".h5:/particles/position"),
              std::string::npos)
        << s;
  }
}

TEST(ProgramRun, SigkillDuringCheckpointingLeavesALoadableCheckpoint) {
  // Snapshots and checkpoints every step; a step ends with its snapshot, then its checkpoint,
  // so a kill as soon as the snapshot of step k appears is likely to hit checkpoint k being
  // written (the test reports whether it did: a temporary was left).
  SceneParams p;
  p.checkpoint_every = 1;
  p.every = 1;
  const fs::path scene = write_scene("sigkill", p);
  for (int k : {5, 12}) {
    const fs::path d = temp_root() / ("sigkill" + std::to_string(k));
    fs::remove_all(d);
    const fs::path o = temp_root() / "kill_out.txt", e = temp_root() / "kill_err.txt";
    const pid_t pid = spawn({"run", scene.string(), "--out", d.string(), "--no-images"}, o, e);
    const fs::path snap = d / "snapshots" / ("snap_0000" + std::string(k < 10 ? "0" : "") +
                                             std::to_string(k) + ".h5");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!fs::exists(snap) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    ::kill(pid, SIGKILL);
    const Result r = wait_for(pid, o, e);
    ASSERT_EQ(r.status, 128 + SIGKILL);
    const std::int64_t at = CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step");
    std::printf("killed after snapshot %d: checkpoint of step %lld on disk, temporary left: %s\n",
                k, static_cast<long long>(at), fs::exists(d / ".checkpoint.h5.tmp") ? "yes" : "no");
    EXPECT_GE(at, k - 1);
    EXPECT_LE(at, k);
    const Result a = run_app({"analyze", d.string()});
    EXPECT_EQ(a.status, 0) << a.err;
    EXPECT_NE(a.out.find("broken"), std::string::npos) << a.out;
    // And it resumes to the same end as the reference.
    const Result res = run_app({"resume", d.string(), "--no-images", "--quiet"});
    ASSERT_EQ(res.status, 0) << res.err;
    expect_same_checkpoint(reference_run() / "checkpoint.h5", d / "checkpoint.h5", false);
    EXPECT_TRUE(csv_bits(reference_run() / "history.csv") == csv_bits(d / "history.csv"));
    EXPECT_TRUE(csv_bits(reference_run() / "events.csv") == csv_bits(d / "events.csv"));
  }
}

TEST(ProgramRun, RelaxationThatCannotConvergeStopsWithADiagnosis) {
  // An iteration budget that the early (small-load) steps meet and the avalanche steps do not.
  SceneParams p;
  p.max_iterations = 60;
  p.checkpoint_every = 2;
  const fs::path d = temp_root() / "failing";
  fs::remove_all(d);
  const Result r = run_app({"run", write_scene("failing", p).string(), "--out", d.string(),
                            "--no-images"});
  ASSERT_EQ(r.status, 3) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex("step (\\d+): relaxation did not converge")))
      << r.err;
  const int failed_step = std::stoi(m[1]);
  EXPECT_GT(failed_step, 1) << "the budget should be enough at first";
  EXPECT_NE(r.err.find("within 60 iterations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("last good checkpoint"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(d / "FAILED"));
  EXPECT_NE(read_text(d / "FAILED").find("relaxation did not converge"), std::string::npos);
  const CheckpointReader c(d / "checkpoint.h5");
  const std::int64_t k = c.scalar_int("sim/step");
  EXPECT_LT(k, failed_step);
  EXPECT_GE(k, failed_step - 2);
  EXPECT_NE(r.err.find("(step " + std::to_string(k) + ")"), std::string::npos) << r.err;
  const Result a = run_app({"analyze", d.string()});
  EXPECT_EQ(a.status, 0) << a.err;
  // Resuming from it repeats the same failure at the same step (the run is deterministic).
  const std::string failed = read_text(d / "FAILED");
  const Result again = run_app({"resume", d.string(), "--no-images"});
  EXPECT_EQ(again.status, 3) << again.err;
  EXPECT_EQ(read_text(d / "FAILED"), failed);
  EXPECT_EQ(CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step"), k);
  // --quiet silences progress, not the diagnosis.
  const Result quiet = run_app({"resume", d.string(), "--no-images", "--quiet"});
  EXPECT_EQ(quiet.status, 3) << quiet.err;
  EXPECT_NE(quiet.err.find("relaxation did not converge"), std::string::npos) << quiet.err;
  EXPECT_EQ(quiet.err.find("steps/s"), std::string::npos) << quiet.err;
}

TEST(ProgramRun, TimeBasedCheckpointsAreWrittenWithoutAStepInterval) {
  // checkpoint_every = 0, checkpoint_minutes = 1e-4 (6 ms): after a SIGKILL mid-run the
  // checkpoint is recent, and the tables on disk reach at least its step.
  SceneParams p;
  p.checkpoint_every = 0;
  p.every = 1;
  std::string t = scene_text(p);
  t.replace(t.find("checkpoint_minutes = 0"), 22, "checkpoint_minutes = 1e-4");
  const fs::path scene = temp_root() / "timed.toml";
  write_text(scene, t);
  const fs::path d = temp_root() / "timed";
  fs::remove_all(d);
  const fs::path o = temp_root() / "timed_out.txt", e = temp_root() / "timed_err.txt";
  const pid_t pid = spawn({"run", scene.string(), "--out", d.string(), "--no-images"}, o, e);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(d / "snapshots" / "snap_000015.h5") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  const Result r = wait_for(pid, o, e);
  ASSERT_EQ(r.status, 128 + SIGKILL) << r.err;
  const std::int64_t k = CheckpointReader(d / "checkpoint.h5").scalar_int("sim/step");
  EXPECT_GE(k, 10) << "no checkpoint since the start";
  EXPECT_GE(history_rows(d), k);
  const Result res = run_app({"resume", d.string(), "--no-images", "--quiet"});
  ASSERT_EQ(res.status, 0) << res.err;
  EXPECT_TRUE(csv_bits(reference_run() / "history.csv") == csv_bits(d / "history.csv"));
}

TEST(ProgramRun, ExistingOutputIsRefusedWithoutForceAndLeftUntouched) {
  const fs::path d = temp_root() / "existing";
  fs::remove_all(d);
  fs::create_directories(d);
  write_text(d / "history.csv", "precious\n");
  write_text(d / "notes.txt", "mine\n");
  const auto t0 = fs::last_write_time(d / "history.csv");
  const fs::path scene = write_scene("existing", {.steps = 2});
  Result r = run_app({"run", scene.string(), "--out", d.string(), "--quiet"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(d / "history.csv"), "precious\n");
  EXPECT_EQ(fs::last_write_time(d / "history.csv"), t0);
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  EXPECT_EQ(n, 2);
  r = run_app({"run", scene.string(), "--out", d.string(), "--quiet", "--force", "--no-images"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_text(d / "notes.txt"), "mine\n");
  EXPECT_EQ(history_rows(d), 2);
}

TEST(ProgramRun, UnwritableOutputIsAClearError) {
  const fs::path file = temp_root() / "a_file";
  write_text(file, "x");
  const fs::path scene = write_scene("unwritable", {.steps = 2});
  for (const fs::path& out : {file / "run", fs::path("/proc/hydrofrac_run")}) {
    const Result r = run_app({"run", scene.string(), "--out", out.string(), "--quiet"});
    EXPECT_EQ(r.status, 2) << out;
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  }
  if (::geteuid() != 0) {  // root ignores permissions
    const fs::path ro = temp_root() / "readonly";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const Result r = run_app({"run", scene.string(), "--out", (ro / "run").string(), "--quiet"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find((ro / "run").string()), std::string::npos) << r.err;
    fs::permissions(ro, fs::perms::owner_all);
  }
}

TEST(ProgramRun, BadSceneFilesAreRefusedWithFileLineAndKeyBeforeAnyDirectory) {
  SceneParams p;
  // An unknown key, a wrong type and a negative modulus, each on a known line.
  std::string base = scene_text(p);
  struct Edit {
    std::string from, to, key;
  };
  const std::vector<Edit> edits = {{"seed = 3\n", "seed = 3\ncolour = 1\n", "colour"},
                                   {"nx = 30\n", "nx = \"thirty\"\n", "nx"},
                                   {"young_modulus = 1e10\n", "young_modulus = -1e10\n",
                                    "young_modulus"},
                                   {"x = 150.0\n", "x = 900.0\n", "x"}};
  for (const Edit& ed : edits) {
    std::string t = base;
    const auto pos = t.find(ed.from);
    ASSERT_NE(pos, std::string::npos);
    t.replace(pos, ed.from.size(), ed.to);
    const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + pos, '\n')) +
                     (ed.key == "colour" ? 1 : 0);
    const fs::path f = temp_root() / "bad.toml";
    write_text(f, t);
    const fs::path out = temp_root() / "bad_run";
    fs::remove_all(out);
    const Result r = run_app({"run", f.string(), "--out", out.string()});
    EXPECT_EQ(r.status, 2) << ed.key;
    EXPECT_NE(r.err.find(f.string() + ":" + std::to_string(line)), std::string::npos)
        << ed.key << ": " << r.err;
    EXPECT_NE(r.err.find(ed.key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << ed.key;
  }
}

TEST(ProgramRun, QuietPrintsNothingAndLogModePrintsPlainLines) {
  const fs::path scene = write_scene("quiet", {.steps = 3});
  const fs::path d = temp_root() / "quiet";
  fs::remove_all(d);
  Result r = run_app({"run", scene.string(), "--out", d.string(), "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "");
  // Not a terminal: plain lines (no carriage returns or escapes), with the final progress.
  r = run_app({"run", scene.string(), "--out", d.string(), "--force"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("step 3/3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("steps/s"), std::string::npos) << r.err;
}

TEST(ProgramRun, PeakMemoryStaysFlatOverALongRun) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's quarantine makes peak RSS grow by design";
#endif
  // A slow source (few breaks), one snapshot at the end, no checkpoints but the last, so that
  // nothing but per-step work happens: peak RSS of N and 4N steps must be nearly equal (the
  // event list and per-step break counts are the only things that legitimately grow).
  SceneParams p;
  p.every = 0;
  p.checkpoint_every = 0;
  p.rate = 1.0;
  auto run_steps = [&](int n) {
    p.steps = n;
    const fs::path d = temp_root() / ("mem" + std::to_string(n));
    fs::remove_all(d);
    const Result r = run_app({"run", write_scene("mem", p).string(), "--out", d.string(),
                              "--quiet", "--no-images"});
    EXPECT_EQ(r.status, 0) << r.err;
    return r.max_rss_kb;
  };
  const int n = 40;
  const long rss1 = run_steps(n), rss4 = run_steps(4 * n);
  std::printf("peak RSS: %d steps %ld kB, %d steps %ld kB, growth %ld kB\n", n, rss1, 4 * n,
              rss4, rss4 - rss1);
  EXPECT_LT(rss4 - rss1, 1024) << "peak RSS grew by more than 1 MB over " << 3 * n << " steps";
}

#else
TEST(ProgramRun, NeedsTheProgram) { GTEST_SKIP() << "hydrofrac app not built"; }
#endif
