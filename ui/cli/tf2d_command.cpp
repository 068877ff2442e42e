// ctvdb tf2d convert IN.tf1d OUT.tf2d [--range VMIN VMAX]: "Convert 1D TF" (thesis A.3), exact for
//   the GM and feature-size modes.
// ctvdb tf2d lut IN.tf2d|IN.tf1d --out LUT.png [--alpha] [--range VMIN VMAX]: the 256 x 256 LUT as
//   a PNG, density to the right, the last gradient bin on the top row; rgb premultiplied by alpha
//   (over black), or with --alpha the opacity as grey.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/png_writer.h"
#include "io/transfer_function_1d.h"
#include "io/transfer_function_2d.h"
#include "io/input_error.h"
#include "ui/cli/commands.h"

namespace ctvdb::cli {
namespace {

struct Tf2dArgs {
  std::string in, out, png;
  std::vector<double> range;  // empty or VMIN VMAX
  bool alpha = false;
};

// The value range for a 'space values' 1D TF; normalized ones ignore it.
void rangeOf(const Tf2dArgs& a, double* vmin, double* vmax) {
  *vmin = 0.0;
  *vmax = 1.0;
  if (a.range.size() == 2) {
    *vmin = a.range[0];
    *vmax = a.range[1];
    if (!(*vmax >= *vmin)) throw CLI::ValidationError("--range", "VMAX must not be below VMIN");
  }
}

std::uint8_t byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

}  // namespace

void addTf2dCommand(CLI::App& app) {
  auto a = std::make_shared<Tf2dArgs>();
  auto* cmd = app.add_subcommand("tf2d", "2D transfer functions (.tf2d): convert a 1D TF, look at the LUT");
  cmd->require_subcommand(1);

  auto* convert = cmd->add_subcommand("convert", "Convert a 1D TF (.tf1d) to a 2D one (.tf2d), exact for GM mode");
  convert->add_option("in", a->in, "The .tf1d file")->required()->check(CLI::ExistingFile);
  convert->add_option("out", a->out, "The .tf2d file to write")->required();
  convert->add_option("--range", a->range, "VMIN VMAX: the scan's value range (needed for 'space values' TFs)")
      ->expected(2)
      ->allow_extra_args(false);
  convert->callback([a] {
    const io::TransferFunction1D tf1 = io::readTransferFunction1D(a->in);
    if (tf1.space == io::TransferFunction1D::Space::Values && a->range.size() != 2)
      throw io::InputError(a->in, "a 'space values' TF needs --range VMIN VMAX");
    double vmin, vmax;
    rangeOf(*a, &vmin, &vmax);
    const io::TransferFunction2D tf2 = io::fromTransferFunction1D(tf1, vmin, vmax);
    io::writeTransferFunction2D(a->out, tf2);
    std::fprintf(stderr, "wrote %s (%zu widgets from %zu control points)\n", a->out.c_str(), tf2.widgets.size(),
                 tf1.points.size());
  });

  auto* lut = cmd->add_subcommand("lut", "Write a 2D TF's 256 x 256 lookup table as a PNG");
  lut->add_option("in", a->in, "The .tf2d (or .tf1d) file")->required()->check(CLI::ExistingFile);
  lut->add_option("--out", a->png, "The .png file to write")->required();
  lut->add_flag("--alpha", a->alpha, "Write the opacity as grey instead of the premultiplied colour");
  lut->add_option("--range", a->range, "VMIN VMAX: the scan's value range (for a 'space values' .tf1d)")
      ->expected(2)
      ->allow_extra_args(false);
  lut->callback([a] {
    double vmin, vmax;
    rangeOf(*a, &vmin, &vmax);
    const io::TransferFunction2D tf = io::loadTransferFunction2D(a->in, vmin, vmax);
    const auto table = tf.lookupTable();
    io::RgbImage image;
    image.resize(io::kTf2dSize, io::kTf2dSize);
    for (int g = 0; g < io::kTf2dSize; ++g)
      for (int d = 0; d < io::kTf2dSize; ++d) {
        const auto& e = table[static_cast<std::size_t>(g) * io::kTf2dSize + d];
        std::uint8_t* p = image.pixel(d, io::kTf2dSize - 1 - g);  // top row = the last gradient bin
        for (int k = 0; k < 3; ++k) p[k] = byte(a->alpha ? e[3] : e[k] * e[3]);
      }
    io::writePng(a->png, image);
    std::fprintf(stderr, "wrote %s (%zu widgets)\n", a->png.c_str(), tf.widgets.size());
  });
}

}  // namespace ctvdb::cli
