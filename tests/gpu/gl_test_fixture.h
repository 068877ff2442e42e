// A GoogleTest fixture with one headless EGL context per test suite; its tests skip (with the
// reason) where no GL 4.5 context can be made, so the suite passes on machines without GL.
#pragma once
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "gpu/egl_context.h"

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
    if (!context_) GTEST_SKIP() << skipReason_;
    context_->makeCurrent();
  }
  static inline std::unique_ptr<EglContext> context_;
  static inline std::string skipReason_;
};

}  // namespace ctvdb::gpu
