#include "rcmik/solvers/registry.h"

#include "rcmik/config.h"
#include "rcmik/kinematics/input_error.h"
#include "rcmik/solvers/global/global_solvers.h"
#include "rcmik/solvers/hqp/hierarchical_qp_solver.h"
#include "rcmik/solvers/nsp/null_space_solver.h"
#if RCMIK_HAVE_CERES
#include "rcmik/solvers/nlp/ceres_solver.h"
#endif
#if RCMIK_HAVE_IPOPT
#include "rcmik/solvers/nlp/ipopt_solver.h"
#endif
#if RCMIK_HAVE_NLOPT
#include "rcmik/solvers/nlp/nlopt_solver.h"
#endif

namespace rcmik {
namespace {

struct Entry {
  const char* name;
  const char* description;
  std::unique_ptr<IkSolver> (*create)();
  bool wrapper = false;  // runs other registered solvers (rcmik/solvers/global/)
};

template <typename T>
std::unique_ptr<IkSolver> Make() {
  return std::make_unique<T>();
}

const Entry kSolvers[] = {
    {"hqp", "strict hierarchical QP (the paper): RCM > pose + manipulability",
     &HierarchicalQpSolver::TwoLevel},
    {"hqp3", "strict hierarchical QP, three levels: RCM > pose > manipulability",
     &HierarchicalQpSolver::ThreeLevel},
    {"wqp", "weighted single QP: every task in one QP, soft priorities",
     &HierarchicalQpSolver::Weighted},
    {"nsp", "null-space projection: damped task-priority pseudo-inverses, gradient projection",
     &Make<NullSpaceSolver>},
#if RCMIK_HAVE_NLOPT
    {"nlopt", "NLP per point: NLopt SLSQP, pose and RCM equality constraints, max m(q)",
     &Make<NloptSolver>},
#endif
#if RCMIK_HAVE_CERES
    {"ceres", "bounded nonlinear least squares per point: Ceres Levenberg-Marquardt",
     &Make<CeresSolver>},
#endif
#if RCMIK_HAVE_IPOPT
    {"ipopt", "NLP per point: Ipopt interior point, pose and RCM equalities, max m(q)",
     &Make<IpoptSolver>},
#endif
    {"hqp_restart", "hqp from the seed, then from seeded random restarts until converged",
     &MakeHqpRestart, true},
#if RCMIK_HAVE_NLOPT
    {"nlopt_restart", "nlopt from the seed, then from seeded random restarts until converged",
     &MakeNloptRestart, true},
#endif
#if RCMIK_HAVE_CERES
    {"ceres_restart", "ceres from the seed, then from seeded random restarts until converged",
     &MakeCeresRestart, true},
#endif
#if RCMIK_HAVE_CERES && RCMIK_HAVE_NLOPT
    {"race", "restart:ceres and restart:nlopt in two threads, the first converged answer",
     &MakeRace, true},
    {"race_distance", "race, the converged answer closest to the seed within the budget",
     &MakeRaceDistance, true},
    {"race_manipulability", "race, the converged answer of highest m(q) within the budget",
     &MakeRaceManipulability, true},
#endif
};

// Solvers of the optional backends this build lacks, for a clear error.
struct MissingEntry {
  const char* name;
  const char* option;
};
const MissingEntry kMissing[] = {
#if !RCMIK_HAVE_NLOPT
    {"nlopt", "RCMIK_WITH_NLOPT"},
    {"nlopt_restart", "RCMIK_WITH_NLOPT"},
#endif
#if !RCMIK_HAVE_CERES
    {"ceres", "RCMIK_WITH_CERES"},
    {"ceres_restart", "RCMIK_WITH_CERES"},
#endif
#if !RCMIK_HAVE_IPOPT
    {"ipopt", "RCMIK_WITH_IPOPT"},
#endif
#if !(RCMIK_HAVE_CERES && RCMIK_HAVE_NLOPT)
    {"race", "RCMIK_WITH_CERES and RCMIK_WITH_NLOPT"},
    {"race_distance", "RCMIK_WITH_CERES and RCMIK_WITH_NLOPT"},
    {"race_manipulability", "RCMIK_WITH_CERES and RCMIK_WITH_NLOPT"},
#endif
    {nullptr, nullptr},
};

}  // namespace

std::vector<std::string> SolverNames() {
  std::vector<std::string> names;
  for (const Entry& e : kSolvers) names.emplace_back(e.name);
  return names;
}

std::vector<std::string> BackendSolverNames() {
  std::vector<std::string> names;
  for (const Entry& e : kSolvers) {
    if (!e.wrapper) names.emplace_back(e.name);
  }
  return names;
}

bool SolverAvailable(std::string_view name) {
  for (const Entry& e : kSolvers) {
    if (name == e.name) return true;
  }
  return false;
}

std::string SolverDescription(std::string_view name) {
  for (const Entry& e : kSolvers) {
    if (name == e.name) return e.description;
  }
  return {};
}

std::unique_ptr<IkSolver> CreateSolver(std::string_view name) {
  if (auto global = CreateGlobalSolver(name)) return global;  // restart:<base>, race:<a>+<b>
  for (const Entry& e : kSolvers) {
    if (name == e.name) return e.create();
  }
  for (const MissingEntry* m = kMissing; m->name != nullptr; ++m) {
    if (name == m->name) {
      throw InputError("solver '" + std::string(name) +
                       "' is not in this build of rcmik (built with " + m->option + "=OFF)");
    }
  }
  std::string known;
  for (const Entry& e : kSolvers) known += std::string(known.empty() ? "" : ", ") + e.name;
  throw InputError("unknown solver '" + std::string(name) + "' (registered: " + known +
                   "; also restart:<base> and race:<a>+<b>[+...])");
}

}  // namespace rcmik
