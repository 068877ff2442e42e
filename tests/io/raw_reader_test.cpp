#include "io/raw_reader.h"

#include <gtest/gtest.h>

#include "io/input_error.h"
#include "tests/test_support.h"

using namespace ctvdb;

TEST(RawReader, ParsesDimsAndTypeFromName) {
  std::array<std::int64_t, 3> dims{};
  io::VoxelType type{};
  ASSERT_TRUE(io::parseRawFileName("/a/b/engine_256x256x128_uint8.raw", &dims, &type));
  EXPECT_EQ(dims[0], 256);
  EXPECT_EQ(dims[2], 128);
  EXPECT_EQ(type, io::VoxelType::UInt8);
}
