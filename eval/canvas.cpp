#include "eval/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/stats.h"
#include "eval/tables.h"
#include "sim/error.h"

namespace tudp::eval {
namespace {

std::string hex(const Rgb& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

cv::Scalar bgr(const Rgb& c) {
  return cv::Scalar(c[2], c[1], c[0]);
}

}  // namespace

void Canvas::rect(double x, double y, double w, double h, const Rgb& fill) {
  shapes_.push_back({Kind::kRect, {{x, y}, {w, h}}, fill, fill, 0, 0, {}, Anchor::kStart, false});
}

void Canvas::frame(double x, double y, double w, double h, const Rgb& stroke, double stroke_width) {
  shapes_.push_back(
      {Kind::kFrame, {{x, y}, {w, h}}, stroke, stroke, stroke_width, 0, {}, Anchor::kStart, false});
}

void Canvas::line(double x1, double y1, double x2, double y2, const Rgb& stroke, double stroke_width) {
  shapes_.push_back(
      {Kind::kLine, {{x1, y1}, {x2, y2}}, stroke, stroke, stroke_width, 0, {}, Anchor::kStart, false});
}

void Canvas::polygon(const std::vector<std::array<double, 2>>& points, const Rgb& fill, const Rgb& stroke,
                     double stroke_width) {
  shapes_.push_back({Kind::kPolygon, points, fill, stroke, stroke_width, 0, {}, Anchor::kStart, false});
}

void Canvas::text(double x, double y, const std::string& s, double size, Anchor anchor, bool bold) {
  shapes_.push_back({Kind::kText, {{x, y}}, {0, 0, 0}, {0, 0, 0}, 0, size, s, anchor, bold});
}

std::string Canvas::svg() const {
  const std::string w = fixed(width_, 1), h = fixed(height_, 1);
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h +
                  "\" viewBox=\"0 0 " + w + " " + h + "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  s += "<rect width=\"" + w + "\" height=\"" + h + "\" fill=\"white\"/>\n";
  for (const Shape& sh : shapes_) {
    const auto& p = sh.points;
    switch (sh.kind) {
      case Kind::kRect:
        s += "<rect x=\"" + fixed(p[0][0], 1) + "\" y=\"" + fixed(p[0][1], 1) + "\" width=\"" +
             fixed(p[1][0], 1) + "\" height=\"" + fixed(p[1][1], 1) + "\" fill=\"" + hex(sh.fill) + "\"/>\n";
        break;
      case Kind::kFrame:
        s += "<rect x=\"" + fixed(p[0][0], 1) + "\" y=\"" + fixed(p[0][1], 1) + "\" width=\"" +
             fixed(p[1][0], 1) + "\" height=\"" + fixed(p[1][1], 1) + "\" fill=\"none\" stroke=\"" +
             hex(sh.stroke) + "\" stroke-width=\"" + fixed(sh.stroke_width, 1) + "\"/>\n";
        break;
      case Kind::kLine:
        s += "<line x1=\"" + fixed(p[0][0], 1) + "\" y1=\"" + fixed(p[0][1], 1) + "\" x2=\"" +
             fixed(p[1][0], 1) + "\" y2=\"" + fixed(p[1][1], 1) + "\" stroke=\"" + hex(sh.stroke) +
             "\" stroke-width=\"" + fixed(sh.stroke_width, 1) + "\"/>\n";
        break;
      case Kind::kPolygon: {
        std::string pts;
        for (const auto& q : p) {
          if (!pts.empty()) pts += ' ';
          pts += fixed(q[0], 1);
          pts += ',';
          pts += fixed(q[1], 1);
        }
        s += "<polygon points=\"" + pts + "\" fill=\"" + hex(sh.fill) + "\"";
        if (sh.stroke_width > 0)
          s += " stroke=\"" + hex(sh.stroke) + "\" stroke-width=\"" + fixed(sh.stroke_width, 1) + "\"";
        s += "/>\n";
        break;
      }
      case Kind::kText: {
        const char* anchor = sh.anchor == Anchor::kStart    ? "start"
                             : sh.anchor == Anchor::kMiddle ? "middle"
                                                            : "end";
        s += "<text x=\"" + fixed(p[0][0], 1) + "\" y=\"" + fixed(p[0][1], 1) + "\" font-size=\"" +
             fixed(sh.size, 1) + "\" text-anchor=\"" + anchor + "\"" +
             (sh.bold ? " font-weight=\"bold\"" : "") + ">" + escape_html(sh.text) + "</text>\n";
        break;
      }
    }
  }
  return s + "</svg>\n";
}

void Canvas::write_png(const std::filesystem::path& file, double k) const {
  cv::Mat img(static_cast<int>(std::lround(height_ * k)), static_cast<int>(std::lround(width_ * k)), CV_8UC3,
              cv::Scalar(255, 255, 255));
  auto at = [k](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x * k)), static_cast<int>(std::lround(y * k)));
  };
  auto thickness = [k](double w) { return std::max(1, static_cast<int>(std::lround(w * k))); };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (const Shape& sh : shapes_) {
    const auto& p = sh.points;
    switch (sh.kind) {
      case Kind::kRect:
        // corners rounded outwards so that adjacent cells leave no seam
        cv::rectangle(
            img,
            cv::Point(static_cast<int>(std::floor(p[0][0] * k)), static_cast<int>(std::floor(p[0][1] * k))),
            cv::Point(static_cast<int>(std::ceil((p[0][0] + p[1][0]) * k)) - 1,
                      static_cast<int>(std::ceil((p[0][1] + p[1][1]) * k)) - 1),
            bgr(sh.fill), cv::FILLED);
        break;
      case Kind::kFrame:
        cv::rectangle(img, at(p[0][0], p[0][1]), at(p[0][0] + p[1][0], p[0][1] + p[1][1]), bgr(sh.stroke),
                      thickness(sh.stroke_width), cv::LINE_AA);
        break;
      case Kind::kLine:
        cv::line(img, at(p[0][0], p[0][1]), at(p[1][0], p[1][1]), bgr(sh.stroke), thickness(sh.stroke_width),
                 cv::LINE_AA);
        break;
      case Kind::kPolygon: {
        std::vector<cv::Point> pts;
        for (const auto& q : p) pts.push_back(at(q[0], q[1]));
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, bgr(sh.fill), cv::LINE_AA);
        if (sh.stroke_width > 0)
          cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, bgr(sh.stroke),
                        thickness(sh.stroke_width), cv::LINE_AA);
        break;
      }
      case Kind::kText: {
        // the scale plots.cpp pairs with SVG font sizes (13 units: 0.5 at 1x)
        const double scale = sh.size * k / 26.0;
        const int weight = sh.bold ? 2 : 1;
        int base = 0;
        const cv::Size sz = cv::getTextSize(sh.text, font, scale, weight, &base);
        const int dx = sh.anchor == Anchor::kStart    ? 0
                       : sh.anchor == Anchor::kMiddle ? sz.width / 2
                                                      : sz.width;
        cv::putText(img, sh.text, at(p[0][0], p[0][1]) - cv::Point(dx, 0), font, scale, cv::Scalar(0, 0, 0),
                    weight, cv::LINE_AA);
        break;
      }
    }
  }
  bool written = false;
  try {
    written = cv::imwrite(file.string(), img, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw InputError("cannot write image '" + file.string() + "'");
}

Rgb red_yellow_blue(double t) {
  static constexpr std::array<Rgb, 5> kStops = {
      {{215, 48, 39}, {252, 141, 89}, {254, 224, 144}, {145, 191, 219}, {69, 117, 180}}};
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kStops.size() - 2);
  const double u = t - static_cast<double>(i);
  Rgb c{};
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<int>(std::lround(kStops[i][k] + u * (kStops[i + 1][k] - kStops[i][k])));
  return c;
}

}  // namespace tudp::eval
