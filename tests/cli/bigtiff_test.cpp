// A BigTIFF over 4 GB written by tifffile (issue 17): ctvdb reads it page by page, downsampled by
// 4 while it streams, to the block means of the pattern it holds, and the whole run's peak memory
// stays far below the file (the tree is 68 MB; the file 4.4 GB). The file is generated here
// (about 4.4 GB of disk in the temp folder, removed at the end); too little free disk is a failure.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <cstdlib>
#include <filesystem>

#include "tests/cli/cli_support.h"
#include "tests/test_support.h"

using namespace ctvdb::test;

TEST(BigTiff, OverFourGigabytesDownsampledWhileStreaming) {
  TempDir tmp;
  struct statvfs fs {};
  ASSERT_EQ(::statvfs(tmp.path().c_str(), &fs), 0);
  const double freeGb = static_cast<double>(fs.f_bavail) * fs.f_frsize / 1e9;
  ASSERT_GT(freeGb, 6.0) << "the 4.4 GB BigTIFF needs more free disk in " << tmp.path();
  // value(x, y, z) = x + y + z: 2048 x 2048 x 520 uint16, 4.36 GB, one page a slice.
  writeText(tmp.file("make.py"),
            "import numpy as np, tifffile, sys\n"
            "y, x = np.indices((2048, 2048))\nbase = (x + y).astype(np.uint16)\n"
            "pages = (base + np.uint16(z) for z in range(520))\n"
            "tifffile.imwrite(sys.argv[1], data=pages, shape=(520, 2048, 2048), dtype=np.uint16, bigtiff=True)\n");
  const std::string big = tmp.file("big.tif");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + tmp.file("make.py") + " " + big).c_str()), 0);
  ASSERT_GT(std::filesystem::file_size(big), 4ull << 30) << "not over 4 GB";
  const RunResult r = runCtvdb("info --json --no-cache --downsample 4 " + big);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dims"], nlohmann::json({512, 512, 130}));
  // A block's mean is x0 + y0 + z0 + 4.5, rounded half up.
  EXPECT_EQ(j["min"], 5.0);
  EXPECT_EQ(j["max"], 2044 + 2044 + 516 + 5.0);
  rusage usage {};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
  const double peakMb = usage.ru_maxrss / 1024.0;  // the largest child so far: python or ctvdb
  EXPECT_LT(peakMb, 1024.0) << "peak resident memory " << peakMb << " MB reading a 4.4 GB file downsampled to 68 MB";
}
