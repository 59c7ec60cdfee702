#include "rcmik/solvers/global/global_solvers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "rcmik/kinematics/input_error.h"
#include "rcmik/solvers/registry.h"

namespace rcmik {
namespace {

// How an attempt's answer ranks, smaller first: 0 converged; 1 within every
// tolerance without converging (a fallback, or an attempt whose budget ended
// its optimisation of the objective there: ceres_restart had thrown away
// such an attempt from the seed for a restart's fallback 4 rad away, at m
// 0.30 instead of 0.55; a helper's sweep); 2 no answer. `solver` ran the
// attempt; its evaluation is at the attempt's q (Solve's re-verification).
constexpr int kNoAnswer = 2;
int AnswerRank(const SolveResult& r, const IkSolver& solver) {
  if (r.status == SolveStatus::kConverged) return 0;
  if (r.status == SolveStatus::kFallback || solver.evaluation().Converged()) return 1;
  return kNoAnswer;
}

// Whether an answer (rank, key) beats the best so far: in speed mode the
// rank first, then the key (the finishing order); in the distance and
// manipulability modes the mode's score first, since every answer meets
// the tolerances (under race_distance a restoration point 0.4 rad from the
// seed had lost to a converged answer 4.7 rad away, a helper's sweep), the
// rank on a tie.
bool Better(RaceMode mode, int rank, double key, int best_rank, double best_key) {
  if (mode == RaceMode::kSpeed || key == best_key) {
    return rank < best_rank || (rank == best_rank && key < best_key);
  }
  return key < best_key;
}

// The message of an answer of rank 1.
const char* WithinTolerancesMessage(SolveStatus status) {
  return status == SolveStatus::kFallback
             ? "the best answer is an NLP backend's restoration point"
             : "the best answer meets every tolerance but its attempt ended before it "
               "converged (the objective was not optimised to the end)";
}

// How far an unconverged answer is from the tolerances, from the solver's
// last evaluation (Solve re-verifies its q there by FK).
Shortfall Merit(const IkSolver& solver) { return solver.evaluation().shortfall(); }
constexpr Shortfall kNoMerit{std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};

// Smaller is better, among answers that were found.
double Score(RaceMode mode, const SolveResult& r, const VectorX& seed) {
  switch (mode) {
    case RaceMode::kSpeed:
      return 0.0;
    case RaceMode::kDistance:
      return (r.q - seed).squaredNorm();
    case RaceMode::kManipulability:
      return -r.manipulability;
  }
  return 0.0;
}

std::string_view ModeSuffix(RaceMode mode) {
  switch (mode) {
    case RaceMode::kSpeed:
      return "";
    case RaceMode::kDistance:
      return "(distance)";
    case RaceMode::kManipulability:
      return "(manipulability)";
  }
  return "";
}

std::vector<std::string> DefaultMembers() {
  return std::vector<std::string>(std::begin(kRaceMembers), std::end(kRaceMembers));
}

}  // namespace

// ---------------------------------------------------------------- restarts

RestartSolver::RestartSolver(std::string_view base, RaceMode mode, std::uint32_t seed,
                             std::string_view name)
    : name_(name.empty() ? "restart:" + std::string(base) + std::string(ModeSuffix(mode))
                         : std::string(name)),
      base_(CreateSolver(base)),
      mode_(mode),
      seed_(seed),
      attempt_share_(base == "nlopt" || base == "ceres" || base == "ipopt" ? kAttemptShare : 1.0) {}

void RestartSolver::DoSetup() {
  const IkProblem& p = problem();
  SolverSettings attempt = settings();
  attempt.max_time_ms *= attempt_share_;  // one slow attempt cannot take the whole budget
  base_->Setup(p.model(), p.rcm(), attempt, given_stack());
  base_->ShareBudget(this, nullptr);
  initial_sampler_.emplace(p.model(), seed_);
  sampler_.emplace(*initial_sampler_);
  const int n = p.num_joints();
  seed_q_.setZero(n);
  start_.setZero(n);
  best_q_.setZero(n);
  dq_.setZero(n);
  attempt_.q.setZero(n);
  step_.Setup(evaluation());
}

StepStatus RestartSolver::DoStep(Eigen::Ref<VectorX> qdot) {
  return step_.Compute(evaluation(), qdot);
}

void RestartSolver::DoSolve(const Pose& X_BEd, SolveResult& result) {
  const bool has_rcm = problem().has_rcm();
  seed_q_ = result.q;
  start_ = result.q;
  *sampler_ = *initial_sampler_;  // same sizes: no allocation
  restarts_ = 0;
  result.iterations = 0;
  bool found = false;
  SolveStatus found_status = SolveStatus::kConverged;
  int found_rank = kNoAnswer;
  int solutions = 0;
  double best_score = std::numeric_limits<double>::infinity();
  Shortfall best_merit = kNoMerit;
  bool have_best = false;
  SolveStatus budget_status = SolveStatus::kTimeBudget;
  for (;;) {
    base_->CapIterations(max_iterations() - result.iterations);  // what the attempts left
    base_->Solve(X_BEd, start_, attempt_);
    result.iterations += std::max(attempt_.iterations, 1);
    result.limit_clamps += attempt_.limit_clamps;
    result.clock_cut |= attempt_.clock_cut;
    if (const int rank = AnswerRank(attempt_, *base_); rank < kNoAnswer) {
      const double score = Score(mode_, attempt_, seed_q_);
      const bool better = !found || Better(mode_, rank, score, found_rank, best_score);
      if (better) {
        best_q_ = attempt_.q;
        best_score = score;
        found_status = attempt_.status;
        found_rank = rank;
        found = true;
      }
      if (mode_ == RaceMode::kSpeed || ++solutions >= kMaxSolutions) break;
    } else if (!found) {
      const Shortfall merit = Merit(*base_);
      if (!have_best || merit < best_merit) {
        best_q_ = attempt_.q;
        best_merit = merit;
        have_best = true;
      }
    }
    if (mode_ != RaceMode::kSpeed && found && restarts_ + 1 >= kMaxAttempts) break;
    if (TimeBudgetExceeded()) {
      budget_status = SolveStatus::kTimeBudget;
      result.clock_cut = true;  // the clock ended the restarts
      break;
    }
    if (result.iterations >= max_iterations()) {
      budget_status = SolveStatus::kMaxIterations;
      break;
    }
    sampler_->Next(start_);
    if (has_rcm) ProjectOntoRcm(X_BEd);
    ++restarts_;
  }
  result.q = best_q_;
  if (found) {
    result.status = found_status;
    result.message = found_rank == 0 ? "" : WithinTolerancesMessage(found_status);
  } else {
    result.status = budget_status;
    result.message = budget_status == SolveStatus::kTimeBudget
                         ? "no restart converged within max_time_ms; the closest attempt returned"
                         : "no restart converged within max_iterations; the closest attempt "
                           "returned";
  }
}

void RestartSolver::ProjectOntoRcm(const Pose& X_BEd) {
  IkEvaluation& p = mutable_evaluation();
  const Model& model = p.model();
  const double goal = 0.1 * settings().rcm_error_max;
  for (int k = 0; k < kProjectionSteps; ++k) {
    p.Evaluate(start_, X_BEd);
    if (!p.rcm_valid() || p.rcm_error() < goal) return;
    const Matrix3X& J = p.rcm_state().J_rcm;
    const Eigen::Matrix3d gram = J * J.transpose() + 1e-9 * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d y = gram.ldlt().solve(p.rcm_state().residual_B);
    dq_.noalias() = J.transpose() * y;
    if (!dq_.allFinite()) return;
    start_ += dq_;
    start_ = start_.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
  }
}

// ---------------------------------------------------------------- racing

RaceSolver::RaceSolver(std::string name, const std::vector<std::string>& bases, RaceMode mode,
                       std::uint32_t seed)
    : name_(std::move(name)), mode_(mode) {
  if (bases.size() < 2) {
    throw InputError("solver '" + name_ +
                     "': a race needs at least two members, joined by '+' (race:<a>+<b>[+...])");
  }
  int ipopt = 0;
  for (std::size_t i = 0; i < bases.size(); ++i) {
    if (bases[i].find("ipopt") != std::string::npos) ++ipopt;
    Member member;
    member.solver =
        std::make_unique<RestartSolver>(bases[i], mode, seed + static_cast<std::uint32_t>(i));
    members_.push_back(std::move(member));
  }
  if (ipopt > 1) {
    throw InputError("solver '" + name_ +
                     "': at most one member may be ipopt (its linear solver is not thread-safe)");
  }
}

RaceSolver::~RaceSolver() { StopThreads(); }

void RaceSolver::StopThreads() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  shutdown_ = false;
}

