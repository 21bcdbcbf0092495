// The ensemble of policies (policy/ensemble.h) over members that return fixed actions: the medoid
// vote, the seeds each member is given, and what is refused. Checkpoints: checkpoint_test.cpp.
#include "policy/ensemble.h"

#include <gtest/gtest.h>

#include <functional>

#include "sim/error.h"

namespace tudp::policy {
namespace {

// a member that always proposes `position` and remembers the seed it was given
class Fixed final : public Policy {
 public:
  Fixed(sim::Vec3 position, std::vector<std::string> cameras = {"front"}, int size = 64)
      : position_(position), cameras_(std::move(cameras)), size_(size) {}
  std::string name() const override { return name_; }
  std::vector<std::string> cameras() const override { return cameras_; }
  int image_size() const override { return size_; }
  PolicyOutput act(const Observation&, Seed seed) override {
    last_seed = seed;
    PolicyOutput o;
    o.action.position = position_;
    o.iterations = iterations;
    return o;
  }
  bool rates_actions() const override { return static_cast<bool>(rater); }
  std::vector<double> rate(const Observation&, const std::vector<sim::Action>& actions) override {
    std::vector<double> r;
    for (const sim::Action& a : actions) r.push_back(rater(a.position));
    return r;
  }
  std::string name_ = "tudp";
  int iterations = 3;
  Seed last_seed{0};
  std::function<double(const sim::Vec3&)> rater;  // none: cannot rate

