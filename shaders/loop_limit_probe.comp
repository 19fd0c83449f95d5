#version 460
// How many loop iterations one invocation of this device runs. llvmpipe
// (Mesa 22.3, gallivm's LP_MAX_TGSI_LOOP_ITERATIONS) ends every loop of an
// invocation, silently, once their iterations together reach that limit
// (kLlvmpipeLoopIterations, host/pack/buffer_plan.h); Mesa 25.0
// runs them all. The host asks for one more than that limit and reads back
// how many ran (host/vk/driver_facts.cpp). The count comes from a push
// constant, so the compiler cannot fold the loop away.
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 1) in;
layout(push_constant) uniform ProbeBlock { uint iterations; };
layout(std430, binding = 0) writeonly buffer RanBlock { uint ran; };

void main() {
    uint n = 0;
    [[dont_unroll]] for (uint k = 0; k < iterations; ++k) ++n;
    ran = n;
}
