// The suite's one output table: a row per (method, case, difficulty) point,
// collected by every test and written once when the test program ends, to
// $RT_STABILITY_CSV or the build tree's stability.csv.
#pragma once

#include <cstddef>
#include <string>

namespace rt::stability {

struct SweepRow {
    std::string method;      // e.g. "watertight", "wachter-binder"
    std::string caseName;    // e.g. "mesh-crack/uv-sphere", "spawn-acne/sphere/shadow"
    std::string difficulty;  // the swept variable as "name=value"
    size_t rays = 0;         // rays scored (indeterminate rays excluded)
    size_t failures = 0;
    double medianRelError = 0;  // of t (or of the offset distance); 0 when not measured
    double maxRelError = 0;
    size_t excluded = 0;  // rays the oracle could not decide, within rounding of the inputs
};

void record(const SweepRow& row);

double failureRate(const SweepRow& row);

}  // namespace rt::stability
