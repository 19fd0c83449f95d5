// Runs the spawn kernel (tests/kernels/spawn_test.comp) on a batch of queries.
#pragma once

#include <vector>

#include "test_layout.h"

namespace rt::stability {

std::vector<gpu::SpawnResult> runSpawnQueries(const std::vector<gpu::SpawnQuery>& queries);

}  // namespace rt::stability
