#include "rcmik/tasks/task.h"

#include <algorithm>
#include <string>

#include "rcmik/kinematics/input_error.h"

namespace rcmik {

double Task::Error(const TaskWorkspace& /*workspace*/,
                   const Eigen::Ref<const VectorX>& value) const {
  switch (kind()) {
    case TaskKind::kEquality:
      return value.norm();
    case TaskKind::kInequality:
      return value.size() == 0 ? 0.0 : std::max(0.0, -value.minCoeff());
    case TaskKind::kObjective:
      return 0.0;
  }
  return 0.0;
}

int TaskFrame(const Model& model, std::string_view task, std::string_view link) {
  const int frame = model.FindFrame(link);
  if (frame < 0) {
    throw InputError(std::string(task) + ": link '" + std::string(link) + "' is not on the chain " +
                     model.base_link() + " -> " + model.tip_link());
  }
  return frame;
}

}  // namespace rcmik
