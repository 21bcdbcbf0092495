// A drawing laid out once and written both as SVG text and as PNG through OpenCV, so the two files
// always show the same thing: rectangles, lines, filled polygons and text, in SVG user units (the PNG
// scales them by `png_scale`). Later shapes cover earlier ones.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace tudp::eval {

using Rgb = std::array<int, 3>;  // 0-255 each

class Canvas {
 public:
  Canvas(double width, double height) : width_(width), height_(height) {}

  void rect(double x, double y, double w, double h, const Rgb& fill);
  void frame(double x, double y, double w, double h, const Rgb& stroke, double stroke_width = 1);
  void line(double x1, double y1, double x2, double y2, const Rgb& stroke, double stroke_width = 1);
  void polygon(const std::vector<std::array<double, 2>>& points, const Rgb& fill, const Rgb& stroke,
               double stroke_width = 0);
  enum class Anchor { kStart, kMiddle, kEnd };
  // baseline at y; `size` in user units
  void text(double x, double y, const std::string& s, double size = 13, Anchor anchor = Anchor::kStart,
            bool bold = false);

  std::string svg() const;
  // InputError naming the file when it cannot be written
  void write_png(const std::filesystem::path& file, double png_scale = 1.5) const;

 private:
  enum class Kind { kRect, kFrame, kLine, kPolygon, kText };
  struct Shape {
    Kind kind;
    std::vector<std::array<double, 2>> points;  // rect/frame: corner and size; line: two ends
    Rgb fill{0, 0, 0}, stroke{0, 0, 0};
    double stroke_width = 0, size = 0;
    std::string text;
    Anchor anchor = Anchor::kStart;
    bool bold = false;
  };
  double width_, height_;
  std::vector<Shape> shapes_;
};

// `t` in [0, 1] on a diverging red-yellow-blue map: red at 0, blue at 1
Rgb red_yellow_blue(double t);

}  // namespace tudp::eval
