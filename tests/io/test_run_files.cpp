// history.csv / events.csv writers, the run directory, disk-full and unwritable-path errors,
// the stop-signal flag and the progress reporter.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "hydrofrac/core/io/atomic_file.hpp"
#include "hydrofrac/core/io/checkpoint_schedule.hpp"
#include "hydrofrac/core/io/csv_writer.hpp"
#include "hydrofrac/core/io/field_ref.hpp"
#include "hydrofrac/core/io/progress.hpp"
#include "hydrofrac/core/io/run_directory.hpp"
#include "hydrofrac/core/io/stop_signal.hpp"
#include "io_test_state.hpp"

using namespace hf::io;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(Csv, FullPrecisionRoundTripAndHeader) {
  const auto dir = hf::iotest::fresh_dir("csv");
  const std::vector<double> awkward = {0.1, 1.0 / 3.0, -2.5e-310, 6.02214076e23, 12, 1e300};
  {
    CsvWriter w(dir / "history.csv", history_columns());
    for (int r = 0; r < 3; ++r) {
      std::vector<double> row(history_columns().size());
      for (std::size_t c = 0; c < row.size(); ++c)
        row[c] = awkward[(c + r) % awkward.size()] * (r + 1);
      row[1] = r;  // step
      w.row(row);
    }
    EXPECT_THROW(w.row({1, 2}), IoError);
  }
  const std::string text = slurp(dir / "history.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "time,step,broken_springs,mean_stress,differential_stress,source_pressure,seepage_fx,"
            "seepage_fy,relax_iterations,relax_residual,relax_displacement,wall_time");
  const CsvTable t = read_csv(dir / "history.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  for (int r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c == 1) continue;
      const double want = awkward[(c + r) % awkward.size()] * (r + 1);
      EXPECT_EQ(std::memcmp(&t.rows[r][c], &want, 8), 0) << r << "," << c;
    }
  EXPECT_EQ(t.column("step"), 1);
  // Integers are written as integers.
  EXPECT_NE(text.find(",2,"), std::string::npos);

  // Resume: drop rows after the checkpoint's step, append with a matching header.
  truncate_csv_after(dir / "history.csv", "step", 1);
  EXPECT_EQ(read_csv(dir / "history.csv").rows.size(), 2u);
  {
    CsvWriter w(dir / "history.csv", history_columns(), /*append=*/true);
    std::vector<double> row(history_columns().size(), 7.0);
    w.row(row);
  }
  const CsvTable t2 = read_csv(dir / "history.csv");
  ASSERT_EQ(t2.rows.size(), 3u);
  EXPECT_EQ(t2.rows[2][0], 7.0);
  EXPECT_THROW(CsvWriter(dir / "history.csv", event_columns(), true), IoError);  // other header
  // A torn last line (crash mid-write) is dropped by truncate_csv_after.
  { std::ofstream(dir / "history.csv", std::ios::app) << "9,9,9"; }
  truncate_csv_after(dir / "history.csv", "step", 100);
  EXPECT_EQ(read_csv(dir / "history.csv").rows.size(), 3u);
  fs::remove_all(dir);
}

