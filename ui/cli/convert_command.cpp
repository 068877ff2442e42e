// ctvdb convert SCAN OUT.vdb [--float]
#include <cstdio>
#include <memory>

#include "sparse/vdb_file.h"
#include "ui/cli/commands.h"
#include "ui/cli/scan_options.h"

namespace ctvdb::cli {

void addConvertCommand(CLI::App& app) {
  auto args = std::make_shared<ScanArgs>();
  auto out = std::make_shared<std::string>();
  auto asFloat = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("convert", "Write a scan as a .vdb file");
  addScanOptions(*cmd, *args);
  cmd->add_option("out", *out, "The .vdb file to write")->required();
  cmd->add_flag("--float", *asFloat, "A standard FloatGrid named \"density\" that any OpenVDB reader opens");
  cmd->callback([args, out, asFloat] {
    const sparse::Volume v = loadVolume(*args);
    io::ProgressBar progress(progressEnabled());
    sparse::writeVolumeVdb(v, *out, *asFloat, &progress);
    std::fprintf(stderr, "wrote %s (%s grid \"density\")\n", out->c_str(),
                 *asFloat ? "FloatGrid" : sparse::toString(v.info().storage));
  });
}

}  // namespace ctvdb::cli
