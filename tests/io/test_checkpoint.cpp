// Checkpoints: a complete state round-trips bit-identically, and a process SIGKILLed while
// writing a new checkpoint leaves the previous one loadable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "hydrofrac/core/io/checkpoint.hpp"
#include "io_test_state.hpp"

using namespace hf;
using namespace hf::io;

namespace {
template <class T, class A>  // plain or staggered_vector
bool same_bits(const std::vector<T, A>& a, const std::vector<T, A>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
}  // namespace

TEST(Checkpoint, RoundTripIsBitIdentical) {
  const auto dir = iotest::fresh_dir("ckpt");
  auto s = iotest::make_state(30);
  // Make the numbers awkward: not representable in short decimal, one NaN-free denormal.
  for (auto& v : s.lattice.particles.x) v += 1e-17 * std::sqrt(v + 2.0);
  s.lattice.particles.fx[3] = std::numeric_limits<double>::denorm_min();
  std::mt19937_64 rng(12345);
  rng.discard(1000);
  std::vector<std::uint64_t> rng_state;  // mt19937_64 state words and position
  {
    std::stringstream ss;
    ss << rng;
    for (std::uint64_t w; ss >> w;) rng_state.push_back(w);
  }
  const std::string scene = "[lattice]\nnx = 30\n# a comment with \"quotes\"\n";
  {
    CheckpointWriter w(dir / "checkpoint.h5");
    save_particles(w, "particles", s.lattice.particles);
    save_bonds(w, "bonds", s.lattice.bonds);
    save_grid(w, "grid", s.grid);
    w.array("walls/position", std::vector<double>{0.1, 0.9, 0.2, 0.8});
    w.array("rng/mt19937_64", rng_state);
    w.scalar("step", std::int64_t{1234});
    w.scalar("time", 3.0e4 / 7.0);
    w.scalar("seed", std::uint64_t{0xffffffffffffffffULL});
    w.text("scene", scene);
    w.commit();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / ".checkpoint.h5.tmp"));
  if (iotest::have("/usr/bin/h5dump"))  // HDF5's own tool reads it
    EXPECT_EQ(iotest::run("/usr/bin/h5dump '" + (dir / "checkpoint.h5").string() + "' > /dev/null"),
              0);
  const CheckpointReader r(dir / "checkpoint.h5");
  const ParticleStore p = load_particles(r, "particles");
  const auto& q = s.lattice.particles;
  EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.x_prev, q.x_prev) &&
              same_bits(p.y_prev, q.y_prev) && same_bits(p.radius, q.radius) &&
              same_bits(p.fluid_radius, q.fluid_radius) && same_bits(p.fx, q.fx) &&
              same_bits(p.fy, q.fy) && same_bits(p.fext_x, q.fext_x) &&
              same_bits(p.fext_y, q.fext_y) && same_bits(p.flags, q.flags));
  const BondStore b = load_bonds(r, "bonds", p.size());
  const auto& c = s.lattice.bonds;
  EXPECT_TRUE(same_bits(b.i, c.i) && same_bits(b.j, c.j) && same_bits(b.rest, c.rest) &&
              same_bits(b.k, c.k) && same_bits(b.strength, c.strength) &&
              same_bits(b.broken, c.broken));
  BondStore c2 = c;
  c2.build_incidence(q.size());
  EXPECT_TRUE(same_bits(b.inc_first, c2.inc_first) && same_bits(b.inc_bond, c2.inc_bond));
  const PressureGrid g = load_grid(r, "grid");
  EXPECT_EQ(g.nx(), s.grid.nx());
  EXPECT_EQ(g.ny(), s.grid.ny());
  EXPECT_EQ(g.spacing(), s.grid.spacing());
  EXPECT_TRUE(same_bits(g.P, s.grid.P) && same_bits(g.porosity, s.grid.porosity) &&
              same_bits(g.permeability, s.grid.permeability) && same_bits(g.vsx, s.grid.vsx));
  EXPECT_EQ(r.array<double>("walls/position"), (std::vector<double>{0.1, 0.9, 0.2, 0.8}));
  // The RNG continues exactly where it left off.
  std::stringstream ss;
  for (auto w : r.array<std::uint64_t>("rng/mt19937_64")) ss << w << ' ';
  std::mt19937_64 back;
  ss >> back;
  EXPECT_EQ(back(), rng());
  EXPECT_EQ(r.scalar_int("step"), 1234);
  EXPECT_EQ(r.scalar_double("time"), 3.0e4 / 7.0);
  EXPECT_EQ(r.scalar_uint("seed"), 0xffffffffffffffffULL);
  EXPECT_EQ(r.text("scene"), scene);
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, UncommittedWriterLeavesThePreviousOne) {
  const auto dir = iotest::fresh_dir("ckpt_abort");
  {
    CheckpointWriter w(dir / "checkpoint.h5");
    w.scalar("step", std::int64_t{1});
    w.commit();
  }
  {
    CheckpointWriter w(dir / "checkpoint.h5");
    w.scalar("step", std::int64_t{2});
    // an exception in the caller: no commit
  }
  EXPECT_EQ(CheckpointReader(dir / "checkpoint.h5").scalar_int("step"), 1);
  EXPECT_FALSE(std::filesystem::exists(dir / ".checkpoint.h5.tmp"));
  // Not a checkpoint / missing / unwritable directory: clear errors.
  EXPECT_THROW(CheckpointReader(dir / "none.h5"), IoError);
  EXPECT_THROW(CheckpointWriter(dir / "no_such_dir" / "checkpoint.h5"), IoError);
  std::filesystem::remove_all(dir);
}

