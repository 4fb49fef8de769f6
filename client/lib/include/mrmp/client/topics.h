// Moved to common/dds (mrmp_dds); this forwarding header goes once
// server/src includes mrmp/dds/topics.h.
#pragma once
#include "mrmp/dds/topics.h"
