// Vulkan failures the renderer cannot provoke on lavapipe (device lost, out of
// memory, pipeline creation failure) still become VulkanError, which the CLI
// reports as "error: <call> failed: <RESULT>..." with exit 1; the result code
// survives so callers can tell them apart.
#include <gtest/gtest.h>

#include "check.h"

namespace rt::vk {
namespace {

struct Failure {
    VkResult result;
    const char* name;
    const char* advice;  // part of the meaning a user needs, or "" where the name says it
};

TEST(VulkanError, EveryRuntimeFailureNamesTheCallAndTheResult) {
    const Failure failures[] = {
        {VK_ERROR_DEVICE_LOST, "VK_ERROR_DEVICE_LOST", "the device was lost"},
        {VK_ERROR_OUT_OF_HOST_MEMORY, "VK_ERROR_OUT_OF_HOST_MEMORY", "smaller image"},
        {VK_ERROR_OUT_OF_DEVICE_MEMORY, "VK_ERROR_OUT_OF_DEVICE_MEMORY", "smaller image"},
        {VK_ERROR_INITIALIZATION_FAILED, "VK_ERROR_INITIALIZATION_FAILED", "failed to initialize"},
        {VK_ERROR_INCOMPATIBLE_DRIVER, "VK_ERROR_INCOMPATIBLE_DRIVER", "mesa-vulkan-drivers"},
        {VK_ERROR_INVALID_SHADER_NV, "VK_ERROR_INVALID_SHADER_NV", ""},
        {VK_ERROR_UNKNOWN, "VK_ERROR_UNKNOWN", ""},
        {VK_ERROR_OUT_OF_POOL_MEMORY, "VK_ERROR_OUT_OF_POOL_MEMORY", ""},
    };
    for (const Failure& f : failures) {
        try {
            check(f.result, "vkCreateComputePipelines(device, ...)");
            ADD_FAILURE() << f.name << " did not throw";
        } catch (const VulkanError& e) {
            const std::string what = e.what();
            EXPECT_EQ(e.result(), f.result);
            EXPECT_EQ(what.rfind("vkCreateComputePipelines(device, ...) failed: ", 0), 0u) << what;
            EXPECT_NE(what.find(f.name), std::string::npos) << what;
            EXPECT_NE(what.find(f.advice), std::string::npos) << what;
        }
    }
}

TEST(VulkanError, SuccessDoesNotThrow) { EXPECT_NO_THROW(check(VK_SUCCESS, "vkQueueSubmit")); }

}  // namespace
}  // namespace rt::vk
