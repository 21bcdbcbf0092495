#include "policy/ensemble.h"

#include <chrono>
#include <utility>

#include "sim/error.h"

namespace tudp::policy {

namespace {

class EnsemblePolicy final : public Policy {
 public:
  EnsemblePolicy(std::vector<std::unique_ptr<Policy>> members, EnsembleChoice choice)
      : members_(std::move(members)), choice_(choice) {}
  std::string name() const override { return members_.front()->name(); }
  std::vector<std::string> cameras() const override { return members_.front()->cameras(); }
  int image_size() const override { return members_.front()->image_size(); }

  bool rates_actions() const override { return choice_ == EnsembleChoice::kScore; }
  // the members' summed ratings / their count
  std::vector<double> rate(const Observation& observation, const std::vector<sim::Action>& actions) override {
    if (!rates_actions()) return Policy::rate(observation, actions);
    std::vector<double> sum(actions.size(), 0.0);
    for (const auto& m : members_) {
      const std::vector<double> r = m->rate(observation, actions);
      for (size_t k = 0; k < sum.size(); ++k) sum[k] += r[k] / static_cast<double>(members_.size());
    }
    return sum;
  }

  // each member draws its own noise from the step's seed and its index; the reported iterations are
  // the chosen member's, the time is the whole ensemble's
  PolicyOutput act(const Observation& observation, Seed seed) override {
    const auto start = std::chrono::steady_clock::now();
    std::vector<PolicyOutput> outputs;
    std::vector<sim::Action> actions;
    for (size_t i = 0; i < members_.size(); ++i) {
      outputs.push_back(members_[i]->act(observation, seed_hash(seed, "ensemble member", {i})));
      actions.push_back(outputs.back().action);
    }
    int chosen = 0;
    if (choice_ == EnsembleChoice::kScore) {
      std::vector<std::vector<double>> ratings;
      for (const auto& m : members_) ratings.push_back(m->rate(observation, actions));
      chosen = best_rated(ratings);
    } else {
      std::vector<sim::Vec3> positions;
      for (const sim::Action& a : actions) positions.push_back(a.position);
      chosen = medoid(positions);
    }
    PolicyOutput out = std::move(outputs[static_cast<size_t>(chosen)]);
    out.inference_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

 private:
  std::vector<std::unique_ptr<Policy>> members_;
  EnsembleChoice choice_;
};

}  // namespace

int medoid(const std::vector<sim::Vec3>& positions) {
  if (positions.empty()) throw std::logic_error("medoid of no positions");
  int best = 0;
  double best_sum = 0;
  for (size_t i = 0; i < positions.size(); ++i) {
    double sum = 0;
    for (const sim::Vec3& p : positions) sum += (positions[i] - p).norm();
    if (i == 0 || sum < best_sum) {
      best = static_cast<int>(i);
      best_sum = sum;
    }
  }
  return best;
}

int best_rated(const std::vector<std::vector<double>>& ratings) {
  if (ratings.empty() || ratings.front().empty()) throw std::logic_error("best_rated of no ratings");
  const size_t K = ratings.front().size();
  int best = 0;
  double best_sum = 0;
  for (size_t k = 0; k < K; ++k) {
    double sum = 0;
    for (const auto& r : ratings) {
      if (r.size() != K) throw std::logic_error("best_rated: a member rated another number of candidates");
      sum += r[k];
    }
    if (k == 0 || sum > best_sum) {
      best = static_cast<int>(k);
      best_sum = sum;
    }
  }
  return best;
}

std::unique_ptr<Policy> make_ensemble(std::vector<std::unique_ptr<Policy>> members, EnsembleChoice choice) {
  if (members.size() < 3)
    throw InputError(
        "an ensemble needs at least three members (of two the medoid is always the first), got " +
        std::to_string(members.size()));
  const Policy& first = *members.front();
  for (size_t i = 1; i < members.size(); ++i) {
    const Policy& m = *members[i];
    const std::string which = "ensemble member " + std::to_string(i);
    if (m.name() != first.name())
      throw InputError(which + " is a " + m.name() + " policy; member 0 is " + first.name());
    if (m.cameras() != first.cameras()) throw InputError(which + " observes other cameras than member 0");
    if (m.image_size() != first.image_size())
      throw InputError(which + " observes " + std::to_string(m.image_size()) + " px images; member 0 " +
                       std::to_string(first.image_size()));
  }
  if (choice == EnsembleChoice::kScore) {
    for (size_t i = 0; i < members.size(); ++i) {
      if (!members[i]->rates_actions())
        throw InputError("ensemble member " + std::to_string(i) + " (a " + members[i]->name() +
                         " policy) cannot rate actions: the choice by score needs every member to be TUDP "
                         "with its action-wise score branch (tudp.action_wise)");
    }
  }
  return std::make_unique<EnsemblePolicy>(std::move(members), choice);
}

std::unique_ptr<Policy> load_ensemble(const std::vector<std::filesystem::path>& checkpoints,
                                      const LoadOptions& options, EnsembleChoice choice) {
  std::vector<std::unique_ptr<Policy>> members;
  for (const auto& c : checkpoints) members.push_back(load_policy(c, options));
  try {
    return make_ensemble(std::move(members), choice);
  } catch (const InputError& e) {
    std::string names;
    for (const auto& c : checkpoints) names += (names.empty() ? "" : ", ") + c.string();
    throw InputError(std::string(e.what()) + " (checkpoints " + names + ")");
  }
}

std::vector<std::filesystem::path> split_checkpoints(const std::string& value) {
  std::vector<std::filesystem::path> out;
  size_t begin = 0;
  while (true) {
    const size_t comma = value.find(',', begin);
    const std::string part =
        value.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (part.empty())
      throw InputError("checkpoint list '" + value + "': an empty name (expected files separated by commas)");
    out.emplace_back(part);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

}  // namespace tudp::policy
