#include "sim/planner.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <mutex>

namespace tudp::sim {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::uint_fast32_t seed32(Seed s, std::uint64_t salt) {
  return static_cast<std::uint_fast32_t>(seed_hash(s, {salt}).value & 0xFFFFFFFFULL) | 1U;
}

// OMPL's generators draw their seed from a process-wide sequence; these take ours instead
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// planning stops after a fixed number of checks of this condition (once per planner iteration)
ob::PlannerTerminationCondition iteration_limit(int n) {
  auto count = std::make_shared<int>(0);
  return ob::PlannerTerminationCondition([count, n] { return ++*count > n; });
}

void quiet_ompl() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
}

// the arm's joint space within the chain's limits, its sampler seeded
std::shared_ptr<ob::RealVectorStateSpace> joint_space(const Chain& chain, Seed seed) {
  const int n = chain.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), chain.lower()[i]);
    bounds.setHigh(static_cast<unsigned>(i), chain.upper()[i]);
  }
  space->setBounds(bounds);
  const auto sampler_seed = seed32(seed, 1);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  return space;
}

// is every segment of the path free, checked every `resolution` rad?
bool path_free(const CollisionChecker& checker, const std::vector<VecX>& path, double opening,
               double resolution) {
  for (size_t i = 1; i < path.size(); ++i) {
    if (!checker.segment_free(path[i - 1], path[i], opening, resolution)) return false;
  }
  return true;
}

}  // namespace

PlanResult plan_path(const CollisionChecker* checker, const Chain& chain, const VecX& start, const VecX& goal,
                     double opening, const PlannerOptions& options) {
  PlanResult r;
  const long checks0 = checker ? checker->checks() : 0;
  auto finish = [&](PlanResult& res) {
    res.checks = checker ? checker->checks() - checks0 : 0;
    return res;
  };
  if (checker == nullptr || checker->segment_free(start, goal, opening, options.resolution_rad)) {
    r.ok = true;
    r.straight = true;
    r.path = {start, goal};
    return finish(r);
  }
  for (const auto& [q, name] : {std::pair<const VecX*, const char*>{&start, "start"}, {&goal, "goal"}}) {
    if (auto hit = checker->first_collision(*q, opening)) {
      r.detail = std::string("the ") + name + " configuration is in collision: " + *hit;
      return finish(r);
    }
  }

  quiet_ompl();
  const int n = chain.dof();
  const auto space = joint_space(chain, options.seed);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto to_vec = [n](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    VecX q(n);
    for (int i = 0; i < n; ++i) q[i] = v->values[i];
    return q;
  };
  si->setStateValidityChecker([&](const ob::State* s) { return !checker->in_collision(to_vec(s), opening); });
  // the longest segment checked in one piece, as a fraction of the space's extent
  si->setStateValidityCheckingResolution(options.resolution_rad / space->getMaximumExtent());
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> s0(space), s1(space);
  for (int i = 0; i < n; ++i) {
    s0[static_cast<unsigned>(i)] = start[i];
    s1[static_cast<unsigned>(i)] = goal[i];
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s0, s1);
  auto planner = std::make_shared<SeededRRTConnect>(si, seed32(options.seed, 2));
  planner->setRange(options.range_rad);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerStatus status = planner->solve(iteration_limit(options.max_iterations));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.detail = "RRT-Connect found no collision-free path in " + std::to_string(options.max_iterations) +
               " iterations";
    return finish(r);
  }
  auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  SeededSimplifier simplifier(si, seed32(options.seed, 3));
  for (int pass = 0; pass < options.simplify_passes; ++pass) {
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
  }
  auto states = [&](const og::PathGeometric& p) {
    std::vector<VecX> out;
    for (size_t i = 0; i < p.getStateCount(); ++i) out.push_back(to_vec(p.getState(i)));
    out.front() = start;
    out.back() = goal;
    return out;
  };
  r.ok = true;
  r.path = states(path);
  // round the corners and sample densely, so the arm flows through the path without stopping; kept
  // only if every segment is free at half the planning resolution
  og::PathGeometric smooth(path);
  simplifier.smoothBSpline(smooth, static_cast<unsigned>(options.smooth_passes));
  smooth.interpolate();
  std::vector<VecX> dense = states(smooth);
  if (path_free(*checker, dense, opening, options.resolution_rad / 2)) {
    r.path = std::move(dense);
    r.dense = true;
  }
  return finish(r);
}

}  // namespace tudp::sim
