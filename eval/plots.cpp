#include "eval/plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "eval/stats.h"
#include "sim/error.h"

namespace tudp::eval {
namespace {

// the palette (RGB): blue, orange, green, red, purple, brown
constexpr std::array<std::array<int, 3>, 6> kColours = {
    {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189}, {140, 86, 75}}};

constexpr double kWidth = 800, kHeight = 480;
constexpr double kLeft = 80, kRight = kWidth - 30, kTop = 64, kBottom = kHeight - 62;

// where each series' legend entry begins (x), the entries right-aligned to the plot in a row, each
// as wide as its swatch and name (about 7.5 units a character in both renderings), at least 150
std::vector<double> legend_x(const LinePlot& p) {
  std::vector<double> x(p.series.size());
  double right = kRight;
  for (std::size_t k = p.series.size(); k-- > 0;) {
    right -= std::max(150.0, 34.0 + 7.5 * static_cast<double>(p.series[k].name.size()) + 20.0);
    x[k] = right;
  }
  return x;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// a step of 1, 2 or 5 times a power of ten giving about `ticks` intervals over `span`
double nice_step(double span, int ticks) {
  const double raw = span / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * power) return m * power;
  return 10 * power;
}

// where everything goes, in SVG user units (the PNG scales them)
struct Layout {
  bool log_x = false;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range (log10 of x when log_x)
  std::vector<double> x_ticks, y_ticks;

