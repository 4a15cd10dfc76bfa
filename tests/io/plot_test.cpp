#include "softdrone/io/plot.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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
  // Only the picture is left (the gnuplot script beside its temporary is removed).
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(Plot, WritesAnAnimatedGifOfEveryFrame) {
  const test::TempDir dir("softdrone_gif");
  std::vector<PlotSpec> frames(3);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].title = "frame " + std::to_string(k);
    frames[k].width_px = 200;
    frames[k].height_px = 150;
    frames[k].commands = {"set xrange [0:3]", "set yrange [0:10]"};
    PlotSeries points{"points", {}, {}, "points"};
    for (int i = 0; i < 500; ++i) {
      points.x.push_back(3.0 * i / 500.0);
      points.y.push_back(static_cast<double>(k) + 0.001 * i);
    }
    frames[k].series.push_back(points);
  }
  write_animation_gif(dir / "a.gif", frames, 0.1);
  std::string bytes(std::filesystem::file_size(dir / "a.gif"), '\0');
  std::ifstream(dir / "a.gif", std::ios::binary)
      .read(bytes.data(), static_cast<long>(bytes.size()));
  ASSERT_GE(bytes.size(), 6u);
  EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
  // One image descriptor (0x2C after a graphic control extension 0x21 0xF9 ... 0x00) per frame.
  int images = 0;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
    if (bytes[i] == '\x21' && bytes[i + 1] == '\xF9' && bytes[i + 7] == '\x00' &&
        bytes[i + 8] == '\x2C')
      ++images;
  EXPECT_EQ(images, 3);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}
}  // namespace
}  // namespace softdrone
