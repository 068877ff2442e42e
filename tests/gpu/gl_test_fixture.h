// A GoogleTest fixture with one headless EGL context per test suite; its tests skip (with the
// reason) where no GL 4.5 context can be made, and fail there when CTVDB_REQUIRE_GL is set
// (.ci/run sets it: tests/prerequisites.h).
#pragma once
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "gpu/egl_context.h"
#include "tests/prerequisites.h"

namespace ctvdb::gpu {

class GlContextTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      context_ = std::make_unique<EglContext>();
    } catch (const GlUnavailable& e) {
      skipReason_ = e.what();
    }
  }
  static void TearDownTestSuite() { context_.reset(); }
  void SetUp() override {
    if (!test::glPresent(context_ != nullptr, skipReason_)) GTEST_SKIP() << skipReason_;
    context_->makeCurrent();
  }
  static inline std::unique_ptr<EglContext> context_;
  static inline std::string skipReason_;
};

}  // namespace ctvdb::gpu
