#include "eval/field_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "eval/canvas.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "sim/files.h"

namespace tudp::eval {
namespace {

namespace fs = std::filesystem;

constexpr double kPanel = 300;           // a panel's plot area (square)
constexpr double kPitch = kPanel + 120;  // panel to panel, colour bar and its labels included
constexpr double kLeft = 64, kTop = 100, kBottom = 78;
constexpr Rgb kBlack{0, 0, 0}, kWhite{255, 255, 255}, kArrow{35, 35, 35}, kStar{25, 55, 200};

// v with `digits` decimals (fixed) or, with `significant`, that many significant digits
std::string fmt(double v, int digits, bool significant = false) {
  char b[48];
  std::snprintf(b, sizeof b, significant ? "%.*g" : "%.*f", digits, v);
  return b;
}

bool is_score(const policy::FieldPanel& p) {
  return p.value == "score s";
}

// the colour of a panel's value: |eps| from 0 (red) to the panel's largest (blue); the score from 1
// (red: a successful action near) to 0 (blue)
struct Scale {
  double top = 1;
  bool score = false;
  Rgb colour(double v) const { return red_yellow_blue(score ? 1.0 - v : v / top); }
};

Scale scale_of(const policy::FieldPanel& p) {
  Scale s;
  s.score = is_score(p);
  if (!s.score) {
    s.top = 0;
    for (double v : p.magnitude)
      if (std::isfinite(v)) s.top = std::max(s.top, v);
    if (s.top <= 0) s.top = 1;
  }
  return s;
}

void star(Canvas& c, double x, double y, double r) {
  std::vector<std::array<double, 2>> pts;
  for (int i = 0; i < 10; ++i) {
    const double a = -sim::kPi / 2 + i * sim::kPi / 5, rr = i % 2 == 0 ? r : 0.42 * r;
    pts.push_back({x + rr * std::cos(a), y + rr * std::sin(a)});
  }
  c.polygon(pts, kStar, kWhite, 1.2);
}

void panel(Canvas& c, const policy::VelocityField& f, const policy::FieldPanel& p, double left, bool first) {
  const int n = f.resolution;
  const double cell = kPanel / n;
  // the grid's points are the cells' centres: the area spans half a cell beyond the extent
  const double dx = (f.x_hi - f.x_lo) / (n - 1), dy = (f.y_hi - f.y_lo) / (n - 1);
  auto px = [&](double x) { return left + (x - (f.x_lo - dx / 2)) / (dx * n) * kPanel; };
  auto py = [&](double y) { return kTop + kPanel - (y - (f.y_lo - dy / 2)) / (dy * n) * kPanel; };
  const Scale s = scale_of(p);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < n; ++k)
      c.rect(left + k * cell, kTop + (n - 1 - r) * cell, cell, cell,
             s.colour(p.magnitude[static_cast<std::size_t>(r * n + k)]));
  // arrows on a coarser grid: where an iterate at that point moves (direction only)
  const int stride = std::max(1, (n + 10) / 11);
  for (int r = stride / 2; r < n; r += stride)
    for (int k = stride / 2; k < n; k += stride) {
      const std::size_t i = static_cast<std::size_t>(r * n + k);
      const double mx = p.move_x[i], my = -p.move_y[i];  // screen y points down
      const double len = std::hypot(mx, my);
      if (!(len > 1e-9)) continue;
      const double ux = mx / len, uy = my / len, half = 0.38 * stride * cell;
      const double cx = left + (k + 0.5) * cell, cy = kTop + (n - 0.5 - r) * cell;
      const double hx = cx + ux * half, hy = cy + uy * half;
      c.line(cx - ux * half, cy - uy * half, hx, hy, kArrow, 0.9);
      const double head = std::min(5.0, 0.5 * half);
      c.polygon({{hx, hy},
                 {hx - ux * head - uy * head * 0.55, hy - uy * head + ux * head * 0.55},
                 {hx - ux * head + uy * head * 0.55, hy - uy * head - ux * head * 0.55}},
                kArrow, kArrow);
    }
  c.frame(left, kTop, kPanel, kPanel, kBlack, 1);
  // the label and the checkpoint's action (when inside the plane's extent)
  auto inside = [&](double x, double y) {
    return x >= f.x_lo - dx / 2 && x <= f.x_hi + dx / 2 && y >= f.y_lo - dy / 2 && y <= f.y_hi + dy / 2;
  };
  star(c, px(f.label_x), py(f.label_y), 9);
  if (inside(f.predicted_x, f.predicted_y)) {
    const double x = px(f.predicted_x), y = py(f.predicted_y), a = 5;
    for (const auto& [w, col] : {std::pair{3.5, kWhite}, std::pair{1.6, kBlack}}) {
      c.line(x - a, y - a, x + a, y + a, col, w);
      c.line(x - a, y + a, x + a, y - a, col, w);
    }
  }
  c.text(left, kTop - 10, p.title, 14, Canvas::Anchor::kStart, true);
  // axes: three ticks each, in metres
  for (int i = 0; i < 3; ++i) {
    const double x = f.x_lo + (f.x_hi - f.x_lo) * i / 2, y = f.y_lo + (f.y_hi - f.y_lo) * i / 2;
    c.line(px(x), kTop + kPanel, px(x), kTop + kPanel + 5, kBlack, 1);
    c.text(px(x), kTop + kPanel + 19, fmt(x, 2), 12, Canvas::Anchor::kMiddle);
    if (first) {
      c.line(left - 5, py(y), left, py(y), kBlack, 1);
      c.text(left - 8, py(y) + 4, fmt(y, 2), 12, Canvas::Anchor::kEnd);
    }
  }
  c.text(left + kPanel / 2, kTop + kPanel + 36, "world x (m)", 12, Canvas::Anchor::kMiddle);
  if (first) c.text(left - 8, kTop - 10, "y (m)", 12, Canvas::Anchor::kEnd);
  // the colour bar: the value grows upwards
  const double bx = left + kPanel + 14, bw = 14;
  constexpr int kSteps = 60;
  const double lo = 0, hi = s.score ? 1.0 : s.top;
  for (int i = 0; i < kSteps; ++i) {
    const double v = lo + (hi - lo) * (i + 0.5) / kSteps;
    c.rect(bx, kTop + kPanel - (i + 1) * kPanel / kSteps, bw, kPanel / kSteps, s.colour(v));
  }
  c.frame(bx, kTop, bw, kPanel, kBlack, 1);
  for (int i = 0; i <= 4; ++i) {
    const double v = lo + (hi - lo) * i / 4, y = kTop + kPanel - kPanel * i / 4;
    c.line(bx + bw, y, bx + bw + 4, y, kBlack, 1);
    c.text(bx + bw + 7, y + 4, fmt(v, 3, true), 11);
  }
  c.text(bx, kTop + kPanel + 19, p.value, 12);
}

Canvas draw(const policy::VelocityField& f) {
  if (f.resolution < 2 || f.panels.empty()) throw InputError("field figure: no field to draw");
  const std::size_t points = static_cast<std::size_t>(f.resolution) * static_cast<std::size_t>(f.resolution);
  for (const policy::FieldPanel& p : f.panels)
    if (p.magnitude.size() != points || p.move_x.size() != points || p.move_y.size() != points)
      throw InputError("field figure: panel '" + p.title + "' does not hold " + std::to_string(points) +
                       " points");
  const double width = kLeft + kPitch * static_cast<double>(std::max<std::size_t>(f.panels.size(), 2)) + 10;
  Canvas c(width, kTop + kPanel + kBottom + 16);
  const std::string method = f.method == policy::Method::kTudp ? "TUDP's field" : "The baseline's field";
  c.text(kLeft, 24,
         method + ": " + f.task + ", sample " + std::to_string(f.sample) + " (episode " +
             std::to_string(f.episode) + ", variation " + std::to_string(f.variation) + ")",
         16, Canvas::Anchor::kStart, true);
  c.text(kLeft, 44, "\"" + f.instruction + "\"", 13);
  c.text(kLeft, 62, "the plane z = " + fmt(f.z, 3) + " m through the label; rotation and gripper the label's",
         13);
  for (std::size_t i = 0; i < f.panels.size(); ++i)
    panel(c, f, f.panels[i], kLeft + kPitch * static_cast<double>(i), i == 0);
  const double y = kTop + kPanel + 62;
  star(c, kLeft + 6, y - 4, 7);
  c.text(kLeft + 18, y, "label action", 12);
  c.line(kLeft + 112, y - 9, kLeft + 122, y + 1, kBlack, 2);
  c.line(kLeft + 112, y + 1, kLeft + 122, y - 9, kBlack, 2);
  c.text(kLeft + 130, y,
         "the checkpoint's action (" + std::to_string(f.iterations) +
             " iterations, z = " + fmt(f.predicted_z, 3) + " m)",
         12);
  c.text(kLeft, y + 18, "arrows: where an iterate at that point moves (-eps in the plane, direction only)",
         12);
  return c;
}

}  // namespace

std::string field_svg(const policy::VelocityField& f) {
  return draw(f).svg();
}

void write_field_png(const policy::VelocityField& f, const fs::path& file) {
  draw(f).write_png(file);
}

void write_field_files(const policy::VelocityField& f, const fs::path& stem) {
  const Canvas c = draw(f);
  const fs::path png = stem.string() + ".png", partial = stem.string() + ".partial.png";
  c.write_png(partial);
  std::error_code ec;
  fs::rename(partial, png, ec);
  if (ec) {
    fs::remove(partial, ec);
    throw InputError("cannot write '" + png.string() + "'");
  }
  write_file_atomic(stem.string() + ".svg", c.svg());
  write_file_atomic(stem.string() + ".json", policy::to_json(f).dump() + "\n");
}

}  // namespace tudp::eval
