#include "mrmp/store/signature.h"

namespace mrmp::store {

Signatures signatures_of(const RobotModel& model, const Pose& mounting, double time_step,
                         const Workspace& workspace) {
  return {model_signature(model, mounting, time_step), obstacles_signature(workspace)};
}

Signatures signatures_of(const Prm& prm) {
  const ValidityChecker& checker = prm.motion().checker();
  return signatures_of(prm.model(), checker.robot().base_pose(), prm.options().time_step,
                       checker.world().workspace());
}

}  // namespace mrmp::store
