// Device choice from a device list, without a GPU: real GPUs before CPU
// devices, an index or a name substring, and which mistakes are the user's
// (InputError: exit 2, pointing to `raytrace devices`) and which the
// machine's (FailureError: exit 1).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "context.h"
#include "error.h"

namespace rt::vk {
namespace {

DeviceInfo device(uint32_t index, const std::string& name, VkPhysicalDeviceType type, std::string unsuitable = "") {
    DeviceInfo d;
    d.index = index;
    d.name = name;
    d.type = type;
    d.unsuitableReason = std::move(unsuitable);
    return d;
}

const std::vector<DeviceInfo> kCpuThenGpu = {device(0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU),
                                             device(1, "AMD Radeon RX 7600", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU)};

// The message of the error `choose` throws, checking its kind.
template <class Expected>
std::string refusal(const std::vector<DeviceInfo>& devices, const std::string& preference) {
    try {
        size_t chosen = chooseDevice(devices, preference);
        ADD_FAILURE() << "chose device " << chosen << " for \"" << preference << "\"";
    } catch (const Expected& e) {
        return e.what();
    }
    return "";
}

TEST(DeviceChoice, AutomaticPrefersARealGpu) {
    EXPECT_EQ(chooseDevice(kCpuThenGpu, ""), 1u);
    EXPECT_EQ(chooseDevice({kCpuThenGpu[0]}, ""), 0u) << "a CPU device when it is the only one";
}

TEST(DeviceChoice, IndexOrCaseInsensitiveNameSubstring) {
    EXPECT_EQ(chooseDevice(kCpuThenGpu, "0"), 0u);
    EXPECT_EQ(chooseDevice(kCpuThenGpu, "LLVMPIPE"), 0u);
    EXPECT_EQ(chooseDevice(kCpuThenGpu, "radeon"), 1u);
}

TEST(DeviceChoice, APreferenceNothingMeetsIsTheUsersMistake) {
    EXPECT_EQ(refusal<InputError>(kCpuThenGpu, "nvidia"),
              "no device matches \"nvidia\"; available: llvmpipe (LLVM 15.0.6, 256 bits), AMD Radeon RX 7600 "
              "(see `raytrace devices`)");
    EXPECT_EQ(refusal<InputError>(kCpuThenGpu, "2"),
              "device index 2 out of range: 2 device(s) found (see `raytrace devices`)");
    std::vector<DeviceInfo> noQueue = {device(0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU, "no compute queue")};
    EXPECT_EQ(refusal<InputError>(noQueue, "llvm"),
              "device 0 (llvmpipe) cannot be used: no compute queue (see `raytrace devices`)");
}

TEST(DeviceChoice, NoDeviceOrNoneUsableIsAFailure) {
    EXPECT_EQ(refusal<FailureError>({}, ""),
              "no Vulkan device found (install mesa-vulkan-drivers for the lavapipe CPU device)");
    EXPECT_EQ(refusal<FailureError>({}, "llvm"),
              "no Vulkan device found (install mesa-vulkan-drivers for the lavapipe CPU device)")
        << "no device at all is a missing driver even with a preference";
    std::vector<DeviceInfo> old = {device(0, "old GPU", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, "Vulkan 1.0.0 < 1.1")};
    EXPECT_EQ(refusal<FailureError>(old, ""), "no usable Vulkan device: old GPU: Vulkan 1.0.0 < 1.1");
}

}  // namespace
}  // namespace rt::vk
