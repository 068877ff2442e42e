// ctvdb: an industrial CT workbench on OpenVDB trees. The command line.
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>

#include "io/input_error.h"
#include "io/progress.h"
#include "ui/cli/commands.h"

// jemalloc (the allocator ctvdb links, CMakeLists.txt) reads this when it starts: transparent huge
// pages for the memory it maps (it madvises them), because the first touch of a scan's fresh
// leaves is otherwise a page fault every 4 KB. MALLOC_CONF in the environment overrides it.
// Unused where another allocator is linked.
extern "C" {
const char* malloc_conf = "thp:always,metadata_thp:auto";
}

namespace {

// The signal that cancelled the work, 0 if none.
volatile std::sig_atomic_t gInterruptedBy = 0;

// The first Ctrl-C (or SIGTERM) asks the work to stop at its next check (io::requestCancel): the
// command ends with "cancelled", exit code 128 + the signal (130 for Ctrl-C, 143 for SIGTERM) and
// no output half-written. The handler is then the default again, so a second one ends the
// process at once.
void onInterrupt(int sig) {
  gInterruptedBy = sig;
  ctvdb::io::requestCancel();
  static const char kMessage[] = "\ninterrupted: stopping at the next check (Ctrl-C again to quit at once)\n";
  [[maybe_unused]] const auto written = ::write(2, kMessage, sizeof(kMessage) - 1);
}

void cancelOnInterrupt() {
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = onInterrupt;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ctvdb " CTVDB_VERSION ": industrial CT scans in OpenVDB trees: pores, histograms, rendering"};
  app.set_version_flag("--version", std::string("ctvdb ") + CTVDB_VERSION);
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (TBB's limit); default: all cores")->check(CLI::PositiveNumber);
  std::unique_ptr<tbb::global_control> limit;
  app.parse_complete_callback([&] {
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    if (!app.got_subcommand("view")) cancelOnInterrupt();  // the viewer quits on Ctrl-C as before
  });
  ctvdb::cli::addInfoCommand(app);
  ctvdb::cli::addConvertCommand(app);
  ctvdb::cli::addHistogramCommand(app);
  ctvdb::cli::addPhantomCommand(app);
  ctvdb::cli::addLhCommand(app);
  ctvdb::cli::addPoresCommand(app);
  ctvdb::cli::addRenderCommand(app);
  ctvdb::cli::addTf2dCommand(app);
  ctvdb::cli::addViewCommand(app);
  ctvdb::cli::addBenchCommands(app);
  ctvdb::cli::addReportCommand(app);
  ctvdb::cli::addBatchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // A bad option is bad input like a bad file: `error: --OPTION: PROBLEM`, exit code 2.
    std::fprintf(stderr, "error: %s\nRun with --help for more information.\n", e.what());
    return 2;
  } catch (const ctvdb::io::InputError& e) {
    std::fprintf(stderr, "\nerror: %s\n", e.what());
    return 2;
  } catch (const ctvdb::io::OutputError& e) {
    std::fprintf(stderr, "\nerror: %s\n", e.what());
    return 3;
  } catch (const ctvdb::io::Cancelled&) {
    std::fprintf(stderr, "\ncancelled\n");
    return 128 + (gInterruptedBy ? static_cast<int>(gInterruptedBy) : SIGINT);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nerror: %s\n", e.what());
    return 1;
  }
  return 0;
}
