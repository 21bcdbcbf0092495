// Line plots of the report (success and time per action vs denoising iterations), drawn by the project
// itself: as SVG text and as PNG through OpenCV, from one layout so both show the same thing.
//
// The x axis is logarithmic when every x is positive and the largest is at least 8 times the
// smallest (iteration counts such as 1, 2, 5, 10, 50), else linear; its ticks are the data's x values.
// Error bars show `err` (the half-width, e.g. the std over repeats) where given.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tudp::eval {

struct Series {
  std::string name;          // the legend entry
  std::vector<double> x, y;  // same length, x ascending
  std::vector<double> err;   // empty or one half-width per point
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::optional<double> y_lo, y_hi;  // fixed y range (e.g. 0..100 %); else from 0 to the data's top
  std::optional<bool> log_x;         // force the x axis linear or logarithmic; else the rule above
};

// a complete SVG document (800 x 480 user units)
std::string plot_svg(const LinePlot& plot);
// the same plot as a 1200 x 720 PNG; InputError when `file` cannot be written
void write_plot_png(const LinePlot& plot, const std::filesystem::path& file);

}  // namespace tudp::eval
