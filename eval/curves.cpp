#include "eval/curves.h"

#include <fstream>
#include <sstream>

#include "eval/plots.h"
#include "sim/error.h"
#include "sim/files.h"

namespace tudp::eval {
namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& file, const std::string& text) {
  write_file_atomic(file, text);
}

}  // namespace

void write_training_plots(const fs::path& run) {
  const fs::path path = run / "curve.csv";
  std::ifstream in(path);
  if (!in) throw InputError("training curve '" + path.string() + "' does not exist or cannot be read");
  // step,phase,loss,score,noise,gripper,ms[,train_pos_cm,val_pos_cm[,train_first_pos_cm,val_first_pos_cm]]
  Series loss1{"phase 1", {}, {}, {}}, loss2{"phase 2 / all", {}, {}, {}};
  Series errors[4] = {{"train", {}, {}, {}},
                      {"val", {}, {}, {}},
                      {"train, first keyframe", {}, {}, {}},
                      {"val, first keyframe", {}, {}, {}}};
  std::string line;
  std::getline(in, line);
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    try {
      if (f.size() != 7 && f.size() != 9 && f.size() != 11) throw std::invalid_argument("fields");
      const double step = std::stod(f[0]), phase = std::stod(f[1]), loss = std::stod(f[2]);
      Series& l = phase == 1 ? loss1 : loss2;
      l.x.push_back(step);
      l.y.push_back(loss);
      for (size_t k = 7; k < f.size(); ++k) {
        if (f[k].empty()) continue;
        errors[k - 7].x.push_back(step);
        errors[k - 7].y.push_back(std::stod(f[k]));
      }
    } catch (const std::exception&) {
      throw InputError("'" + path.string() + "' line " + std::to_string(n) + " is not a curve row: '" + line +
                       "'");
    }
  }
  LinePlot lp{"Training loss", "step", "loss", {}, {}, {}, false};
  if (!loss1.x.empty()) lp.series.push_back(loss1);
  if (!loss2.x.empty()) lp.series.push_back(loss2);
  write_text(run / "curve_loss.svg", plot_svg(lp));
  write_plot_png(lp, run / "curve_loss.png");
  LinePlot ep{"Median keyframe position error", "step", "cm", {}, {}, {}, false};
  for (const Series& e : errors) {
    if (!e.x.empty()) ep.series.push_back(e);
  }
  if (ep.series.empty()) return;
  write_text(run / "curve_error.svg", plot_svg(ep));
  write_plot_png(ep, run / "curve_error.png");
}

}  // namespace tudp::eval
