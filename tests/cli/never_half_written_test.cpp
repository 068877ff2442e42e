// Outputs are never half-written (issue 8): `ctvdb pores`, `convert` and `histogram` under a
// full disk (RLIMIT_FSIZE with SIGXFSZ ignored, so writes fail with EFBIG; and a real small tmpfs
// where one can be mounted), and `ctvdb pores` killed with SIGKILL while it writes. Each time the
// command fails with a clear message and exit code 3, the outputs of an earlier run stay whole
// (byte-identical: the outputs are deterministic), no temporary file is left by a failed write,
// and temporaries a killed process left behind are removed by the next run. A corrupt or
// mismatched analysis cache is ignored and rebuilt.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

namespace {

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
    ::closedir(d);
  }
  return out;
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& n : entries(dir))
    if (n.find(".tmp-") != std::string::npos) out.push_back(n);
  return out;
}

std::int64_t sizeOf(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::int64_t>(st.st_size) : -1;
}

// Runs `ctvdb ARGS` in a child whose files may not grow past maxBytes (RLIMIT_FSIZE) and which
// ignores SIGXFSZ, so a write past the limit fails with EFBIG as on a full disk. stderr comes back
// through a pipe (the limit applies to every file the child writes, a captured stderr too).
RunResult runWithFileLimit(const std::string& args, rlim_t maxBytes) {
  const std::string cmd = "exec env CTVDB_QUIET=1 " + std::string(CTVDB_EXE) + " " + args + " >/dev/null";
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], 2);
    ::close(fds[1]);
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{maxBytes, maxBytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  RunResult r;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) r.err.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

struct Snapshot {
  std::vector<std::string> files;
  std::vector<std::vector<unsigned char>> bytes;
  void take(const std::vector<std::string>& paths) {
    files = paths;
    bytes.clear();
    for (const auto& p : paths) bytes.push_back(readBytes(p));
  }
  void expectIntact(const std::string& what) const {
    for (std::size_t i = 0; i < files.size(); ++i) {
      ASSERT_TRUE(fileExists(files[i])) << what << ": " << files[i] << " is gone";
      EXPECT_TRUE(readBytes(files[i]) == bytes[i]) << what << ": " << files[i] << " changed";
    }
  }
};

std::string makePhantom(const TempDir& dir, int n = 64) {
  const std::string mhd = dir.file("casting.mhd");
  const RunResult r = runCtvdb("phantom " + mhd + " --dims " + std::to_string(n) + " " + std::to_string(n) + " " +
                               std::to_string(n) + " --seed 4");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return mhd;
}

