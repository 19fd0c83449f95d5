// Instance (no surface), physical device choice and the logical device with
// one compute queue. Device choice is a pure function of the device list, so
// it is tested without a GPU.
#pragma once

#include <cstdint>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace rt::vk {

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::string driver;  // driver name and info, e.g. "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"
    uint32_t apiVersion = 0;
    bool hasComputeQueue = false;
    bool hasFloat64 = false;
    bool hasSubgroupArithmetic = false;
    // Empty when the renderer can use the device, else why not.
    std::string unsuitableReason;
};

const char* deviceTypeName(VkPhysicalDeviceType type);
std::string versionString(uint32_t apiVersion);

// Picks a device: `preference` empty = the first suitable device, real GPUs
// before CPU devices; all digits = that index; otherwise a case-insensitive
// name substring. Returns the index into `devices`, or sets `reason`.
std::optional<size_t> chooseDevice(const std::vector<DeviceInfo>& devices,
                                   const std::string& preference, std::string& reason);

struct ContextOptions {
    std::string devicePreference;
    bool validation = false;  // enable VK_LAYER_KHRONOS_validation + debug messenger
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    DeviceInfo info;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memoryProperties{};
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    bool float64Enabled = false;
    uint32_t timestampValidBits = 0;
};

VkInstance createInstance(bool validation, VkDebugUtilsMessengerEXT* messenger);
std::vector<DeviceInfo> listDevices(VkInstance instance);

// Throws VulkanError for API failures and std::runtime_error when no device fits.
Context createContext(const ContextOptions& options);
void destroyContext(Context& context);

// createContext on a background thread, started at construction, so that
// device creation overlaps the caller's own work (loading the scene). get()
// waits and rethrows; a context never taken is destroyed with the object.
class PendingContext {
public:
    explicit PendingContext(ContextOptions options);
    ~PendingContext();
    PendingContext(const PendingContext&) = delete;
    PendingContext& operator=(const PendingContext&) = delete;
    Context get();
    // How long createContext itself took on its thread (valid after get()).
    double creationSeconds() const { return seconds_; }

private:
    std::future<Context> context_;
    double seconds_ = 0;
};

// Validation messages (errors and warnings) reported since start-up.
uint32_t validationMessageCount();

}  // namespace rt::vk
