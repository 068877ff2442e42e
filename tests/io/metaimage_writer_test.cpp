#include "io/metaimage_writer.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <vector>

#include "io/input_error.h"
#include "io/metaimage_reader.h"
#include "io/phantom.h"
#include "tests/test_support.h"

using namespace ctvdb;

namespace {

// A float32 scan held in memory.
class FloatSource : public io::SliceSource {
 public:
  FloatSource() {
    info_.dims = {5, 4, 3};
    info_.type = io::VoxelType::Float32;
    info_.spacing = {0.25, 0.5, 2.0};
    info_.origin = {1.0, -2.0, 3.5};
    for (int i = 0; i < 60; ++i) values_.push_back(static_cast<float>(i) * 0.5f - 3.0f);
  }
  const io::ScanInfo& info() const override { return info_; }
  const std::string& path() const override { return path_; }
  void readSlices(std::int64_t z0, std::int64_t count, void* dst) override {
    std::memcpy(dst, values_.data() + z0 * 20, static_cast<std::size_t>(count * 20) * sizeof(float));
  }
  const std::vector<float>& values() const { return values_; }

 private:
  io::ScanInfo info_;
  std::string path_ = "memory";
  std::vector<float> values_;
};

struct CancelAtOnce : io::Interrupter {
  bool wasInterrupted(int) override { return true; }
};

std::size_t entriesIn(const std::string& dir) {
  return static_cast<std::size_t>(
      std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
}

io::PhantomOptions smallPhantom() {
  io::PhantomOptions o;
  o.dims = {40, 30, 20};
  o.spacing = 0.5;
  return o;
}

// Another scan of exactly the same byte size: the reader's size check cannot tell a new .raw
// under the old header from the right pair.
io::PhantomOptions sameSizeOtherScan() {
  io::PhantomOptions o = smallPhantom();
  o.seed = 7;
  o.spacing = 0.25;
  return o;
}

struct Scan {
  io::ScanInfo info;
  std::vector<unsigned char> voxels;
  bool operator==(const Scan& o) const {
    return info.dims == o.info.dims && info.type == o.info.type && info.spacing == o.info.spacing &&
           info.origin == o.info.origin && voxels == o.voxels;
  }
};

Scan scanOf(io::SliceSource& source) {
  Scan s{source.info(), std::vector<unsigned char>(static_cast<std::size_t>(source.info().totalBytes()))};
  source.readSlices(0, s.info.dims[2], s.voxels.data());
  return s;
}

Scan phantomScan(const io::PhantomOptions& o) {
  io::PhantomSource source(o);
  return scanOf(source);
}

Scan readScan(const std::string& mhd) { return scanOf(*io::openMetaImage(mhd)); }

std::vector<std::string> namesIn(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Installs a step hook for one scope.
struct StepHook {
  StepHook(void (*hook)(const char*, void*), void* user) { io::setMetaImageStepHookForTesting(hook, user); }
  ~StepHook() { io::setMetaImageStepHookForTesting(nullptr); }
};

}  // namespace

TEST(MetaImageWriter, RawHoldsTheSourceBytes) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("scan.mhd"), source);

  std::vector<std::uint16_t> expected(static_cast<std::size_t>(source.info().voxelCount()));
  io::PhantomSource fresh(smallPhantom());
  fresh.readSlices(0, 20, expected.data());
  const auto raw = test::readBytes(tmp.file("scan.raw"));
  ASSERT_EQ(raw.size(), expected.size() * 2);
  EXPECT_EQ(std::memcmp(raw.data(), expected.data(), raw.size()), 0);
  EXPECT_EQ(entriesIn(tmp.path()), 2u);  // no temporary files left
}

TEST(MetaImageWriter, HeaderDescribesTheScan) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("part.mhd"), source);
  const std::string header = test::readText(tmp.file("part.mhd"));
  for (const char* line : {"ObjectType = Image\n", "NDims = 3\n", "DimSize = 40 30 20\n", "ElementSpacing = 0.5 0.5 0.5\n",
                           "Offset = 0 0 0\n", "ElementType = MET_USHORT\n", "BinaryData = True\n",
                           "BinaryDataByteOrderMSB = False\n", "CompressedData = False\n"})
    EXPECT_NE(header.find(line), std::string::npos) << line;
  const std::string last = "ElementDataFile = part.raw\n";
  ASSERT_GE(header.size(), last.size());
  EXPECT_EQ(header.substr(header.size() - last.size()), last);  // must be the last field
}

TEST(MetaImageWriter, WritesFloatScans) {
  test::TempDir tmp;
  FloatSource source;
  io::writeMetaImage(tmp.file("f.mhd"), source);
  const std::string header = test::readText(tmp.file("f.mhd"));
  EXPECT_NE(header.find("ElementType = MET_FLOAT\n"), std::string::npos);
  EXPECT_NE(header.find("ElementSpacing = 0.25 0.5 2\n"), std::string::npos);
  EXPECT_NE(header.find("Offset = 1 -2 3.5\n"), std::string::npos);
  const auto raw = test::readBytes(tmp.file("f.raw"));
  ASSERT_EQ(raw.size(), 60 * sizeof(float));
  EXPECT_EQ(std::memcmp(raw.data(), source.values().data(), raw.size()), 0);
}

