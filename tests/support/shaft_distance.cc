#include "tests/support/shaft_distance.h"

#include <algorithm>

#include "rcmik/kinematics/data.h"

namespace rcmik::testing {

double TrocarToShaftSegment(const Model& model, const RcmGeometry& rcm,
                            const Eigen::Ref<const VectorX>& q) {
  Data data(model);
  ForwardKinematics(model, data, q);
  const Vector3 a = data.X_BF[static_cast<std::size_t>(rcm.pre_frame)].translation();
  const Vector3 b = data.X_BF[static_cast<std::size_t>(rcm.post_frame)].translation();
  const Vector3& t = rcm.p_trocar_B;
  const double along = std::clamp((t - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + along * (b - a) - t).norm();
}

}  // namespace rcmik::testing
