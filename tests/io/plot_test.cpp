#include "io/plot.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace softdrone {
namespace {
TEST(Plot, WritesAPngFile) {
  const auto dir = std::filesystem::temp_directory_path() / "softdrone_plot_test";
  std::filesystem::create_directories(dir);
  PlotSpec spec;
  spec.title = "test";
  spec.series.push_back({"line", {0, 1, 2}, {0, 1, 4}});
  write_plot_png(dir / "p.png", spec);
  std::ifstream in(dir / "p.png", std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::filesystem::remove_all(dir);
}
}  // namespace
}  // namespace softdrone
