#include "sweep_score.h"

#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_env.h"
#include "sweep_stats.h"

namespace rt::stability {

SweepRow scoreHits(SweepRow row, const std::vector<gpu::TestResult>& results, const std::vector<RayTruth>& truth,
                   const std::function<bool(size_t i)>& sameHit) {
    std::vector<double> relErrors;
    for (size_t i = 0; i < truth.size(); ++i) {
        bool hit = test::isHit(results[i]);
        if (hit) {
            EXPECT_TRUE(std::isfinite(results[i].hit.x))
                << "non-finite t reported as a hit: " << row.method << ", " << row.caseName << ", " << row.difficulty;
        }
        if (!truth[i].decidable) {
            ++row.excluded;
            continue;
        }
        ++row.rays;
        row.failures += hit != truth[i].hit || (hit && sameHit && !sameHit(i));
        if (hit && truth[i].hit) relErrors.push_back(std::abs(double(results[i].hit.x) - truth[i].t) / truth[i].t);
    }
    row.medianRelError = median(relErrors);
    row.maxRelError = maximum(relErrors);
    return row;
}

}  // namespace rt::stability