TEST(MetaImageWriter, NamesTypesAndStems) {
  EXPECT_STREQ(io::metaImageElementType(io::VoxelType::UInt8), "MET_UCHAR");
  EXPECT_STREQ(io::metaImageElementType(io::VoxelType::Int16), "MET_SHORT");
  EXPECT_EQ(io::metaImageStem("/a/b/scan.mhd"), "/a/b/scan");
  EXPECT_EQ(io::metaImageStem("/a/b/scan.MHD"), "/a/b/scan");
  EXPECT_EQ(io::metaImageStem("/a/b/scan"), "/a/b/scan");
}

TEST(MetaImageWriter, MissingFolderThrowsAndLeavesNothing) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  EXPECT_THROW(io::writeMetaImage(tmp.file("missing/scan.mhd"), source), io::OutputError);
  EXPECT_EQ(entriesIn(tmp.path()), 0u);
}

TEST(MetaImageWriter, CancelLeavesNothing) {
  test::TempDir tmp;
  io::PhantomSource source(smallPhantom());
  CancelAtOnce cancel;
  EXPECT_THROW(io::writeMetaImage(tmp.file("scan.mhd"), source, &cancel), io::Cancelled);
  EXPECT_EQ(entriesIn(tmp.path()), 0u);
}

TEST(MetaImageWriter, ReplacesAnEarlierScan) {
  test::TempDir tmp;
  test::writeText(tmp.file("scan.mhd"), "old");
  test::writeText(tmp.file("scan.raw"), "old");
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("scan.mhd"), source);
  EXPECT_EQ(test::readBytes(tmp.file("scan.raw")).size(), 40u * 30u * 20u * 2u);
  EXPECT_EQ(entriesIn(tmp.path()), 2u);
}

// A crash at any step of a replacement: a copy of the folder taken after each step (what a
// crash there leaves on disk) reads as the old scan or as the new one, whole, never a mix. The
// two scans have the same size, so a new .raw under the old header would read without an error
// (with the old order, .raw renamed before .mhd, the copy after "raw" is such a mix).
TEST(MetaImageWriter, ACrashAtAnyStepLeavesTheOldScanOrTheNewOne) {
  test::TempDir tmp, copies;
  const std::string mhd = tmp.file("scan.mhd");
  {
    io::PhantomSource old(smallPhantom());
    io::writeMetaImage(mhd, old);
  }
  const Scan oldScan = phantomScan(smallPhantom()), newScan = phantomScan(sameSizeOtherScan());
  ASSERT_EQ(oldScan.voxels.size(), newScan.voxels.size());
  ASSERT_FALSE(oldScan == newScan);
  ASSERT_TRUE(readScan(mhd) == oldScan);

  struct Recorder {
    std::string from, to;
    std::vector<std::string> steps;
  } rec{tmp.path(), copies.path(), {}};
  auto hook = [](const char* step, void* user) {
    auto& r = *static_cast<Recorder*>(user);
    const std::string dst = r.to + "/" + std::to_string(r.steps.size());
    std::filesystem::create_directory(dst);
    for (const auto& e : std::filesystem::directory_iterator(r.from))
      std::filesystem::copy_file(e.path(), dst + "/" + e.path().filename().string());
    r.steps.push_back(step);
  };
  {
    StepHook installed(hook, &rec);
    io::PhantomSource fresh(sameSizeOtherScan());
    io::writeMetaImage(mhd, fresh);
  }
  EXPECT_EQ(rec.steps, (std::vector<std::string>{"backup", "redirect", "raw", "header", "cleanup"}));
  for (std::size_t i = 0; i < rec.steps.size(); ++i) {
    const Scan crashed = readScan(copies.path() + "/" + std::to_string(i) + "/scan.mhd");
    // Before the header is renamed the folder holds the old scan; from then on the new one.
    const bool committed = i >= 3;
    EXPECT_TRUE(crashed == (committed ? newScan : oldScan)) << "a crash after step " << rec.steps[i];
  }
  EXPECT_TRUE(readScan(mhd) == newScan);
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"scan.mhd", "scan.raw"}));
}

