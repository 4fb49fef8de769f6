#include "mrmp/core/termination.h"

#include <cmath>
#include <cstdlib>

namespace mrmp {

double Termination::time_scale() {
  static const double scale = [] {
    const char* v = std::getenv("MRMP_TEST_TIME_SCALE");
    if (v == nullptr) return 1.0;
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    return (end != v && std::isfinite(s) && s > 0) ? s : 1.0;
  }();
  return scale;
}

}  // namespace mrmp
