#include "softdrone/io/plot.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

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

// The commands of one plot of SPEC (after the terminal and output are set), each series as an
// inline data block.
void emit_plot(std::ostream& gp, const PlotSpec& spec) {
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
  char row[64];
  for (const auto& s : spec.series) {
    if (s.x.size() != s.y.size()) throw ComputationError("plot: x and y differ in length");
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      std::snprintf(row, sizeof row, "%.9g %.9g\n", s.x[k], s.y[k]);
      gp << row;
    }
    gp << "e\n";
  }
}

void check_written(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  if (!std::filesystem::exists(temporary) || std::filesystem::file_size(temporary) == 0)
    throw ComputationError("gnuplot did not write " + target.string());
}

// Runs gnuplot on the script WRITE produces, writing TEMPORARY (the picture's atomic-write
// temporary); TARGET names the picture in errors. The script goes to a file beside TEMPORARY that
// gnuplot loads: gnuplot reads a pipe without buffering, a read per character (an animation's
// frames took seconds that way, a tenth of a second from a file).
void run_gnuplot(const std::filesystem::path& temporary, const std::filesystem::path& target,
                 const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path script = temporary.string() + ".gp";
  struct Remove {
    std::filesystem::path path;
    ~Remove() {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  } remove_script{script};
  {
    std::ofstream out(script);
    write(out);
    out << "set output\n";
    if (!out) throw ComputationError("cannot write the gnuplot script of " + target.string());
  }
  {
    Gnuplot gp("gnuplot 2>/dev/null");
    gp << "load " << quoted(script.string()) << "\n";
  }  // closing the pipe waits for gnuplot to finish
  check_written(temporary, target);
}

}  // namespace

void write_plot_png(const std::filesystem::path& png, const PlotSpec& spec) {
  write_atomically(png, [&](const std::filesystem::path& temporary) {
    run_gnuplot(temporary, png, [&](std::ostream& gp) {
      gp << "set terminal pngcairo size " << spec.width_px << "," << spec.height_px
         << " enhanced font 'Sans,11'\n";
      gp << "set output " << quoted(temporary.string()) << "\n";
      emit_plot(gp, spec);
    });
  });
}

void write_animation_gif(const std::filesystem::path& gif, const std::vector<PlotSpec>& frames,
                         double frame_seconds) {
  if (frames.empty()) throw ComputationError("animation: no frames for " + gif.string());
  const int delay = std::max(1, static_cast<int>(std::lround(frame_seconds * 100.0)));
  write_atomically(gif, [&](const std::filesystem::path& temporary) {
    run_gnuplot(temporary, gif, [&](std::ostream& gp) {
      gp << "set terminal gif animate delay " << delay << " loop 0 size " << frames.front().width_px
         << "," << frames.front().height_px << " font 'Sans,10'\n";
      gp << "set output " << quoted(temporary.string()) << "\n";
      for (const PlotSpec& frame : frames) emit_plot(gp, frame);
    });
  });
}

}  // namespace softdrone
