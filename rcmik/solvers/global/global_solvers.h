// Restarts and racing (issue 15): solvers that run other registered solvers
// on one target until one converges within the budget, for independent
// targets (`rcmik ik`, bench/global_ik_benchmark.cc) and for points where a
// local solve from the seed fails. They wrap the existing backends (one
// instance each, set up once); they are no new copies of them.
//
//   restart:<base>   `base` from the seed; if that does not converge, again
//                    from seeded pseudo-random configurations within the
//                    limits (JointSampler, rcmik/problems/joint_sampler.h) until
//                    one converges or the budget runs out; with an RCM each
//                    sample is first moved onto it (ProjectOntoRcm).
//   race:<a>+<b>...  restart:<a>, restart:<b>, ... run concurrently (one
//                    thread each, the first in the caller's thread); the first
//                    converged answer is returned and stops the others, as
//                    TRAC-IK races KDL and SLSQP.
//
// Registered names (rcmik/solvers/registry.cc): hqp_restart, nlopt_restart,
// ceres_restart, race (kRaceMembers, speed mode), race_distance and
// race_manipulability (the same members in the modes below); any
// restart:<base> or race:<a>+<b>... is also accepted by CreateSolver.
//
// Modes (RaceMode): kSpeed returns the first converged answer; kDistance and
// kManipulability keep restarting after a success until the budget runs out,
// kMaxSolutions answers were found or kMaxAttempts attempts made (per
// member), and return the answer closest to the seed (Euclidean |q - seed|)
// or of highest manipulability m(q).
//
// Budgets: max_time_ms is the wall clock of the whole Solve (every attempt,
// every member; an NLP backend's attempt gets kAttemptShare of it).
// max_iterations bounds the sum of one member's attempts' iterations: each
// attempt's budget is what the ones before left (IkSolver::CapIterations),
// and none starts once it is spent (a differential attempt may still take
// its RCM hold, up to twice kHoldSteps more). The inner solves end with the
// wrapper's budget through IkSolver::ShareBudget; a race's members also see
// its stop flag.
//
// Answers: a converged attempt, or one within every tolerance that did not
// converge (`fallback`, an NLP backend's restoration point, or an attempt
// whose own budget ended its optimisation of the objective there, which
// keeps its status: the seed's attempt then ends the restarts in speed mode
// instead of a restart's answer on another branch). In speed mode a
// converged answer comes first; in the distance and manipulability modes
// the mode's score decides among all answers (the status on a tie).
// Without an answer, the closest attempt's q (smallest max(pose error /
// max_error, RCM error / rcm_error_max)) with `time_budget` or
// `max_iterations`, whichever budget ended the restarts.
//
// Determinism: restart:<base> samples JointSampler(model, seed) from the
// start for every Solve, so one target, seed and settings give the same
// attempts and, with an iteration budget deciding (max_time_ms large), the
// same answer. Races in speed mode depend on which thread finishes first; in
// the distance and manipulability modes with an iteration budget the answer
// is reproducible (ties go to the first member). Member i of a race samples
// with seed + i.
//
// Stacks and a moving trocar: Setup's stack (given_stack) and SetTrocar are
// passed on to every inner solver; CheckStack and default_layout are the
// base's (a race: its members').
//
// Threads: a race owns one solver per member and one thread per member but
// the first, created in Setup and parked on a condition variable between
// solves; Solve allocates nothing of its own once the results are sized
// (its members' NLP libraries do: IkSolver::Solve). At most one
// member may be `ipopt` (Ipopt's MUMPS linear solver is not thread-safe).
// Step (one control cycle) is the linearised minimum-norm step of the NLP
// backends (LinearisedStep, rcmik/solvers/restoration.h).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "rcmik/problems/joint_sampler.h"
#include "rcmik/solvers/restoration.h"
#include "rcmik/solvers/solver.h"

namespace rcmik {

enum class RaceMode { kSpeed, kDistance, kManipulability };

// The members of `race`, `race_distance` and `race_manipulability` (chosen by
// measurement, docs/global_ik.md).
inline constexpr const char* kRaceMembers[] = {"ceres", "nlopt"};

class RestartSolver final : public IkSolver {
 public:
  // Throws InputError if `base` is not a registered solver.
  // name: "" for restart:<base> (with "(distance)" or "(manipulability)"
  // appended in those modes), or the registered name (hqp_restart, ...).
  explicit RestartSolver(std::string_view base, RaceMode mode = RaceMode::kSpeed,
                         std::uint32_t seed = JointSampler::kDefaultSeed,
                         std::string_view name = "");
  std::string_view name() const override { return name_; }
  bool strict_priorities() const override { return base_->strict_priorities(); }
  std::string CheckStack(const Stack& stack) const override { return base_->CheckStack(stack); }
  StackLayout default_layout() const override { return base_->default_layout(); }

