// Vulkan results become exceptions that name the call and the result; the
// checks stay on in every build type.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "error.h"

namespace rt::vk {

class VulkanError : public FailureError {
public:
    VulkanError(const std::string& message, VkResult result) : FailureError(message), result_(result) {}
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

const char* resultName(VkResult result);

// Throws VulkanError("<call> failed: <RESULT> (<what it means>)").
void check(VkResult result, const char* call);

}  // namespace rt::vk

#define RT_VK_CHECK(call) ::rt::vk::check((call), #call)
