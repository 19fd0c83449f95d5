#include "context.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#if RT_SANITIZE
#include <dlfcn.h>
#endif

#include "check.h"

namespace rt::vk {
namespace {

std::atomic<uint32_t> gValidationMessages{0};

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void*) {
    if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        ++gValidationMessages;
        std::fprintf(stderr, "vulkan validation: %s\n", data->pMessage);
    }
    return VK_FALSE;
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::string(l.layerName) == name; });
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
    return std::any_of(extensions.begin(), extensions.end(),
                       [&](const VkExtensionProperties& e) { return std::string(e.extensionName) == name; });
}

bool isRealGpu(VkPhysicalDeviceType type) {
    return type == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU || type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ||
           type == VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU;
}

}  // namespace

uint32_t validationMessageCount() { return gValidationMessages.load(); }

const char* deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

std::string driverVersionString(const DeviceInfo& d) {
    const uint32_t v = d.driverVersion;
    if (d.driverId == VK_DRIVER_ID_NVIDIA_PROPRIETARY)
        return std::to_string(v >> 22) + "." + std::to_string((v >> 14) & 0xff) + "." +
               std::to_string((v >> 6) & 0xff) + "." + std::to_string(v & 0x3f);
    // Mesa's drivers report their own version in driverInfo ("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"),
    // and lavapipe's driverVersion is a constant.
    if (d.driverInfo.rfind("Mesa ", 0) == 0) {
        const std::string rest = d.driverInfo.substr(5);
        return rest.substr(0, rest.find_first_not_of("0123456789."));
    }
    return std::to_string(v);
}

std::string versionString(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

size_t chooseDevice(const std::vector<DeviceInfo>& devices, const std::string& preference) {
    if (devices.empty())
        throw FailureError("no Vulkan device found (install mesa-vulkan-drivers for the lavapipe CPU device)");
    // A preference the devices cannot meet: the user's to change, with the list to choose from.
    auto refuse = [](const std::string& reason) {
        const char* seeDevices = " (see `raytrace devices`)";
        throw InputError(reason.find("raytrace devices") == std::string::npos ? reason + seeDevices : reason);
    };
    auto usable = [&](size_t i) {
        if (!devices[i].unsuitableReason.empty())
            refuse("device " + std::to_string(i) + " (" + devices[i].name + ") cannot be used: " +
                   devices[i].unsuitableReason);
        return i;
    };
    if (!preference.empty() && std::all_of(preference.begin(), preference.end(), ::isdigit)) {
        size_t index = std::stoul(preference);
        if (index >= devices.size())
            refuse("device index " + preference + " out of range: " + std::to_string(devices.size()) +
                   " device(s) found (see `raytrace devices`)");
        return usable(index);
    }
    if (!preference.empty()) {
        for (size_t i = 0; i < devices.size(); ++i)
            if (lower(devices[i].name).find(lower(preference)) != std::string::npos) return usable(i);
        std::string names;
        for (const DeviceInfo& d : devices) names += (names.empty() ? "" : ", ") + d.name;
        refuse("no device matches \"" + preference + "\"; available: " + names);
    }
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i < devices.size(); ++i)
            if (devices[i].unsuitableReason.empty() && (pass == 1 || isRealGpu(devices[i].type))) return i;
    throw FailureError("no usable Vulkan device: " + devices[0].name + ": " + devices[0].unsuitableReason);
}

