#include "softdrone/io/plot.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/temp_dir.hpp"

namespace softdrone {
namespace {
TEST(Plot, WritesAPngFile) {
  const test::TempDir dir("softdrone_plot");
  PlotSpec spec;
  spec.title = "test";
  spec.series.push_back({"line", {0, 1, 2}, {0, 1, 4}});
  write_plot_png(dir / "p.png", spec);
  std::ifstream in(dir / "p.png", std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}
}  // namespace
}  // namespace softdrone
