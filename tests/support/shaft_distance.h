// The trocar's distance to the tool shaft at q, by forward kinematics and a
// projection clamped to the segment between the shaft frames, written here
// apart from ComputeRcm (rcmik/kinematics/rcm.h) so that tests can check the
// RCM error it reports.
#pragma once

#include "rcmik/kinematics/model.h"
#include "rcmik/kinematics/rcm.h"

namespace rcmik::testing {

double TrocarToShaftSegment(const Model& model, const RcmGeometry& rcm,
                            const Eigen::Ref<const VectorX>& q);

}  // namespace rcmik::testing