VkInstance createInstance(bool validation, VkDebugUtilsMessengerEXT* messenger) {
#if RT_SANITIZE
    // Sanitizer builds only: keep lavapipe mapped after the loader unloads it,
    // so LeakSanitizer names it in the stacks of the driver's own leaks (its JIT
    // leaks a module's allocations when a process compiles some kernels; see
    // .ci/lsan.supp) instead of "<unknown module>". Here, where every path that
    // loads the driver passes (render, devices, the tests' own contexts).
    // No-op where it is absent.
    dlopen("libvulkan_lvp.so", RTLD_NOW | RTLD_NODELETE);
#endif
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "raytrace";
    app.apiVersion = VK_API_VERSION_1_1;
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    if (validation) {
        if (!hasLayer("VK_LAYER_KHRONOS_validation"))
            throw FailureError(
                "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                "(apt-get install vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    RT_VK_CHECK(vkCreateInstance(&info, nullptr, &instance));
    if (validation && messenger) {
        VkDebugUtilsMessengerCreateInfoEXT m{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        m.pfnUserCallback = onValidationMessage;
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        if (!create) {
            vkDestroyInstance(instance, nullptr);
            throw FailureError("vkCreateDebugUtilsMessengerEXT is unavailable");
        }
        RT_VK_CHECK(create(instance, &m, nullptr, messenger));
    }
    return instance;
}

std::vector<DeviceInfo> listDevices(VkInstance instance) {
    uint32_t count = 0;
    RT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> handles(count);
    RT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, handles.data()));
    std::vector<DeviceInfo> devices;
    for (uint32_t i = 0; i < count; ++i) {
        VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
        VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
        subgroup.pNext = &driver;
        VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        props.pNext = &subgroup;
        vkGetPhysicalDeviceProperties2(handles[i], &props);
        VkPhysicalDeviceFeatures features{};
        vkGetPhysicalDeviceFeatures(handles[i], &features);

        DeviceInfo d;
        d.index = i;
        d.name = props.properties.deviceName;
        d.type = props.properties.deviceType;
        d.driver = std::string(driver.driverName) + " " + driver.driverInfo;
        d.driverId = driver.driverID;
        d.driverName = driver.driverName;
        d.driverInfo = driver.driverInfo;
        d.driverVersion = props.properties.driverVersion;
        d.subgroupSize = subgroup.subgroupSize;
        d.hasRayQuery = hasDeviceExtension(handles[i], VK_KHR_RAY_QUERY_EXTENSION_NAME);
        d.apiVersion = props.properties.apiVersion;
        d.hasFloat64 = features.shaderFloat64 == VK_TRUE;
        d.hasSubgroupArithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                                  (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
        uint32_t familyCount = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &familyCount, nullptr);
        std::vector<VkQueueFamilyProperties> families(familyCount);
        vkGetPhysicalDeviceQueueFamilyProperties(handles[i], &familyCount, families.data());
        for (const VkQueueFamilyProperties& f : families)
            d.hasComputeQueue = d.hasComputeQueue || (f.queueFlags & VK_QUEUE_COMPUTE_BIT);
        if (d.apiVersion < VK_API_VERSION_1_1)
            d.unsuitableReason = "Vulkan " + versionString(d.apiVersion) + " < 1.1";
        else if (!d.hasComputeQueue)
            d.unsuitableReason = "no compute queue";
        else if (!d.hasSubgroupArithmetic)
            d.unsuitableReason = "no subgroup arithmetic in compute shaders";
        devices.push_back(d);
    }
    return devices;
}

Context createContext(const ContextOptions& options, const std::function<void()>& onDeviceChosen) {
    Context ctx;
    ctx.instance = createInstance(options.validation, &ctx.messenger);
    try {
        std::vector<DeviceInfo> devices = listDevices(ctx.instance);
        const size_t chosen = chooseDevice(devices, options.devicePreference);
        if (onDeviceChosen) onDeviceChosen();
        ctx.info = devices[chosen];

        uint32_t count = 0;
        RT_VK_CHECK(vkEnumeratePhysicalDevices(ctx.instance, &count, nullptr));
        std::vector<VkPhysicalDevice> handles(count);
        RT_VK_CHECK(vkEnumeratePhysicalDevices(ctx.instance, &count, handles.data()));
        ctx.physicalDevice = handles[chosen];
        vkGetPhysicalDeviceProperties(ctx.physicalDevice, &ctx.properties);
        vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice, &ctx.memoryProperties);

        uint32_t familyCount = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, nullptr);
        std::vector<VkQueueFamilyProperties> families(familyCount);
        vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &familyCount, families.data());
        for (uint32_t f = 0; f < familyCount; ++f)
            if (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) {
                ctx.queueFamily = f;
                ctx.timestampValidBits = families[f].timestampValidBits;
                break;
            }

        float priority = 1.0f;
        VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        queueInfo.queueFamilyIndex = ctx.queueFamily;
        queueInfo.queueCount = 1;
        queueInfo.pQueuePriorities = &priority;
        VkPhysicalDeviceFeatures features{};
        features.shaderFloat64 = ctx.info.hasFloat64 ? VK_TRUE : VK_FALSE;
        ctx.float64Enabled = ctx.info.hasFloat64;
        VkDeviceCreateInfo deviceInfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        deviceInfo.queueCreateInfoCount = 1;
        deviceInfo.pQueueCreateInfos = &queueInfo;
        deviceInfo.pEnabledFeatures = &features;
        RT_VK_CHECK(vkCreateDevice(ctx.physicalDevice, &deviceInfo, nullptr, &ctx.device));
        vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
    } catch (...) {
        destroyContext(ctx);
        throw;
    }
    return ctx;
}