// A failure between the steps (the hook throws there): the old pair is back byte for byte and
// no temporary file or backup is left.
TEST(MetaImageWriter, AFailureBetweenTheRenamesRestoresTheOldPair) {
  for (const char* failAt : {"backup", "redirect", "raw"}) {
    test::TempDir tmp;
    const std::string mhd = tmp.file("scan.mhd");
    {
      io::PhantomSource old(smallPhantom());
      io::writeMetaImage(mhd, old);
    }
    const auto oldHeader = test::readBytes(mhd), oldRaw = test::readBytes(tmp.file("scan.raw"));
    auto hook = [](const char* step, void* user) {
      if (std::strcmp(step, static_cast<const char*>(user)) == 0) throw io::OutputError("scan.mhd", "simulated failure");
    };
    {
      StepHook installed(hook, const_cast<char*>(failAt));
      io::PhantomSource fresh(sameSizeOtherScan());
      EXPECT_THROW(io::writeMetaImage(mhd, fresh), io::OutputError) << failAt;
    }
    EXPECT_TRUE(test::readBytes(mhd) == oldHeader) << failAt;
    EXPECT_TRUE(test::readBytes(tmp.file("scan.raw")) == oldRaw) << failAt;
    EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"scan.mhd", "scan.raw"})) << failAt;
  }
}

// What a process killed between steps 2 and 4 leaves: the old header naming the backup (from a
// process that is gone) and the new voxels already under scan.raw. It reads as the old scan, and
// the next write removes the backup.
TEST(MetaImageWriter, TheNextWriteRemovesTheBackupOfAKilledWriter) {
  test::TempDir tmp;
  const std::string mhd = tmp.file("scan.mhd");
  {
    io::PhantomSource old(smallPhantom());
    io::writeMetaImage(mhd, old);
  }
  const std::string backup = ".scan.raw.prev-2147483646-0";  // no such process
  std::filesystem::rename(tmp.file("scan.raw"), tmp.file(backup));
  std::string header = test::readText(mhd);
  header.replace(header.find("ElementDataFile = scan.raw"), std::string::npos, "ElementDataFile = " + backup + "\n");
  test::writeText(mhd, header);
  {
    io::PhantomSource fresh(sameSizeOtherScan());
    std::vector<unsigned char> bytes(static_cast<std::size_t>(fresh.info().totalBytes()));
    fresh.readSlices(0, 20, bytes.data());
    test::writeBytes(tmp.file("scan.raw"), bytes.data(), bytes.size());
  }
  EXPECT_TRUE(readScan(mhd) == phantomScan(smallPhantom()));

  io::PhantomSource again(sameSizeOtherScan());
  io::writeMetaImage(mhd, again);
  EXPECT_TRUE(readScan(mhd) == phantomScan(sameSizeOtherScan()));
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"scan.mhd", "scan.raw"}));
}

// An old header that reads another data file needs no backup, and that file is left alone.
TEST(MetaImageWriter, AnOldHeaderNamingAnotherFileIsReplacedAlone) {
  test::TempDir tmp;
  test::writeText(tmp.file("scan.mhd"), "ObjectType = Image\nNDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\n"
                                        "ElementDataFile = other.raw\n");
  test::writeText(tmp.file("other.raw"), "x");
  ASSERT_EQ(readScan(tmp.file("scan.mhd")).voxels, std::vector<unsigned char>{'x'});
  io::PhantomSource source(smallPhantom());
  io::writeMetaImage(tmp.file("scan.mhd"), source);
  EXPECT_TRUE(readScan(tmp.file("scan.mhd")) == phantomScan(smallPhantom()));
  EXPECT_EQ(test::readText(tmp.file("other.raw")), "x");
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"other.raw", "scan.mhd", "scan.raw"}));
}

// A full disk (RLIMIT_FSIZE in a child, SIGXFSZ ignored: writes fail with EFBIG) while the new
// voxels are written: OutputError naming the .raw, the old pair byte for byte, no temporaries.
TEST(MetaImageWriter, AFullDiskKeepsTheOldPair) {
  test::TempDir tmp;
  const std::string mhd = tmp.file("scan.mhd");
  {
    io::PhantomSource old(smallPhantom());
    io::writeMetaImage(mhd, old);
  }
  const auto oldHeader = test::readBytes(mhd), oldRaw = test::readBytes(tmp.file("scan.raw"));
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{oldRaw.size() / 2, oldRaw.size() / 2};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      io::PhantomOptions o = sameSizeOtherScan();
      o.threads = 1;  // no threads in a forked child
      io::PhantomSource fresh(o);
      io::writeMetaImage(mhd, fresh);
    } catch (const io::OutputError& e) {
      const std::string what = e.what();
      const bool named = what.find("scan.raw") != std::string::npos && what.find("File too large") != std::string::npos;
      ::_exit(named ? 3 : 4);
    } catch (...) {
      ::_exit(5);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "0: written anyway, 4: another message, 5: another exception";
  EXPECT_TRUE(test::readBytes(mhd) == oldHeader);
  EXPECT_TRUE(test::readBytes(tmp.file("scan.raw")) == oldRaw);
  EXPECT_EQ(namesIn(tmp.path()), (std::vector<std::string>{"scan.mhd", "scan.raw"}));
}