void RaceSolver::DoSetup() {
  StopThreads();
  const IkProblem& p = problem();
  const int n = p.num_joints();
  // A member that refuses the stack (its CheckStack, or its Setup: an NLP
  // with more equality rows than joints) sits out; if every one does, the
  // race is refused with their objections.
  std::string objections;
  bool any_racing = false;
  for (Member& m : members_) {
    m.result.q.setZero(n);
    m.result.status = SolveStatus::kNumericalError;  // a member that sits out finds nothing
    m.racing = false;
    if (given_stack()) {
      if (std::string why = m.solver->CheckStack(*given_stack()); !why.empty()) {
        objections += (objections.empty() ? "" : "; ") + why;
        continue;
      }
    }
    try {
      m.solver->Setup(p.model(), p.rcm(), settings(), given_stack());
    } catch (const InputError& e) {
      objections += (objections.empty() ? "" : "; ") + std::string(e.what());
      continue;
    }
    m.solver->ShareBudget(this, &stop_);
    m.racing = any_racing = true;
  }
  if (!any_racing) throw InputError("no member of " + name_ + " takes the stack: " + objections);
  start_.setZero(n);
  step_.Setup(evaluation());
  // The generation at creation: a Solve that starts before the thread runs
  // is still seen as new.
  const std::uint64_t generation = generation_;
  for (std::size_t i = 1; i < members_.size(); ++i) {
    threads_.emplace_back([this, i, generation] { Work(i, generation); });
  }
}