PendingContext::PendingContext(ContextOptions options)
    : chosen_(choice_.get_future()),
      context_(std::async(std::launch::async, [this, options = std::move(options)] {
          auto start = std::chrono::steady_clock::now();
          bool told = false;
          auto tell = [&](std::exception_ptr refusal) {
              if (told) return;
              told = true;
              refusal ? choice_.set_exception(refusal) : choice_.set_value();
          };
          try {
              Context ctx = createContext(options, [&] { tell(nullptr); });
              seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              return ctx;
          } catch (const InputError&) {
              tell(std::current_exception());
              throw;
          } catch (...) {
              tell(nullptr);  // not the preference's fault: reported by get(), at its place in the order
              throw;
          }
      })) {}

PendingContext::~PendingContext() {
    try {
        destroy();
    } catch (...) {
        // Creation failed and nobody asked why: the caller already failed for another reason.
    }
}

void PendingContext::waitForDeviceChoice() { chosen_.get(); }

const Context& PendingContext::get() {
    if (!ready_) ready_ = context_.get();
    return *ready_;
}

void PendingContext::destroy() {
    if (!ready_ && context_.valid()) ready_ = context_.get();
    if (ready_) destroyContext(*ready_);
    ready_.reset();
}

void destroyContext(Context& ctx) {
    if (ctx.device) vkDestroyDevice(ctx.device, nullptr);
    if (ctx.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(ctx.instance, ctx.messenger, nullptr);
    }
    if (ctx.instance) vkDestroyInstance(ctx.instance, nullptr);
    ctx = Context{};
}

DeviceLimits deviceLimits(const Context& ctx) {
    VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &maintenance3;
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice, &props);
    DeviceLimits limits;
    limits.maxStorageBufferRange = ctx.properties.limits.maxStorageBufferRange;
    limits.maxUniformBufferRange = ctx.properties.limits.maxUniformBufferRange;
    limits.maxTexelBufferElements = ctx.properties.limits.maxTexelBufferElements;
    limits.maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
    limits.hostVisibleHeapBytes = largestHostVisibleHeap(ctx.memoryProperties);
    return limits;
}

uint64_t largestHostVisibleHeap(const VkPhysicalDeviceMemoryProperties& memory) {
    uint64_t largest = 0;
    for (uint32_t t = 0; t < memory.memoryTypeCount; ++t)
        if (memory.memoryTypes[t].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)
            largest = std::max<uint64_t>(largest, memory.memoryHeaps[memory.memoryTypes[t].heapIndex].size);
    return largest;
}

}  // namespace rt::vk
