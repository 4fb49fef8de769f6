// Signatures that decide whether a stored roadmap still fits: the model's and
// the obstacles' (mrmp/core/signature.h), as stored in a snapshot's header.
#pragma once

#include "mrmp/core/signature.h"
#include "mrmp/store/snapshot.h"

namespace mrmp::store {

using mrmp::kSignatureAlgorithm;
using mrmp::model_signature;
using mrmp::obstacles_signature;
using mrmp::SignatureHasher;

Signatures signatures_of(const RobotModel& model, const Pose& mounting, double time_step,
                         const Workspace& workspace);
// Of prm's model, mounting, time step and workspace.
Signatures signatures_of(const Prm& prm);

}  // namespace mrmp::store
