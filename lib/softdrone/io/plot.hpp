#pragma once
// Line and point plots written as PNG by gnuplot (through gnuplot-iostream), for the figures
// people would rather look at than read.
#include <filesystem>
#include <string>
#include <vector>

namespace softdrone {

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // a gnuplot style: "lines", "points", "linespoints", ...
  std::string extra;            // appended to the plot clause, e.g. "lw 2 lc rgb '#1b9e77'"
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool equal_axes = false;  // same scale on x and y (for paths and outlines)
  bool log_y = false;
  int width_px = 1000;
  int height_px = 700;
  std::vector<std::string> commands;  // further gnuplot "set ..." lines
};

// Renders SPEC to PNG (pngcairo). Written to a temporary name and renamed when complete.
// Throws ComputationError if gnuplot fails.
void write_plot_png(const std::filesystem::path& png, const PlotSpec& spec);

// FRAMES as an animated GIF (gnuplot's gif terminal, looping, FRAME_SECONDS per frame; the
// first frame's size). Give every frame the same ranges ("set xrange ...") for a steady view.
void write_animation_gif(const std::filesystem::path& gif, const std::vector<PlotSpec>& frames,
                         double frame_seconds);

}  // namespace softdrone
