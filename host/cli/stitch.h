// `raytrace stitch`: the bands of a render farm (--tile i/n or --region
// renders to float32 .exr, each carrying its band identity) assembled into
// the whole image and written by the render's own writers, so the files are
// the ones a whole render writes, AOVs included. Bands that do not belong
// together (another scene, size or options, other AOVs), overlap or leave
// pixels uncovered are refused (InputError naming the bands) before anything
// is written.
#pragma once

#include "cli_options.h"

namespace rt {

void runStitch(const StitchArgs& args);

}  // namespace rt
