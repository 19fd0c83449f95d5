// Instance (no surface), physical device choice and the logical device with
// one compute queue. Device choice is a pure function of the device list, so
// it is tested without a GPU.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "buffer_plan.h"

namespace rt::vk {

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::string driver;  // driver name and info, e.g. "llvmpipe Mesa 22.3.6 (LLVM 15.0.6)"
    VkDriverId driverId = VkDriverId(0);
    std::string driverName;     // e.g. "llvmpipe"
    std::string driverInfo;     // e.g. "Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"
    uint32_t driverVersion = 0;  // VkPhysicalDeviceProperties::driverVersion, encoded as the vendor chooses
    uint32_t apiVersion = 0;
    bool hasComputeQueue = false;
    bool hasFloat64 = false;
    bool hasSubgroupArithmetic = false;
    uint32_t subgroupSize = 0;  // lanes per subgroup: 8 on llvmpipe with AVX2, 16 with AVX-512
    bool hasRayQuery = false;   // VK_KHR_ray_query (a real GPU's ray-tracing hardware; unused here)
    // Loop iterations one invocation may run before the device ends its loops
    // silently (UINT64_MAX: no limit), once loopIterationLimit (driver_facts.h)
    // has measured them on a created device: a kernel compile (~10 ms on
    // lavapipe), so only runs that need the fact pay for it.
    mutable std::optional<uint64_t> maxLoopIterations;
    // Empty when the renderer can use the device, else why not.
    std::string unsuitableReason;
};

const char* deviceTypeName(VkPhysicalDeviceType type);
std::string versionString(uint32_t apiVersion);

// Picks a device: `preference` empty = the first suitable device, real GPUs
// before CPU devices; all digits = that index; otherwise a case-insensitive
// name substring. Returns the index into `devices`. A preference that matches
// no usable device is the user's mistake: InputError, pointing to `raytrace
// devices`. No device at all, or none usable, is a missing or unfit driver:
// FailureError.
size_t chooseDevice(const std::vector<DeviceInfo>& devices, const std::string& preference);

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

// The driver's own version where its encoding is known (Mesa: "25.0.7", read
// from driverInfo; NVIDIA: its 10.8.8.6-bit driverVersion), else the raw number.
std::string driverVersionString(const DeviceInfo& device);

VkInstance createInstance(bool validation, VkDebugUtilsMessengerEXT* messenger);
std::vector<DeviceInfo> listDevices(VkInstance instance);

// Throws VulkanError for API failures and chooseDevice's errors when no
// device fits. onDeviceChosen, if set, runs once the device is chosen and
// before the logical device is created.
Context createContext(const ContextOptions& options, const std::function<void()>& onDeviceChosen = {});
void destroyContext(Context& context);

// createContext on a background thread, started at construction, so that
// device creation overlaps the caller's own work (loading the scene). The
// context belongs to this object and is destroyed with it (or by destroy()).
class PendingContext {
public:
    explicit PendingContext(ContextOptions options);
    ~PendingContext();
    PendingContext(const PendingContext&) = delete;
    PendingContext& operator=(const PendingContext&) = delete;
    // Waits until the device is chosen and rethrows chooseDevice's InputError
    // (a preference no device matches); every other failure waits for get().
    void waitForDeviceChoice();
    // Waits for the context; rethrows whatever creating it threw.
    const Context& get();
    // Destroys the context now, e.g. before counting validation messages.
    void destroy();
    // How long createContext itself took on its thread (valid after get()).
    double creationSeconds() const { return seconds_; }

private:
    std::promise<void> choice_;
    std::future<void> chosen_;
    std::future<Context> context_;
    std::optional<Context> ready_;
    double seconds_ = 0;
};

// Validation messages (errors and warnings) reported since start-up.
uint32_t validationMessageCount();

// What the plan is checked against, from the device's properties.
DeviceLimits deviceLimits(const Context& ctx);
uint64_t largestHostVisibleHeap(const VkPhysicalDeviceMemoryProperties& memory);

}  // namespace rt::vk