TEST(NeverHalfWritten, PoresOnAFullDiskKeepsEarlierOutputs) {
  TempDir scanDir, outDir;
  const std::string scan = makePhantom(scanDir);
  const std::string vdb = outDir.file("p.vdb"), csv = outDir.file("p.csv"), json = outDir.file("p.json");
  const std::string args = "pores " + scan + " --no-cache --vdb " + vdb + " --csv " + csv + " --json " + json;
  ASSERT_EQ(runCtvdb(args).exitCode, 0);
  Snapshot before;
  before.take({vdb, csv, json});
  const std::int64_t vdbBytes = sizeOf(vdb);
  ASSERT_GT(vdbBytes, 4096);
  // Room for the CSV and JSON but not the .vdb (written last), then room for nothing (the CSV,
  // written first, fails).
  for (rlim_t limit : {static_cast<rlim_t>(vdbBytes / 2), rlim_t(0)}) {
    const RunResult r = runWithFileLimit(args, limit);
    EXPECT_EQ(r.exitCode, 3) << "limit " << limit << ": " << r.err;
    EXPECT_NE(r.err.find("error: " + (limit > 0 ? vdb : csv) + ": write failed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    before.expectIntact("pores, limit " + std::to_string(limit));
    EXPECT_TRUE(temporaries(outDir.path()).empty()) << temporaries(outDir.path())[0];
  }
  // With no earlier output, a failed write leaves nothing at all.
  const std::string fresh = outDir.file("fresh.vdb");
  const RunResult r = runWithFileLimit("pores " + scan + " --no-cache --vdb " + fresh, static_cast<rlim_t>(vdbBytes / 3));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_FALSE(fileExists(fresh));
  EXPECT_TRUE(temporaries(outDir.path()).empty());
}

TEST(NeverHalfWritten, ConvertAndHistogramOnAFullDisk) {
  TempDir scanDir, outDir;
  const std::string scan = makePhantom(scanDir, 48);
  const std::string vdb = outDir.file("c.vdb"), prefix = outDir.file("h");
  ASSERT_EQ(runCtvdb("convert " + scan + " --no-cache " + vdb).exitCode, 0);
  ASSERT_EQ(runCtvdb("histogram " + scan + " --no-cache --out " + prefix).exitCode, 0);
  Snapshot before;
  before.take({vdb, prefix + "_1d.csv", prefix + "_2d.csv", prefix + "_2d.png"});
  const RunResult c = runWithFileLimit("convert " + scan + " --no-cache " + vdb, static_cast<rlim_t>(sizeOf(vdb) / 2));
  EXPECT_EQ(c.exitCode, 3) << c.err;
  EXPECT_NE(c.err.find(vdb), std::string::npos) << c.err;
  // The 2D CSV is the largest histogram output: half its size lets the 1D CSV through.
  const RunResult h = runWithFileLimit("histogram " + scan + " --no-cache --out " + prefix,
                                       static_cast<rlim_t>(sizeOf(prefix + "_2d.csv") / 2));
  EXPECT_EQ(h.exitCode, 3) << h.err;
  EXPECT_NE(h.err.find(prefix + "_2d.csv"), std::string::npos) << h.err;
  EXPECT_NE(h.err.find("File too large"), std::string::npos) << h.err;
  before.expectIntact("convert and histogram");
  EXPECT_TRUE(temporaries(outDir.path()).empty());
}

// `ctvdb phantom` over an earlier scan of the same size (another seed and spacing), on a full
// disk: exit 3 naming the .raw, and the earlier .mhd + .raw + truth stay whole, byte for byte.
// The order of the pair's renames (io/metaimage_writer.h) is tested step by step in
// tests/io/metaimage_writer_test.cpp.
TEST(NeverHalfWritten, PhantomOnAFullDiskKeepsTheEarlierPair) {
  TempDir dir;
  const std::string mhd = makePhantom(dir, 32);
  const std::string raw = dir.file("casting.raw"), truth = dir.file("casting_truth.json");
  Snapshot before;
  before.take({mhd, raw, truth});
  const RunResult r = runWithFileLimit("phantom " + mhd + " --dims 32 32 32 --seed 5 --spacing 0.5",
                                       static_cast<rlim_t>(sizeOf(raw) / 2));
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("error: " + raw), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  before.expectIntact("phantom");
  EXPECT_TRUE(temporaries(dir.path()).empty());
  // With room, the same command replaces all three.
  ASSERT_EQ(runCtvdb("phantom " + mhd + " --dims 32 32 32 --seed 5 --spacing 0.5").exitCode, 0);
  EXPECT_NE(readText(mhd).find("ElementSpacing = 0.5 0.5 0.5"), std::string::npos);
  EXPECT_FALSE(readBytes(raw) == before.bytes[1]);
  EXPECT_EQ(entries(dir.path()).size(), 3u);
}

// A real small file system: a 256 KiB tmpfs (needs CAP_SYS_ADMIN; skipped without it).
TEST(NeverHalfWritten, PoresOnASmallTmpfs) {
  TempDir scanDir, mnt;
  if (::mount("tmpfs", mnt.path().c_str(), "tmpfs", 0, "size=256k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  struct Unmount {
    std::string p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt.path()};
  const std::string scan = makePhantom(scanDir);
  const std::string csv = mnt.file("p.csv"), vdb = mnt.file("p.vdb");
  ASSERT_EQ(runCtvdb("pores " + scan + " --no-cache --csv " + csv).exitCode, 0);
  Snapshot before;
  before.take({csv});
  // Fill the disk but for a few KB, so the .vdb (written first) cannot fit.
  {
    std::ofstream fill(mnt.file("filler"), std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), block.size())) {
    }
  }
  ::truncate(mnt.file("filler").c_str(), sizeOf(mnt.file("filler")) - 8192);
  const RunResult r = runCtvdb("pores " + scan + " --no-cache --vdb " + vdb + " --csv " + csv);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fileExists(vdb));
  before.expectIntact("tmpfs");
  EXPECT_TRUE(temporaries(mnt.path()).empty());
}

