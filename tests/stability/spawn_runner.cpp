#include "spawn_runner.h"

#include "gpu_test_env.h"
#include "stability_shaders.h"

namespace rt::stability {

std::vector<gpu::SpawnResult> runSpawnQueries(const std::vector<gpu::SpawnQuery>& queries) {
    return test::runQueryKernel<gpu::SpawnResult>(spirv::spawn_test_f32(), queries);
}

}  // namespace rt::stability
