// How many rays each sweep point gets: a bounded CI sweep by default, the full
// sweep when RT_STABILITY_SWEEP=full (tools/stability/run_full_sweep.sh).
#pragma once

#include <cstddef>

namespace rt::stability {

bool fullSweep();

// `ciRays` in CI, ten times as many in the full sweep.
size_t raysPerPoint(size_t ciRays);

}  // namespace rt::stability
