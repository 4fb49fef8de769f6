// Moved to common/dds (mrmp_dds); this forwarding header goes once
// server/src includes mrmp/dds/dds.h.
#pragma once
#include "mrmp/dds/dds.h"