std::string RaceSolver::CheckStack(const Stack& stack) const {
  std::string objections;
  for (const Member& m : members_) {
    const std::string why = m.solver->CheckStack(stack);
    if (why.empty()) return {};
    objections += (objections.empty() ? "" : "; ") + why;
  }
  return "no member of " + name_ + " takes the stack: " + objections;
}

void RaceSolver::OnTrocar(const Vector3& p_trocar_B) {
  for (Member& m : members_) {
    if (m.racing) m.solver->SetTrocar(p_trocar_B);
  }
}

StepStatus RaceSolver::DoStep(Eigen::Ref<VectorX> qdot) {
  return step_.Compute(evaluation(), qdot);
}

void RaceSolver::RunMember(std::size_t i) {
  Member& m = members_[i];
  if (!m.racing) {
    m.rank = kNoAnswer;
    return;
  }
  m.solver->CapIterations(max_iterations());  // each member: the race's budget
  m.solver->Solve(*target_, start_, m.result);
  m.rank = AnswerRank(m.result, *m.solver);
  if (m.rank < kNoAnswer) {
    m.order = order_.fetch_add(1);
    if (mode_ == RaceMode::kSpeed) stop_.store(true, std::memory_order_relaxed);
  } else {
    m.order = std::numeric_limits<int>::max();
  }
}

void RaceSolver::Work(std::size_t i, std::uint64_t seen) {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return shutdown_ || generation_ != seen; });
      if (shutdown_) return;
      seen = generation_;
    }
    RunMember(i);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--running_ == 0) done_cv_.notify_one();
    }
  }
}