  double px(double x) const {
    const double t = log_x ? std::log10(x) : x;
    return kLeft + (t - x0) / (x1 - x0) * (kRight - kLeft);
  }
  double py(double y) const { return kBottom - (std::clamp(y, y0, y1) - y0) / (y1 - y0) * (kBottom - kTop); }
};

Layout layout_of(const LinePlot& p) {
  Layout l;
  std::set<double> xs;
  double top = 0;
  for (const Series& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      xs.insert(s.x[i]);
      top = std::max(top, s.y[i] + (s.err.empty() ? 0.0 : s.err[i]));
    }
  if (xs.empty()) xs = {0.0, 1.0};
  const double lo = *xs.begin(), hi = *xs.rbegin();
  l.log_x = p.log_x.value_or(lo > 0 && hi >= 8 * lo) && lo > 0;
  const double t0 = l.log_x ? std::log10(lo) : lo, t1 = l.log_x ? std::log10(hi) : hi;
  const double pad = t1 > t0 ? 0.06 * (t1 - t0) : 1.0;
  l.x0 = t0 - pad;
  l.x1 = t1 + pad;
  // x ticks at the data, thinned to at most 12
  const std::vector<double> all(xs.begin(), xs.end());
  const std::size_t every = (all.size() + 11) / 12;
  for (std::size_t i = 0; i < all.size(); i += every) l.x_ticks.push_back(all[i]);
  l.y0 = p.y_lo.value_or(0.0);
  const double step = nice_step(std::max(p.y_hi.value_or(top) - l.y0, 1e-9), 5);
  l.y1 = p.y_hi ? *p.y_hi : l.y0 + step * std::ceil((top - l.y0) / step + 1e-9);
  if (l.y1 <= l.y0) l.y1 = l.y0 + step;
  for (double y = l.y0; y <= l.y1 + 1e-9 * step; y += step) l.y_ticks.push_back(y);
  return l;
}

std::string rgb(const std::array<int, 3>& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

}  // namespace

std::string plot_svg(const LinePlot& p) {
  const Layout l = layout_of(p);
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"480\" viewBox=\"0 0 800 480\" "
      "font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n";
  s += "<rect width=\"800\" height=\"480\" fill=\"white\"/>\n";
  s += "<text x=\"" + fixed(kLeft, 1) + "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" + xml(p.title) +
       "</text>\n";
  // grid and ticks
  for (double y : l.y_ticks) {
    const std::string yy = fixed(l.py(y), 1);
    s += "<line x1=\"" + fixed(kLeft, 1) + "\" y1=\"" + yy + "\" x2=\"" + fixed(kRight, 1) + "\" y2=\"" + yy +
         "\" stroke=\"#dddddd\"/>\n";
    s += "<text x=\"" + fixed(kLeft - 8, 1) + "\" y=\"" + fixed(l.py(y) + 4, 1) + "\" text-anchor=\"end\">" +
         number(y) + "</text>\n";
  }
  for (double x : l.x_ticks) {
    const std::string xx = fixed(l.px(x), 1);
    s += "<line x1=\"" + xx + "\" y1=\"" + fixed(kBottom, 1) + "\" x2=\"" + xx + "\" y2=\"" +
         fixed(kBottom + 5, 1) + "\" stroke=\"black\"/>\n";
    s += "<text x=\"" + xx + "\" y=\"" + fixed(kBottom + 20, 1) + "\" text-anchor=\"middle\">" + number(x) +
         "</text>\n";
  }
  s += "<rect x=\"" + fixed(kLeft, 1) + "\" y=\"" + fixed(kTop, 1) + "\" width=\"" +
       fixed(kRight - kLeft, 1) + "\" height=\"" + fixed(kBottom - kTop, 1) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  // axis labels
  s += "<text x=\"" + fixed((kLeft + kRight) / 2, 1) + "\" y=\"" + fixed(kHeight - 16, 1) +
       "\" text-anchor=\"middle\">" + xml(p.x_label + (l.log_x ? " (log scale)" : "")) + "</text>\n";
  s += "<text transform=\"translate(22 " + fixed((kTop + kBottom) / 2, 1) +
       ") rotate(-90)\" text-anchor=\"middle\">" + xml(p.y_label) + "</text>\n";
  // series: error bars, line, markers, legend entry
  const std::vector<double> legend = legend_x(p);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Series& ser = p.series[k];
    const std::string c = rgb(kColours[k % kColours.size()]);
    std::string points;
    for (std::size_t i = 0; i < ser.x.size(); ++i) {
      const double x = l.px(ser.x[i]), y = l.py(ser.y[i]);
      if (i > 0) points += ' ';
      points += fixed(x, 1) + "," + fixed(y, 1);
      if (!ser.err.empty() && ser.err[i] > 0) {
        const double a = l.py(ser.y[i] - ser.err[i]), b = l.py(ser.y[i] + ser.err[i]);
        s += "<path d=\"M" + fixed(x, 1) + " " + fixed(a, 1) + "V" + fixed(b, 1) + "M" + fixed(x - 4, 1) +
             " " + fixed(a, 1) + "h8M" + fixed(x - 4, 1) + " " + fixed(b, 1) + "h8\" stroke=\"" + c +
             "\" fill=\"none\"/>\n";
      }
    }
    s += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + c + "\" stroke-width=\"2.5\"/>\n";
    for (std::size_t i = 0; i < ser.x.size(); ++i)
      s += "<circle cx=\"" + fixed(l.px(ser.x[i]), 1) + "\" cy=\"" + fixed(l.py(ser.y[i]), 1) +
           "\" r=\"4\" fill=\"" + c + "\"/>\n";
    const double lx = legend[k], ly = kTop - 16;
    s += "<line x1=\"" + fixed(lx, 1) + "\" y1=\"" + fixed(ly, 1) + "\" x2=\"" + fixed(lx + 28, 1) +
         "\" y2=\"" + fixed(ly, 1) + "\" stroke=\"" + c + "\" stroke-width=\"2.5\"/>\n";
    s +=
        "<circle cx=\"" + fixed(lx + 14, 1) + "\" cy=\"" + fixed(ly, 1) + "\" r=\"4\" fill=\"" + c + "\"/>\n";
    s +=
        "<text x=\"" + fixed(lx + 34, 1) + "\" y=\"" + fixed(ly + 4, 1) + "\">" + xml(ser.name) + "</text>\n";
  }
  return s + "</svg>\n";
}

