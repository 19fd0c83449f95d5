#include "sweep_size.h"

#include <cstdlib>
#include <string>

namespace rt::stability {

bool fullSweep() {
    const char* sweep = std::getenv("RT_STABILITY_SWEEP");
    return sweep && std::string(sweep) == "full";
}

size_t raysPerPoint(size_t ciRays) { return fullSweep() ? 10 * ciRays : ciRays; }

}  // namespace rt::stability
