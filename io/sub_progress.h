// One step of a longer job: maps the step's percent into [lo, hi] of the job's Interrupter and
// leaves start() and end() to the job, so a job made of chunks shows one bar.
#pragma once
#include "io/progress.h"

namespace ctvdb::io {

class SubProgress : public Interrupter {
 public:
  SubProgress(Interrupter* parent, int lo, int hi) : parent_(parent), lo_(lo), hi_(hi) {}
  void start(const char*) override {}
  void end() override {}
  bool wasInterrupted(int percent = -1) override {
    if (!parent_) return false;
    return parent_->wasInterrupted(percent < 0 ? -1 : lo_ + (hi_ - lo_) * percent / 100);
  }
  // nullptr when there is no parent, so callees skip their progress work.
  Interrupter* get() { return parent_ ? this : nullptr; }

 private:
  Interrupter* parent_;
  int lo_, hi_;
};

}  // namespace ctvdb::io