void write_plot_png(const LinePlot& p, const std::filesystem::path& file) {
  const Layout l = layout_of(p);
  constexpr double kScale = 1.5;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double text = 0.5 * kScale;
  const int thin = 1, thick = 3;
  cv::Mat img(static_cast<int>(kHeight * kScale), static_cast<int>(kWidth * kScale), CV_8UC3,
              cv::Scalar(255, 255, 255));
  auto at = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x * kScale)), static_cast<int>(std::lround(y * kScale)));
  };
  auto colour = [](const std::array<int, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); };
  // text anchored at its left (0), centre (1) or right (2), baseline at y
  auto put = [&](const std::string& s, double x, double y, int anchor, double size, int weight) {
    int base = 0;
    const cv::Size sz = cv::getTextSize(s, font, size, weight, &base);
    const int dx = anchor == 0 ? 0 : anchor == 1 ? sz.width / 2 : sz.width;
    cv::putText(img, s, at(x, y) - cv::Point(dx, 0), font, size, cv::Scalar(0, 0, 0), weight, cv::LINE_AA);
  };
  put(p.title, kLeft, 28, 0, 0.62 * kScale, 2);
  // grid and ticks
  for (double y : l.y_ticks) {
    cv::line(img, at(kLeft, l.py(y)), at(kRight, l.py(y)), cv::Scalar(221, 221, 221), thin, cv::LINE_AA);
    put(number(y), kLeft - 8, l.py(y) + 5, 2, text, thin);
  }
  for (double x : l.x_ticks) {
    cv::line(img, at(l.px(x), kBottom), at(l.px(x), kBottom + 5), cv::Scalar(0, 0, 0), thin, cv::LINE_AA);
    put(number(x), l.px(x), kBottom + 22, 1, text, thin);
  }
  cv::rectangle(img, at(kLeft, kTop), at(kRight, kBottom), cv::Scalar(0, 0, 0), thin, cv::LINE_AA);
  put(p.x_label + (l.log_x ? " (log scale)" : ""), (kLeft + kRight) / 2, kHeight - 16, 1, text, thin);
  // the y label: drawn horizontally, turned a quarter to the left, laid over the margin
  {
    int base = 0;
    const cv::Size sz = cv::getTextSize(p.y_label, font, text, thin, &base);
    cv::Mat label(sz.height + base + 4, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, p.y_label, cv::Point(2, sz.height + 2), font, text, cv::Scalar(0, 0, 0), thin,
                cv::LINE_AA);
    cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Point c = at(14, (kTop + kBottom) / 2);
    const cv::Rect where(c.x - label.cols / 2, c.y - label.rows / 2, label.cols, label.rows);
    if ((where & cv::Rect(0, 0, img.cols, img.rows)) == where) {
      cv::Mat under = img(where);
      cv::min(under, label, under);
    }
  }
  // series: error bars, line, markers, legend entry
  const std::vector<double> legend = legend_x(p);
  for (std::size_t k = 0; k < p.series.size(); ++k) {
    const Series& ser = p.series[k];
    const cv::Scalar c = colour(kColours[k % kColours.size()]);
    for (std::size_t i = 0; i < ser.x.size(); ++i) {
      const double x = l.px(ser.x[i]);
      if (!ser.err.empty() && ser.err[i] > 0) {
        const double a = l.py(ser.y[i] - ser.err[i]), b = l.py(ser.y[i] + ser.err[i]);
        cv::line(img, at(x, a), at(x, b), c, 2, cv::LINE_AA);
        cv::line(img, at(x - 4, a), at(x + 4, a), c, 2, cv::LINE_AA);
        cv::line(img, at(x - 4, b), at(x + 4, b), c, 2, cv::LINE_AA);
      }
      if (i > 0)
        cv::line(img, at(l.px(ser.x[i - 1]), l.py(ser.y[i - 1])), at(x, l.py(ser.y[i])), c, thick,
                 cv::LINE_AA);
    }
    for (std::size_t i = 0; i < ser.x.size(); ++i)
      cv::circle(img, at(l.px(ser.x[i]), l.py(ser.y[i])), static_cast<int>(4 * kScale), c, cv::FILLED,
                 cv::LINE_AA);
    const double lx = legend[k], ly = kTop - 16;
    cv::line(img, at(lx, ly), at(lx + 28, ly), c, thick, cv::LINE_AA);
    cv::circle(img, at(lx + 14, ly), static_cast<int>(4 * kScale), c, cv::FILLED, cv::LINE_AA);
    put(ser.name, lx + 34, ly + 5, 0, text, thin);
  }
  bool written = false;
  try {
    written = cv::imwrite(file.string(), img);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw InputError("cannot write plot '" + file.string() + "'");
}

}  // namespace tudp::eval
