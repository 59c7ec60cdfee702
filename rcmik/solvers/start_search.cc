#include "rcmik/solvers/start_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "rcmik/problems/ik_problem.h"
#include "rcmik/solvers/restoration.h"

namespace rcmik {

bool ClearOfLimits(const Model& model, const Eigen::Ref<const VectorX>& q) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double lower = model.lower_limits()[i], upper = model.upper_limits()[i];
    if (!std::isfinite(lower) || !std::isfinite(upper)) continue;  // a continuous joint
    const double margin = kStartLimitMargin * (upper - lower);
    if (q[i] < lower + margin || q[i] > upper - margin) return false;
  }
  return true;
}

std::chrono::steady_clock::time_point DeadlineAfter(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(seconds));
}

namespace {

// q meets the target's tolerances and lies within the joint limits, at the
// problem's last Evaluate (of q).
bool Reached(const Model& model, const IkEvaluation& problem, const VectorX& q) {
  return q.allFinite() && (q.array() >= model.lower_limits().array()).all() &&
         (q.array() <= model.upper_limits().array()).all() && problem.Converged();
}

// StartAttempt::followed for a start q; the problem's trocar is the
// target's again afterwards.
template <typename OutOfTime>
int FollowPath(const Model& model, IkEvaluation& problem, Restoration& restoration,
               const std::optional<RcmGeometry>& rcm, const StartSearchOptions& options, VectorX q,
               const OutOfTime& out_of_time) {
  int followed = 0;
  for (std::size_t i = 0; i < options.path.size() && !out_of_time(); ++i) {
    if (rcm && !options.trocars.empty()) problem.SetTrocar(options.trocars[i]);
    int iterations = 0;
    const bool ok = restoration.Run(options.path[i], q, iterations, out_of_time);
    problem.Evaluate(q, options.path[i], /*with_tasks=*/false);
    if (!ok || !Reached(model, problem, q)) break;
    ++followed;
  }
  if (rcm && !options.trocars.empty()) problem.SetTrocar(rcm->p_trocar_B);
  return followed;
}

}  // namespace

StartSearchResult SearchStart(const Model& model, const std::optional<RcmGeometry>& rcm,
                              const SolverSettings& settings, const Pose& X_BEd,
                              const StartSearchOptions& options,
                              const std::optional<Stack>& stack) {
  const IkProblem definition(model, rcm, settings, stack);
  IkEvaluation problem(definition);
  Restoration restoration;
  restoration.Setup(problem);
  JointSampler sampler(model, options.seed);
  const int compare = std::max(options.compare, 1);
  const int attempts = 1 + std::max(options.max_restarts, 0);

  StartSearchResult result;
  int converged = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  // Past K converged attempts the search goes on (within max_restarts)
  // until one is clear of the limits and follows the whole path.
  bool any_good = false;
  const int path_points = static_cast<int>(options.path.size());
  const auto deadline = DeadlineAfter(options.max_time_s);
  const auto out_of_time = [&] { return std::chrono::steady_clock::now() >= deadline; };
  for (int a = 0; a < attempts && (converged < compare || !any_good); ++a) {
    if (a > 0 && out_of_time()) {
      result.clock_cut = true;
      break;
    }
    StartAttempt attempt;
    attempt.from = a == 0 ? NominalConfiguration(model) : sampler.Next();
    attempt.q = attempt.from;
    const bool ok = restoration.Run(X_BEd, attempt.q, attempt.iterations, out_of_time);
    if (!ok && out_of_time()) result.clock_cut = true;
    problem.Evaluate(attempt.q, X_BEd, /*with_tasks=*/false);
    attempt.converged = ok && Reached(model, problem, attempt.q);
    attempt.pose_error = problem.pose_error();
    attempt.rcm_error = problem.rcm_error();
    attempt.manipulability = problem.manipulability();
    attempt.clear_of_limits = ClearOfLimits(model, attempt.q);
    if (attempt.converged) {
      ++converged;
      attempt.followed =
          FollowPath(model, problem, restoration, rcm, options, attempt.q, out_of_time);
      if (attempt.followed < path_points && out_of_time()) result.clock_cut = true;
      any_good |= attempt.clear_of_limits && attempt.followed == path_points;
      const auto better = [&](const StartAttempt& chosen) {
        if (attempt.followed != chosen.followed) return attempt.followed > chosen.followed;
        if (attempt.clear_of_limits != chosen.clear_of_limits) return attempt.clear_of_limits;
        return attempt.manipulability > chosen.manipulability;
      };
      if (result.chosen < 0 || better(result.attempts[result.chosen])) result.chosen = a;
    } else if (result.chosen < 0) {
      double distance = problem.error_ratio();
      if (!(distance >= 0.0)) distance = std::numeric_limits<double>::infinity();  // NaN
      if (result.best < 0 || distance < best_distance) {
        result.best = a;
        best_distance = distance;
      }
    }
    result.attempts.push_back(std::move(attempt));
  }
  if (result.chosen >= 0) result.best = result.chosen;
  return result;
}

}  // namespace rcmik
