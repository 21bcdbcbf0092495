#include "eval/versus_expert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

#include "eval/records.h"
#include "sim/angles.h"
#include "sim/error.h"
#include "sim/pose.h"
#include "sim/quantile.h"

namespace tudp::eval {
namespace fs = std::filesystem;

namespace {

using sim::quantile;

// the angle (degrees) between the rotations of two actions [x y z qx qy qz qw ...]
double rotation_deg(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  const sim::Quat qa(a[6], a[3], a[4], a[5]), qb(b[6], b[3], b[4], b[5]);
  return sim::rad_to_deg(qa.normalized().angularDistance(qb.normalized()));
}

struct Sample {
  double pos_cm;
  std::array<double, 3> signed_cm;
  double rot_deg;
  bool gripper_agrees;
};

// the records of a run that can be read, with its corrupt lines as warnings
std::vector<EpisodeRecord> records_of(const fs::path& dir, std::vector<std::string>& warnings) {
  Run r = read_run(dir);
  for (const auto& p : r.records.problems) warnings.push_back(p.str());
  return std::move(r.records.records);
}

}  // namespace

VersusExpert versus_expert(const fs::path& run, const fs::path& expert, int max_steps) {
  VersusExpert v;
  v.run = run;
  v.expert = expert;
  const std::vector<EpisodeRecord> mine = records_of(run, v.warnings);
  const std::vector<EpisodeRecord> theirs = records_of(expert, v.warnings);
  // the expert's first record of each (task, episode)
  std::map<std::pair<std::string, int>, const EpisodeRecord*> by_episode;
  for (const EpisodeRecord& r : theirs) by_episode.emplace(std::make_pair(r.task, r.episode), &r);
  std::map<std::tuple<std::string, int, bool>, std::vector<Sample>> groups;
  int unmatched = 0;
  for (const EpisodeRecord& r : mine) {
    const auto it = by_episode.find({r.task, r.episode});
    if (it == by_episode.end()) {
      ++unmatched;
      continue;
    }
    const EpisodeRecord& e = *it->second;
    if (e.seed.value != r.seed.value) {
      v.warnings.push_back(r.task + " episode " + std::to_string(r.episode) + " has another seed in '" +
                           expert.string() + "' (another split or base seed?): not compared");
      continue;
    }
    ++v.matched;
    const size_t steps = std::min({r.actions.size(), e.actions.size(), static_cast<size_t>(max_steps)});
    for (size_t k = 0; k < steps; ++k) {
      const auto& a = r.actions[k];
      const auto& b = e.actions[k];
      Sample s{};
      for (size_t i = 0; i < 3; ++i) s.signed_cm[i] = (a[i] - b[i]) * 100.0;
      s.pos_cm = std::sqrt(s.signed_cm[0] * s.signed_cm[0] + s.signed_cm[1] * s.signed_cm[1] +
                           s.signed_cm[2] * s.signed_cm[2]);
      s.rot_deg = rotation_deg(a, b);
      s.gripper_agrees = (a[7] > 0.5) == (b[7] > 0.5);
      groups[{r.task, static_cast<int>(k), r.success}].push_back(s);
    }
  }
  if (unmatched > 0) {
    v.warnings.push_back(std::to_string(unmatched) + " episode(s) of '" + run.string() + "' are not in '" +
                         expert.string() + "'");
  }
  if (v.matched == 0) {
    throw InputError("no episode of run '" + run.string() + "' is in the expert run '" + expert.string() +
                     "' with the same seed (evaluate the expert on the same tasks, episodes and split)");
  }
  for (auto& [key, samples] : groups) {
    StepErrors row;
    std::tie(row.task, row.step, row.success) = key;
    row.episodes = static_cast<int>(samples.size());
    std::vector<double> pos, rot, axis[3];
    int agree = 0;
    for (const Sample& s : samples) {
      pos.push_back(s.pos_cm);
      rot.push_back(s.rot_deg);
      for (size_t i = 0; i < 3; ++i) axis[i].push_back(s.signed_cm[i]);
      agree += s.gripper_agrees ? 1 : 0;
    }
    row.position_median_cm = quantile(pos, 0.5);
    row.position_p90_cm = quantile(pos, 0.9);
    for (size_t i = 0; i < 3; ++i) row.signed_median_cm[i] = quantile(axis[i], 0.5);
    row.rotation_median_deg = quantile(rot, 0.5);
    row.gripper_agreement = static_cast<double>(agree) / static_cast<double>(samples.size());
    v.rows.push_back(row);
  }
  return v;
}

std::string versus_expert_text(const VersusExpert& v) {
  std::ostringstream out;
  out << v.matched << " episode(s) of " << v.run.string() << " against the expert's (" << v.expert.string()
      << ")\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %4s %-9s %8s %8s %8s %22s %8s %8s\n", "task", "step", "outcome",
                "episodes", "pos cm", "p90 cm", "signed x / y / z cm", "rot deg", "gripper");
  out << line;
  for (const StepErrors& r : v.rows) {
    char axes[64];
    std::snprintf(axes, sizeof axes, "%+.1f / %+.1f / %+.1f", r.signed_median_cm[0], r.signed_median_cm[1],
                  r.signed_median_cm[2]);
    std::snprintf(line, sizeof line, "%-28s %4d %-9s %8d %8.2f %8.2f %22s %8.1f %7.0f%%\n", r.task.c_str(),
                  r.step + 1, r.success ? "succeeded" : "failed", r.episodes, r.position_median_cm,
                  r.position_p90_cm, axes, r.rotation_median_deg, 100.0 * r.gripper_agreement);
    out << line;
  }
  return out.str();
}

nlohmann::json versus_expert_json(const VersusExpert& v) {
  nlohmann::json rows = nlohmann::json::array();
  for (const StepErrors& r : v.rows) {
    rows.push_back(
        {{"task", r.task},
         {"step", r.step + 1},
         {"success", r.success},
         {"episodes", r.episodes},
         {"position_median_cm", r.position_median_cm},
         {"position_p90_cm", r.position_p90_cm},
         {"signed_median_cm", {r.signed_median_cm[0], r.signed_median_cm[1], r.signed_median_cm[2]}},
         {"rotation_median_deg", r.rotation_median_deg},
         {"gripper_agreement", r.gripper_agreement}});
  }
  return {{"run", v.run.string()},
          {"expert", v.expert.string()},
          {"matched", v.matched},
          {"warnings", v.warnings},
          {"rows", rows}};
}

}  // namespace tudp::eval
