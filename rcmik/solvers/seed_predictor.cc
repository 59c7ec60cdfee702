#include "rcmik/solvers/seed_predictor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rcmik {
namespace {

// The tasks a seed must extrapolate: those the convergence check holds.
bool MustBeMet(const StackTask& t) {
  return t.task->kind() == TaskKind::kEquality && t.blocks_convergence();
}

// The rows of the tasks that must be met, over the stack's levels.
int MustBeMetRows(const Stack& stack) {
  int rows = 0;
  for (const std::vector<StackTask>& level : stack.levels) {
    for (const StackTask& t : level) rows += MustBeMet(t) ? t.task->rows() : 0;
  }
  return rows;
}

}  // namespace

SeedPredictor::SeedPredictor(const IkProblem& problem)
    : evaluation_(problem),
      rows_(MustBeMetRows(problem.stack())),
      J_(MatrixX::Zero(rows_, problem.num_joints())),
      JJt_(MatrixX::Zero(rows_, rows_)),
      llt_(rows_),
      motion_(VectorX::Zero(problem.num_joints())),
      task_motion_(VectorX::Zero(rows_)) {}

void SeedPredictor::Predict(const Pose& X_BEd_k, const Eigen::Ref<const VectorX>& q_prev,
                            const Eigen::Ref<const VectorX>& q_k, Eigen::Ref<VectorX> seed) {
  seed = q_k;
  if (rows_ == 0) return;
  evaluation_.Evaluate(q_k, X_BEd_k, /*with_tasks=*/true, /*with_objectives=*/false);
  const Stack& stack = evaluation_.stack();
  int row = 0;
  for (int level = 0; level < stack.num_levels(); ++level) {
    for (int i = 0; i < static_cast<int>(stack.levels[level].size()); ++i) {
      const StackTask& t = stack.levels[level][i];
      if (!MustBeMet(t)) continue;
      const IkEvaluation::TaskRows& rows = evaluation_.level_rows(level, i);
      if (!rows.valid) return;
      J_.middleRows(row, t.task->rows()) = rows.jacobian;
      row += t.task->rows();
    }
  }
  JJt_.noalias() = J_.lazyProduct(J_.transpose());  // small: no blocked kernel
  const double mean_diagonal = JJt_.trace() / rows_;
  const double eps = kRelativeDamping * std::max(mean_diagonal, std::numeric_limits<double>::min());
  JJt_.diagonal().array() += eps;
  llt_.compute(JJt_);
  if (llt_.info() != Eigen::Success) return;
  motion_ = q_k - q_prev;
  task_motion_.noalias() = J_ * motion_;
  llt_.solveInPlace(task_motion_);
  motion_.noalias() = J_.transpose() * task_motion_;
  if (!motion_.allFinite()) return;
  const Model& model = evaluation_.model();
  seed = (q_k + motion_).cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());
}

}  // namespace rcmik