  // Attempts after the first one in the last Solve.
  int restarts() const { return restarts_; }
  // Distance / manipulability modes: a Solve ends after kMaxSolutions
  // answers or kMaxAttempts attempts (or the budget).
  static constexpr int kMaxSolutions = 4;
  static constexpr int kMaxAttempts = 16;
  // Each attempt's own time budget for the NLP backends (nlopt, ceres,
  // ipopt): this share of max_time_ms (the wrapper's budget still ends the
  // last one), so that an attempt that crawls far from the target leaves
  // time for restarts. The differential solvers (hqp, hqp3, wqp, nsp) keep
  // the whole budget per attempt: they end a hopeless attempt themselves
  // (`stalled`), and with an RCM a converging solve needs several ms, which a
  // share would cut (measured, docs/global_ik.md).
  static constexpr double kAttemptShare = 0.25;
  // With an RCM, a sampled start is first moved onto it (the shaft through
  // the trocar): at most this many damped Gauss-Newton steps on the RCM
  // residual alone, joints clamped to the limits.
  static constexpr int kProjectionSteps = 20;

 protected:
  void DoSetup() override;
  void OnTrocar(const Vector3& p_trocar_B) override { base_->SetTrocar(p_trocar_B); }
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) override;
  void DoSolve(const Pose& X_BEd, SolveResult& result) override;

 private:
  void ProjectOntoRcm(const Pose& X_BEd);  // start_, in place

  std::string name_;
  std::unique_ptr<IkSolver> base_;
  RaceMode mode_;
  std::uint32_t seed_;
  std::optional<JointSampler> initial_sampler_, sampler_;
  VectorX seed_q_, start_, best_q_, dq_;
  SolveResult attempt_;
  LinearisedStep step_;
  double attempt_share_ = 1.0;
  int restarts_ = 0;
};

class RaceSolver final : public IkSolver {
 public:
  // Members: base solver names, each run as restart:<base> in `mode`.
  // Throws InputError for fewer than two members, an unknown one, or more
  // than one ipopt.
  RaceSolver(std::string name, const std::vector<std::string>& bases, RaceMode mode,
             std::uint32_t seed = JointSampler::kDefaultSeed);
  ~RaceSolver() override;
  RaceSolver(const RaceSolver&) = delete;
  RaceSolver& operator=(const RaceSolver&) = delete;
  std::string_view name() const override { return name_; }
  // A member that cannot take the stack sits the race out; the objection
  // (each member's, named) only when none can.
  std::string CheckStack(const Stack& stack) const override;
  StackLayout default_layout() const override { return members_.front().solver->default_layout(); }

  // Of the last Solve: the member whose answer was returned (-1 if none
  // converged) and its restarts (the closest member's without a winner).
  int winner() const { return winner_; }
  int restarts() const { return restarts_; }
  int num_members() const { return static_cast<int>(members_.size()); }

 protected:
  void DoSetup() override;
  void OnTrocar(const Vector3& p_trocar_B) override;
  StepStatus DoStep(Eigen::Ref<VectorX> qdot) override;
  void DoSolve(const Pose& X_BEd, SolveResult& result) override;

 private:
  struct Member {
    std::unique_ptr<RestartSolver> solver;
    SolveResult result;
    int order = 0;       // finishing order among the members that found an answer
    int rank = 0;        // of its answer in the last Solve (global_solvers.cc, AnswerRank)
    bool racing = true;  // false: it cannot take the stack (Setup), so it sits out
  };
  void StopThreads();
  void Work(std::size_t i, std::uint64_t seen);  // thread of member i >= 1
  void RunMember(std::size_t i);

  std::string name_;
  RaceMode mode_;
  std::vector<Member> members_;
  std::vector<std::thread> threads_;  // members 1..k-1
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  std::uint64_t generation_ = 0;
  int running_ = 0;
  bool shutdown_ = false;
  const Pose* target_ = nullptr;
  VectorX start_;
  std::atomic<bool> stop_{false};
  std::atomic<int> order_{0};
  LinearisedStep step_;
  int winner_ = -1, restarts_ = 0;
};

// restart:<base> / race:<a>+<b>... -> the solver; nullptr if `name` has
// neither form. Throws InputError for an unknown base or member.
std::unique_ptr<IkSolver> CreateGlobalSolver(std::string_view name);

// The registered global solvers (rcmik/solvers/registry.cc's table).
std::unique_ptr<IkSolver> MakeHqpRestart();
std::unique_ptr<IkSolver> MakeNloptRestart();
std::unique_ptr<IkSolver> MakeCeresRestart();
std::unique_ptr<IkSolver> MakeRace();
std::unique_ptr<IkSolver> MakeRaceDistance();
std::unique_ptr<IkSolver> MakeRaceManipulability();

// Restarts of the last Solve of a restart or race solver; 0 for any other.
int LastRestarts(const IkSolver& solver);

}  // namespace rcmik