void RaceSolver::DoSolve(const Pose& X_BEd, SolveResult& result) {
  start_ = result.q;
  target_ = &X_BEd;
  stop_.store(false);
  order_.store(0);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    running_ = static_cast<int>(members_.size()) - 1;
  }
  start_cv_.notify_all();
  RunMember(0);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return running_ == 0; });
  }
  target_ = nullptr;

  // The winner: among the members that found an answer, the best by Better
  // (speed: a converged one before one within the tolerances, then the
  // first to finish; else the best score).
  int best = -1;
  double best_key = std::numeric_limits<double>::infinity();
  result.iterations = 0;
  result.limit_clamps = 0;
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const SolveResult& r = members_[i].result;
    result.iterations += r.iterations;
    result.limit_clamps += r.limit_clamps;
    const int rank = members_[i].rank;
    if (rank == kNoAnswer) continue;
    const double key = mode_ == RaceMode::kSpeed ? members_[i].order : Score(mode_, r, start_);
    if (best < 0) {
      best = static_cast<int>(i);
      best_key = key;
      continue;
    }
    if (Better(mode_, rank, key, members_[static_cast<std::size_t>(best)].rank, best_key)) {
      best = static_cast<int>(i);
      best_key = key;
    }
  }
  winner_ = best;
  if (best < 0) {
    // No answer: the closest member's point, with the budget that ended it.
    Shortfall best_merit = kNoMerit;
    best = -1;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      if (!members_[i].racing) continue;
      const Shortfall merit = Merit(*members_[i].solver);
      if (best < 0 || merit < best_merit) {
        best_merit = merit;
        best = static_cast<int>(i);
      }
    }
  }
  const Member& chosen = members_[static_cast<std::size_t>(best)];
  result.q = chosen.result.q;
  result.status = chosen.result.status;
  result.message = chosen.result.message;
  // Which member finishes first, and how far the others get, is the threads'
  // timing: a race is always decided by the clock.
  result.clock_cut = true;
  restarts_ = chosen.solver->restarts();
}

// ---------------------------------------------------------------- names

std::unique_ptr<IkSolver> CreateGlobalSolver(std::string_view name) {
  constexpr std::string_view kRestart = "restart:";
  constexpr std::string_view kRace = "race:";
  if (name.substr(0, kRestart.size()) == kRestart) {
    const std::string_view base = name.substr(kRestart.size());
    if (base.empty()) throw InputError("unknown solver 'restart:' (expected restart:<base>)");
    return std::make_unique<RestartSolver>(base);
  }
  if (name.substr(0, kRace.size()) == kRace) {
    std::vector<std::string> bases;
    std::string_view rest = name.substr(kRace.size());
    for (;;) {
      const std::size_t plus = rest.find('+');
      const std::string_view member = rest.substr(0, plus);
      if (member.empty()) {
        throw InputError("unknown solver '" + std::string(name) +
                         "' (expected race:<a>+<b>[+...], no empty member)");
      }
      bases.emplace_back(member);
      if (plus == std::string_view::npos) break;
      rest = rest.substr(plus + 1);
    }
    return std::make_unique<RaceSolver>(std::string(name), bases, RaceMode::kSpeed);
  }
  return nullptr;
}

std::unique_ptr<IkSolver> MakeHqpRestart() {
  return std::make_unique<RestartSolver>("hqp", RaceMode::kSpeed, JointSampler::kDefaultSeed,
                                         "hqp_restart");
}
std::unique_ptr<IkSolver> MakeNloptRestart() {
  return std::make_unique<RestartSolver>("nlopt", RaceMode::kSpeed, JointSampler::kDefaultSeed,
                                         "nlopt_restart");
}
std::unique_ptr<IkSolver> MakeCeresRestart() {
  return std::make_unique<RestartSolver>("ceres", RaceMode::kSpeed, JointSampler::kDefaultSeed,
                                         "ceres_restart");
}
std::unique_ptr<IkSolver> MakeRace() {
  return std::make_unique<RaceSolver>("race", DefaultMembers(), RaceMode::kSpeed);
}
std::unique_ptr<IkSolver> MakeRaceDistance() {
  return std::make_unique<RaceSolver>("race_distance", DefaultMembers(), RaceMode::kDistance);
}
std::unique_ptr<IkSolver> MakeRaceManipulability() {
  return std::make_unique<RaceSolver>("race_manipulability", DefaultMembers(),
                                      RaceMode::kManipulability);
}

int LastRestarts(const IkSolver& solver) {
  if (const auto* r = dynamic_cast<const RestartSolver*>(&solver)) return r->restarts();
  if (const auto* r = dynamic_cast<const RaceSolver*>(&solver)) return r->restarts();
  return 0;
}

}  // namespace rcmik
