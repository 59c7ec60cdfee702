// A start configuration for a target pose without a given seed (`start:
// auto`, docs/scenarios.md): Levenberg-Marquardt IK (Restoration,
// rcmik/solvers/restoration.h: the stack's hard rows, joint limits held) from the
// joint-range midpoints, then from seeded pseudo-random restarts
// (rcmik/problems/joint_sampler.h), with a deterministic choice among the converged
// attempts. Everything is deterministic: same model, target, settings and
// options, same attempts and the same choice.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "rcmik/kinematics/rcm.h"
#include "rcmik/problems/joint_sampler.h"
#include "rcmik/problems/settings.h"
#include "rcmik/problems/stack.h"

namespace rcmik {

// The default wall clock of a start search (StartSearchOptions::max_time_s),
// and of start: first_point's solve (s).
inline constexpr double kStartSearchSeconds = 30.0;

// steady_clock's now + `seconds`: the searches' clocks.
std::chrono::steady_clock::time_point DeadlineAfter(double seconds);

struct StartSearchOptions {
  std::uint32_t seed = JointSampler::kDefaultSeed;  // of the restarts
  int max_restarts = 15;                            // sampled attempts after the nominal one (>= 0)
  int compare = 4;  // K: choose among the first K converged attempts (>= 1)
  // Wall clock of the whole search (s): no attempt starts after it and a
  // running one stops (kStartSearchSeconds; a search on a 1000-joint chain
  // had run for minutes).
  double max_time_s = kStartSearchSeconds;
  // The path the start is for after the searched target (its points 1, 2,
  // ...), and with a moving trocar each point's trocar (empty: the
  // target's throughout). Empty (the default): a start for the target alone.
  std::vector<Pose> path;
  std::vector<Vector3> trocars;
};

struct StartAttempt {
  VectorX from;  // where the solve started: the nominal configuration, then the samples
  VectorX q;     // where it ended
  bool converged = false;
  bool clear_of_limits = false;  // ClearOfLimits(q)
  // Of a converged attempt: the points of StartSearchOptions::path that the
  // same IK reaches from q in order, each from the last one reached, up to
  // the first it does not (path following by continuation).
  int followed = 0;
  int iterations = 0;
  double pose_error = 0.0, rcm_error = 0.0, manipulability = 0.0;  // at q
};

struct StartSearchResult {
  // Index into attempts of the chosen one, -1 if none converged. Attempt 0
  // starts from NominalConfiguration, attempt i >= 1 from the i-th sample.
  int chosen = -1;
  // Without a converged attempt: the one closest to the tolerances (the
  // smallest largest error ratio of the stack's tasks); else == chosen.
  int best = -1;
  std::vector<StartAttempt> attempts;
  // max_time_s stopped the search: fewer attempts than the options allow,
  // or the last one cut short (then the choice depends on the machine).
  bool clock_cut = false;

  bool found() const { return chosen >= 0; }
};

// A start's share of each joint's range that it keeps from either limit:
// a path started at a limit can leave it only one way (measured, scratch: a
// 7-joint arm whose highest-m start had joint_5 and joint_7 within 0.4 % of
// their ranges of a limit stalled 19 of 20 helix points with every solver).
inline constexpr double kStartLimitMargin = 0.05;

// Every joint of q at least kStartLimitMargin of its range from its limits
// (a joint with an infinite limit, a continuous one, always is).
bool ClearOfLimits(const Model& model, const Eigen::Ref<const VectorX>& q);

// Solves X_BEd from the nominal configuration, then from up to
// options.max_restarts samples of JointSampler(model, options.seed), stopping
// once options.compare attempts have converged (pose error below
// settings.max_error and, with an RCM, RCM error below settings.rcm_error_max,
// all joints within their limits) and one of them is clear of the limits and
// follows all of options.path. Selection rule: among the converged attempts,
// the one that follows the most points of options.path, then one clear of
// the limits (ClearOfLimits) before one that is not, then the highest
// manipulability m(q) (the earliest on a tie); with K = 1 and no path simply
// the first that converges.
// The solve is of `stack`'s equalities (without one, the paper's pose and
// RCM), so a position or axis stack is not asked for the full pose.
StartSearchResult SearchStart(const Model& model, const std::optional<RcmGeometry>& rcm,
                              const SolverSettings& settings, const Pose& X_BEd,
                              const StartSearchOptions& options = {},
                              const std::optional<Stack>& stack = std::nullopt);

}  // namespace rcmik