 private:
  sim::Vec3 position_;
  std::vector<std::string> cameras_;
  int size_;
};

TEST(EnsembleTest, TheMedoidIsTheMajoritysPointNotTheMean) {
  // two members at the middle drawer, one at the bottom one: the middle wins, not a point between
  EXPECT_EQ(medoid({{0.3, 0, 0.9}, {0.3, 0, 1.0}, {0.31, 0, 1.0}}), 1);
  EXPECT_EQ(medoid({{0.3, 0, 1.0}, {0.31, 0, 1.0}, {0.3, 0, 0.9}}), 0);
  EXPECT_EQ(medoid({{0, 0, 0}}), 0);
  // equal sums: the lowest index (two members always give the first)
  EXPECT_EQ(medoid({{0, 0, 0}, {1, 0, 0}}), 0);
  EXPECT_EQ(medoid({{1, 0, 0}, {0, 0, 0}}), 0);
}

TEST(EnsembleTest, EachMemberDrawsItsOwnSeedAndTheChosenOneActs) {
  std::vector<std::unique_ptr<Policy>> members;
  std::vector<Fixed*> raw;
  for (const sim::Vec3& p : {sim::Vec3(0.3, 0, 0.9), sim::Vec3(0.3, 0, 1.0), sim::Vec3(0.3, 0.01, 1.0)}) {
    auto m = std::make_unique<Fixed>(p);
    raw.push_back(m.get());
    members.push_back(std::move(m));
  }
  raw[1]->iterations = 7;
  auto e = make_ensemble(std::move(members));
  EXPECT_EQ(e->name(), "tudp");
  EXPECT_EQ(e->cameras(), std::vector<std::string>{"front"});
  EXPECT_EQ(e->image_size(), 64);
  const PolicyOutput out = e->act(Observation{}, Seed{5});
  EXPECT_EQ(out.action.position, sim::Vec3(0.3, 0, 1.0));
  EXPECT_EQ(out.iterations, 7) << "the chosen member's iterations";
  for (std::uint64_t i = 0; i < 3; ++i)
    EXPECT_EQ(raw[i]->last_seed, seed_hash(Seed{5}, "ensemble member", {i}));
  EXPECT_FALSE(raw[0]->last_seed == raw[1]->last_seed);
}

TEST(EnsembleTest, MembersThatDoNotMatchAreRefusedByIndex) {
  auto three = [](std::unique_ptr<Fixed> last) {
    std::vector<std::unique_ptr<Policy>> m;
    m.push_back(std::make_unique<Fixed>(sim::Vec3::Zero()));
    m.push_back(std::make_unique<Fixed>(sim::Vec3::Zero()));
    m.push_back(std::move(last));
    return m;
  };
  auto expect_refused = [](std::vector<std::unique_ptr<Policy>> m, const std::string& words) {
    try {
      make_ensemble(std::move(m));
      FAIL() << "expected an InputError with " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto ddpm = std::make_unique<Fixed>(sim::Vec3::Zero());
  ddpm->name_ = "ddpm";
  expect_refused(three(std::move(ddpm)), "ensemble member 2 is a ddpm policy; member 0 is tudp");
  expect_refused(three(std::make_unique<Fixed>(sim::Vec3::Zero(), std::vector<std::string>{"wrist"})),
                 "ensemble member 2 observes other cameras");
  expect_refused(three(std::make_unique<Fixed>(sim::Vec3::Zero(), std::vector<std::string>{"front"}, 128)),
                 "ensemble member 2 observes 128 px images; member 0 64");
  for (const int n : {1, 2}) {
    std::vector<std::unique_ptr<Policy>> few;
    for (int i = 0; i < n; ++i) few.push_back(std::make_unique<Fixed>(sim::Vec3::Zero()));
    expect_refused(std::move(few), "at least three members (of two the medoid is always the first), got " +
                                       std::to_string(n));
  }
}

TEST(EnsembleTest, TheBestRatedIsTheHighestSumOverTheMembers) {
  // member 0 alone prefers candidate 0; together the members prefer candidate 2
  EXPECT_EQ(best_rated({{0.9, 0.1, 0.5}, {0.2, 0.3, 0.6}, {0.1, 0.2, 0.7}}), 2);
  EXPECT_EQ(best_rated({{0.9, 0.1, 0.5}}), 0);
  EXPECT_EQ(best_rated({{0.5, 0.5}, {0.5, 0.5}}), 0) << "equal sums: the lowest index";
}

// EnsembleChoice::kScore: two members at the middle drawer (the medoid's pick), one at the bottom,
// and every member's score rating the bottom drawer higher: the score choice takes the bottom one
TEST(EnsembleTest, TheScoreChoiceTakesTheActionTheMembersRateHighest) {
  auto members = [](bool rate) {
    std::vector<std::unique_ptr<Policy>> m;
    for (const sim::Vec3& p : {sim::Vec3(0.3, 0, 0.9), sim::Vec3(0.3, 0, 1.0), sim::Vec3(0.3, 0.01, 1.0)}) {
      auto f = std::make_unique<Fixed>(p);
      if (rate) f->rater = [](const sim::Vec3& q) { return q.z() < 0.95 ? 0.8 : 0.3; };
      m.push_back(std::move(f));
    }
    return m;
  };
  auto by_medoid = make_ensemble(members(true));
  EXPECT_EQ(by_medoid->act(Observation{}, Seed{1}).action.position, sim::Vec3(0.3, 0, 1.0));
  EXPECT_FALSE(by_medoid->rates_actions());
  auto by_score = make_ensemble(members(true), EnsembleChoice::kScore);
  EXPECT_EQ(by_score->act(Observation{}, Seed{1}).action.position, sim::Vec3(0.3, 0, 0.9));
  ASSERT_TRUE(by_score->rates_actions());
  sim::Action low, high;
  low.position = sim::Vec3(0.3, 0, 0.9);
  high.position = sim::Vec3(0.3, 0, 1.1);
  EXPECT_EQ(by_score->rate(Observation{}, {low, high}), (std::vector<double>{0.8, 0.3}))
      << "the members' mean";
  // a member that cannot rate is refused by index
  std::vector<std::unique_ptr<Policy>> m = members(true);
  m[1] = std::make_unique<Fixed>(sim::Vec3::Zero());
  try {
    make_ensemble(std::move(m), EnsembleChoice::kScore);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ensemble member 1 (a tudp policy) cannot rate actions"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(find_name(kEnsembleChoiceNames, "score"), EnsembleChoice::kScore);
  EXPECT_EQ(std::string(to_string(EnsembleChoice::kMedoid)), "medoid");
}

TEST(EnsembleTest, ACheckpointListIsSplitAtItsCommas) {
  EXPECT_EQ(split_checkpoints("runs/a/last.ckpt"), std::vector<std::filesystem::path>{"runs/a/last.ckpt"});
  EXPECT_EQ(split_checkpoints("a.ckpt,b.ckpt,c.ckpt"),
            (std::vector<std::filesystem::path>{"a.ckpt", "b.ckpt", "c.ckpt"}));
  for (const std::string bad : {"", "a.ckpt,", ",a.ckpt", "a.ckpt,,b.ckpt"}) {
    try {
      split_checkpoints(bad);
      FAIL() << "expected an InputError for '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("checkpoint list '" + bad + "': an empty name"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace tudp::policy