TEST(Csv, DiskFullIsAClearError) {
  // /dev/full accepts the open and fails every write with ENOSPC.
  try {
    CsvWriter w("/dev/full", event_columns());
    for (int k = 0; k < 10000; ++k) w.row({1, 2, 3, 4, 5, 6, 7});
    w.flush();
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("disk is full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, ReplacesAndReportsUnwritablePaths) {
  const auto dir = hf::iotest::fresh_dir("atomic");
  atomic_write_file(dir / "a.txt", "first");
  atomic_write_file(dir / "a.txt", "second");
  EXPECT_EQ(slurp(dir / "a.txt"), "second");
  EXPECT_FALSE(fs::exists(dir / ".a.txt.tmp"));
  { std::ofstream(dir / "plain") << "x"; }
  EXPECT_THROW(atomic_write_file(dir / "plain" / "a.txt", "x"), IoError);     // ENOTDIR
  EXPECT_THROW(atomic_write_file(dir / "missing" / "a.txt", "x"), IoError);   // no directory
  EXPECT_THROW(atomic_write_file("/proc/hydrofrac_test.txt", "x"), IoError);  // refused
  EXPECT_THROW(require_writable_directory("/proc"), IoError);
  EXPECT_THROW(require_writable_directory(dir / "plain"), IoError);
  EXPECT_NO_THROW(require_writable_directory(dir));
  fs::remove_all(dir);
}

TEST(RunDirectory, RefusesToOverwriteUnlessForced) {
  const auto base = hf::iotest::fresh_dir("rundir");
  const auto root = base / "run1";
  RunDirectory d = create_run_directory(root, false);
  EXPECT_TRUE(fs::is_directory(d.snapshots()));
  EXPECT_TRUE(fs::is_directory(d.images()));
  { std::ofstream(d.history_csv()) << "old"; }
  { std::ofstream(root / "notes.txt") << "mine"; }
  try {
    create_run_directory(root, false);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(d.history_csv()));  // nothing was touched
  create_run_directory(root, true);
  EXPECT_FALSE(fs::exists(d.history_csv()));    // outputs removed...
  EXPECT_TRUE(fs::exists(root / "notes.txt"));  // ...other files kept
  // Unwritable places: under a regular file, inside /proc.
  EXPECT_THROW(create_run_directory(root / "notes.txt" / "sub", false), IoError);
  EXPECT_THROW(create_run_directory("/proc/hydrofrac_run", false), IoError);
  // Resume needs a checkpoint.
  EXPECT_THROW(open_run_directory(root), IoError);
  { std::ofstream(d.checkpoint()) << "x"; }
  EXPECT_NO_THROW(open_run_directory(root));
  fs::remove_all(base);
}

TEST(StopSignal, SigintAndSigtermSetTheFlag) {
  install_stop_handlers();
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
  std::raise(SIGTERM);
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal(), SIGTERM);
  EXPECT_STREQ(stop_signal_name(), "SIGTERM");
  clear_stop_request();
  std::raise(SIGINT);
  EXPECT_EQ(stop_signal(), SIGINT);
  clear_stop_request();
  uninstall_stop_handlers();
}

TEST(StopSignal, SecondSignalTerminates) {
  EXPECT_EXIT(
      {
        install_stop_handlers();
        std::raise(SIGINT);
        std::raise(SIGINT);
        std::_Exit(0);  // not reached
      },
      testing::KilledBySignal(SIGINT), "");
}

TEST(Progress, LogModePrintsPeriodicLinesWithRateAndEta) {
  std::FILE* f = std::tmpfile();
  ProgressReporter pr(1000, 0, ProgressMode::log, f, 10.0);
  pr.update({0, 0.0, 0}, 0.0);      // first line at once
  pr.update({50, 5.0, 1}, 5.0);     // too soon: nothing
  pr.update({100, 10.0, 3}, 10.0);  // 10 steps/s, 900 left -> ETA 1m30s
  pr.finish({1000, 100.0, 42}, 100.0);
  std::rewind(f);
  std::string out(4096, '\0');
  out.resize(std::fread(out.data(), 1, out.size(), f));
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3) << out;
  EXPECT_NE(out.find("step 100/1000  t = 10 s  broken 3  10 steps/s  ETA 1m30s"), std::string::npos)
      << out;
  EXPECT_NE(out.find("step 1000/1000"), std::string::npos);
  EXPECT_NE(out.find("done in 1m40s"), std::string::npos) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(Progress, TerminalModeRewritesOneLineAndQuietPrintsNothing) {
  std::FILE* f = std::tmpfile();
  ProgressReporter pr(100, 0, ProgressMode::terminal, f, 10.0, 0.25);
  pr.update({1, 0.1, 0}, 0.0);
  pr.update({2, 0.2, 0}, 0.1);  // within 0.25 s: skipped
  pr.update({3, 0.3, 0}, 0.5);
  pr.message("checkpoint written");
  pr.finish({100, 10, 5}, 2.0);
  std::rewind(f);
  std::string out(4096, '\0');
  out.resize(std::fread(out.data(), 1, out.size(), f));
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\r'), 5) << out;  // 2 updates, clear (2), finish
  EXPECT_NE(out.find("checkpoint written\n"), std::string::npos);
  EXPECT_EQ(out.back(), '\n');
  std::FILE* g = std::tmpfile();
  ProgressReporter q(100, 0, ProgressMode::quiet, g);
  q.update({1, 0, 0}, 0);
  q.message("x");
  q.diagnosis("y");
  q.finish({100, 0, 0}, 1);
  std::rewind(g);
  std::string quiet(64, '\0');
  quiet.resize(std::fread(quiet.data(), 1, quiet.size(), g));
  EXPECT_EQ(quiet, "y\n") << "quiet: no progress or messages, but diagnoses";
  std::fclose(g);
  EXPECT_EQ(ProgressReporter::format_duration(45), "45s");
  EXPECT_EQ(ProgressReporter::format_duration(7500), "2h05m");
  EXPECT_EQ(ProgressReporter::format_duration(90000), "1d01h");
}

TEST(FiniteCheck, NamesTheFieldAndTheIndex) {
  std::vector<double> x = {1, 2, 3}, v = {0, 0, 0, 0, 0, 0};
  std::vector<float> f = {1.f, 2.f};
  std::vector<std::uint8_t> flags = {255, 0, 1};
  EXPECT_FALSE(first_non_finite({{"x", x}, {"v", v, 2}, {"f", f}, {"flags", flags}}));
  v[3] = std::numeric_limits<double>::quiet_NaN();
  const auto bad = first_non_finite({{"x", x}, {"velocity", v, 2}});
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->field, "velocity");
  EXPECT_EQ(bad->tuple, 1u);
  EXPECT_EQ(bad->component, 1u);
  EXPECT_EQ(bad->describe(), "velocity[1].1 is NaN");
  f[1] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(first_non_finite({{"f", f}})->describe(), "f[1] is -inf");
}

TEST(CheckpointSchedule, EveryNStepsOrTSeconds) {
  CheckpointSchedule s{.every_steps = 100, .every_seconds = 600};
  EXPECT_FALSE(s.due(99, 10));
  EXPECT_TRUE(s.due(100, 10));
  EXPECT_TRUE(s.due(5, 600));
  s.written(100, 30);
  EXPECT_FALSE(s.due(150, 300));
  EXPECT_TRUE(s.due(200, 300));
  CheckpointSchedule never;
  EXPECT_FALSE(never.due(1000000, 1e9));
}