// SIGKILL while `ctvdb pores` writes its outputs: the earlier outputs stay whole; the next run
// succeeds, writes the same bytes, and removes the killed run's temporary files.
TEST(NeverHalfWritten, PoresKilledWhileWritingKeepsEarlierOutputs) {
  TempDir scanDir, outDir;
  const std::string scan = makePhantom(scanDir, 128);
  const std::string vdb = outDir.file("p.vdb"), csv = outDir.file("p.csv"), json = outDir.file("p.json");
  const std::string args = "pores " + scan + " --no-cache --vdb " + vdb + " --csv " + csv + " --json " + json;
  ASSERT_EQ(runCtvdb(args).exitCode, 0);
  Snapshot before;
  before.take({vdb, csv, json});
  int killedWhileWriting = 0;
  for (int attempt = 0; attempt < 10 && !killedWhileWriting; ++attempt) {  // the window is short: try again
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", ("exec env CTVDB_QUIET=1 " + std::string(CTVDB_EXE) + " " + args + " 2>/dev/null").c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Kill it as soon as a temporary output exists.
    const auto start = std::chrono::steady_clock::now();
    while (temporaries(outDir.path()).empty() && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
      int status;
      if (::waitpid(pid, &status, WNOHANG) == pid) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const bool writing = !temporaries(outDir.path()).empty();
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (writing && WIFSIGNALED(status)) ++killedWhileWriting;
    before.expectIntact("after SIGKILL");
  }
  ASSERT_GT(killedWhileWriting, 0) << "never caught the process writing";
  EXPECT_FALSE(temporaries(outDir.path()).empty()) << "a killed writer leaves its temporary file";
  const RunResult again = runCtvdb(args);
  ASSERT_EQ(again.exitCode, 0) << again.err;
  before.expectIntact("the next run");
  EXPECT_TRUE(temporaries(outDir.path()).empty()) << "the killed run's temporaries were not removed";
}

// The analysis cache beside the scan: a truncated one, one with a flipped byte and one made for
// another scan are each ignored (same output, not "from the cache") and rebuilt.
TEST(NeverHalfWritten, CorruptOrMismatchedCacheIsRebuilt) {
  TempDir dir;
  const std::string scan = makePhantom(dir, 40);
  const std::string cache = scan + ".ctvdb-cache";
  const std::string xdg = "XDG_CACHE_HOME=" + dir.file("xdg");
  const RunResult first = runCtvdb("histogram " + scan + " --out " + dir.file("a"), xdg);
  ASSERT_EQ(first.exitCode, 0) << first.err;
  ASSERT_TRUE(fileExists(cache));
  const auto good = readBytes(cache);
  const std::string want = readText(dir.file("a_2d.csv")) + readText(dir.file("a_1d.csv"));
  // Another scan's cache, renamed to this one's.
  TempDir other;
  const std::string otherScan = other.file("o.mhd");
  ASSERT_EQ(runCtvdb("phantom " + otherScan + " --dims 40 40 40 --seed 9").exitCode, 0);
  ASSERT_EQ(runCtvdb("histogram " + otherScan + " --out " + other.file("o"), xdg).exitCode, 0);
  const auto foreign = readBytes(otherScan + ".ctvdb-cache");

  std::vector<std::pair<std::string, std::vector<unsigned char>>> bad;
  bad.push_back({"truncated", std::vector<unsigned char>(good.begin(), good.begin() + good.size() / 2)});
  auto flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  bad.push_back({"flipped", flipped});
  bad.push_back({"empty", {}});
  bad.push_back({"another scan's", foreign});
  for (const auto& [what, bytes] : bad) {
    writeBytes(cache, bytes.data(), bytes.size());
    const RunResult r = runCtvdb("histogram " + scan + " --out " + dir.file("b"), xdg);
    ASSERT_EQ(r.exitCode, 0) << what << ": " << r.err;
    EXPECT_EQ(r.err.find("from the cache"), std::string::npos) << what << " cache was trusted";
    EXPECT_EQ(readText(dir.file("b_2d.csv")) + readText(dir.file("b_1d.csv")), want) << what;
    EXPECT_TRUE(readBytes(cache) == good) << what << " cache was not rebuilt";
  }
  const RunResult cached = runCtvdb("histogram " + scan + " --out " + dir.file("c"), xdg);
  EXPECT_NE(cached.err.find("from the cache"), std::string::npos) << cached.err;
}

}  // namespace
