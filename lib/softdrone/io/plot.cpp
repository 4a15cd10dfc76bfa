#include "softdrone/io/plot.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>

#include <gnuplot-iostream.h>

#include "softdrone/io/atomic_file.hpp"
#include "softdrone/io/input_error.hpp"

namespace softdrone {
namespace {
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

namespace {

// The commands of one plot of SPEC (after the terminal and output are set).
void emit_plot(Gnuplot& gp, const PlotSpec& spec) {
  gp << "set title " << quoted(spec.title) << " noenhanced\n";
  gp << "set xlabel " << quoted(spec.x_label) << " noenhanced\n";
  gp << "set ylabel " << quoted(spec.y_label) << " noenhanced\n";
  gp << "set grid\nset key outside right noenhanced\n";
  if (spec.equal_axes) gp << "set size ratio -1\n";
  if (spec.log_y) gp << "set logscale y\n";
  for (const auto& c : spec.commands) gp << c << "\n";
  if (spec.series.empty()) {
    gp << "plot NaN notitle\n";
    return;
  }
  gp << "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    gp << (i ? ", " : "") << "'-' with " << s.style << " title " << quoted(s.title) << ' '
       << s.extra;
  }
  gp << "\n";
  for (const auto& s : spec.series) {
    if (s.x.size() != s.y.size()) throw ComputationError("plot: x and y differ in length");
    std::vector<std::pair<double, double>> points;
    points.reserve(s.x.size());
    for (std::size_t k = 0; k < s.x.size(); ++k) points.emplace_back(s.x[k], s.y[k]);
    gp.send1d(points);
  }
}

void check_written(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  if (!std::filesystem::exists(temporary) || std::filesystem::file_size(temporary) == 0)
    throw ComputationError("gnuplot did not write " + target.string());
}

}  // namespace

void write_plot_png(const std::filesystem::path& png, const PlotSpec& spec) {
  write_atomically(png, [&](const std::filesystem::path& temporary) {
    {
      Gnuplot gp("gnuplot 2>/dev/null");
      gp << "set terminal pngcairo size " << spec.width_px << "," << spec.height_px
         << " enhanced font 'Sans,11'\n";
      gp << "set output " << quoted(temporary.string()) << "\n";
      emit_plot(gp, spec);
      gp << "set output\n";
    }  // closing the pipe waits for gnuplot to finish
    check_written(temporary, png);
  });
}

void write_animation_gif(const std::filesystem::path& gif, const std::vector<PlotSpec>& frames,
                         double frame_seconds) {
  if (frames.empty()) throw ComputationError("animation: no frames for " + gif.string());
  const int delay = std::max(1, static_cast<int>(std::lround(frame_seconds * 100.0)));
  write_atomically(gif, [&](const std::filesystem::path& temporary) {
    {
      Gnuplot gp("gnuplot 2>/dev/null");
      gp << "set terminal gif animate delay " << delay << " loop 0 size " << frames.front().width_px
         << "," << frames.front().height_px << " font 'Sans,10'\n";
      gp << "set output " << quoted(temporary.string()) << "\n";
      for (const PlotSpec& frame : frames) emit_plot(gp, frame);
      gp << "set output\n";
    }
    check_written(temporary, gif);
  });
}

}  // namespace softdrone
