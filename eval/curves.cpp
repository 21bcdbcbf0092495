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
  // step,phase,loss,score,noise,gripper,ms[,train_pos_cm,val_pos_cm]
  Series loss1{"phase 1", {}, {}, {}}, loss2{"phase 2 / all", {}, {}, {}};
  Series train{"train", {}, {}, {}}, val{"val", {}, {}, {}};
  std::string line;
  std::getline(in, line);
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    try {
      if (f.size() != 7 && f.size() != 9) throw std::invalid_argument("fields");
      const double step = std::stod(f[0]), phase = std::stod(f[1]), loss = std::stod(f[2]);
      Series& l = phase == 1 ? loss1 : loss2;
      l.x.push_back(step);
      l.y.push_back(loss);
      if (f.size() == 9 && !f[7].empty()) {
        train.x.push_back(step);
        train.y.push_back(std::stod(f[7]));
      }
      if (f.size() == 9 && !f[8].empty()) {
        val.x.push_back(step);
        val.y.push_back(std::stod(f[8]));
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
  if (train.x.empty() && val.x.empty()) return;
  LinePlot ep{"Median keyframe position error", "step", "cm", {}, {}, {}, false};
  if (!train.x.empty()) ep.series.push_back(train);
  if (!val.x.empty()) ep.series.push_back(val);
  write_text(run / "curve_error.svg", plot_svg(ep));
  write_plot_png(ep, run / "curve_error.png");
}

}  // namespace tudp::eval