// A child writes large checkpoints in a loop (each one self-consistent: every value equals
// its step); the parent SIGKILLs it, then loads what is on disk. Half of the kills are timed
// to land while the new file is being written to disk (as soon as its temporary appears, plus
// 0-2 ms), the others at random moments.
TEST(Checkpoint, SigkillWhileWritingLeavesALoadableCheckpoint) {
  const auto dir = iotest::fresh_dir("ckpt_kill");
  const auto path = dir / "checkpoint.h5";
  const auto tmp = dir / ".checkpoint.h5.tmp";
  const std::size_t n = 1 << 19;  // 2 x 4 MiB of doubles per checkpoint
  auto write_one = [&](std::int64_t step) {
    CheckpointWriter w(path);
    std::vector<double> v(n, static_cast<double>(step));
    w.scalar("step", step);
    w.array("a", v);
    w.array("b", v);
    w.scalar("done", std::int64_t{1});
    w.commit();
  };
  write_one(0);
  std::mt19937 rng(7);
  std::int64_t last_seen = 0;
  int killed_mid_write = 0;
  for (int round = 0; round < 8; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (std::int64_t step = 1000 * (round + 1);; ++step) write_one(step);
      _exit(0);
    }
    if (round % 2 == 0) {
      const auto t0 = std::chrono::steady_clock::now();
      while (!std::filesystem::exists(tmp) &&
             std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
      }
      std::this_thread::sleep_for(std::chrono::microseconds(rng() % 2000));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20 + rng() % 150));
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    killed_mid_write += std::filesystem::exists(tmp) ? 1 : 0;
    const CheckpointReader r(path);
    const std::int64_t step = r.scalar_int("step");
    EXPECT_EQ(r.scalar_int("done"), 1);
    const auto a = r.array<double>("a"), b = r.array<double>("b");
    ASSERT_EQ(a.size(), n);
    for (std::size_t k = 0; k < n; k += 4099) {
      ASSERT_EQ(a[k], static_cast<double>(step));
      ASSERT_EQ(b[k], static_cast<double>(step));
    }
    EXPECT_TRUE(step == last_seen || step >= 1000 * (round + 1)) << step;
    last_seen = step;
  }
  // The kills did land mid-write (a partial temporary was left behind) in most timed rounds.
  std::printf("killed while the temporary was on disk in %d of 8 rounds\n", killed_mid_write);
  EXPECT_GE(killed_mid_write, 2);
  // A new writer after a kill overwrites the stale temporary and works.
  write_one(99);
  EXPECT_EQ(CheckpointReader(path).scalar_int("step"), 99);
  EXPECT_FALSE(std::filesystem::exists(tmp));
  std::filesystem::remove_all(dir);
}

// A write that runs out of space (here: the file-size limit, which fails writes with EFBIG as a
// full disk fails them with ENOSPC) is a clear IoError, and the previous checkpoint survives.
TEST(Checkpoint, FailedWriteIsAnErrorAndKeepsThePreviousCheckpoint) {
  const auto dir = iotest::fresh_dir("ckpt_full");
  const auto path = dir / "checkpoint.h5";
  {
    CheckpointWriter w(path);
    w.scalar("step", std::int64_t{7});
    w.array("a", std::vector<double>(1000, 7.0));
    w.commit();
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    rlimit lim{1 << 20, 1 << 20};  // 1 MiB per file
    setrlimit(RLIMIT_FSIZE, &lim);
    try {
      CheckpointWriter w(path);
      w.scalar("step", std::int64_t{8});
      w.array("a", std::vector<double>(1 << 20, 8.0));  // 8 MiB
      w.commit();
    } catch (const IoError& e) {
      const std::string m = e.what();
      _exit(m.find("checkpoint.h5") != std::string::npos ? 3 : 4);
    }
    _exit(5);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "3 = IoError naming the file, 5 = no error";
  const CheckpointReader r(path);
  EXPECT_EQ(r.scalar_int("step"), 7);
  EXPECT_EQ(r.array<double>("a").size(), 1000u);
  EXPECT_FALSE(std::filesystem::exists(dir / ".checkpoint.h5.tmp"));
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, NoHdf5HandlesLeakAndMemoryStaysFlat) {
  const auto dir = iotest::fresh_dir("ckpt_leak");
  auto s = iotest::make_state(20);
  auto rss_kb = [] {
    std::ifstream in("/proc/self/statm");
    long pages = 0, resident = 0;
    in >> pages >> resident;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
  };
  auto cycle = [&](int k) {
    CheckpointWriter w(dir / "checkpoint.h5");
    save_particles(w, "particles", s.lattice.particles);
    save_bonds(w, "bonds", s.lattice.bonds);
    save_grid(w, "grid", s.grid);
    w.scalar("step", std::int64_t{k});
    w.commit();
    const CheckpointReader r(dir / "checkpoint.h5");
    (void)load_particles(r, "particles");
    (void)load_bonds(r, "bonds", s.lattice.particles.size());
    (void)load_grid(r, "grid");
  };
  for (int k = 0; k < 10; ++k) cycle(k);  // warm up allocator and HDF5's free lists
  const long before = rss_kb();
  for (int k = 0; k < 100; ++k) cycle(k);
  const long grown = rss_kb() - before;
  EXPECT_EQ(open_hdf5_objects(), 0);
#if defined(__SANITIZE_ADDRESS__)
  (void)grown;  // AddressSanitizer quarantines freed memory; LeakSanitizer checks leaks there
#else
  EXPECT_LT(grown, 2048) << "resident memory grew by " << grown << " KiB over 100 checkpoints";
#endif
  std::filesystem::remove_all(dir);
}
