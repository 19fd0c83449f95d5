#include "methods.h"

#include <span>

#include "error.h"

namespace rt {
namespace {

template <class Enum>
struct Named {
    Enum value;
    std::string_view name;
};

constexpr Named<TriangleMethod> kTriangleMethods[] = {
    {TriangleMethod::Cramer, "cramer"},
    {TriangleMethod::MollerTrumbore, "moller-trumbore"},
    {TriangleMethod::Watertight, "watertight"},
};
constexpr Named<SphereMethod> kSphereMethods[] = {
    {SphereMethod::Naive, "naive"},
    {SphereMethod::Stable, "stable"},
};
constexpr Named<CylinderMethod> kCylinderMethods[] = {
    {CylinderMethod::Basic, "basic"},
    {CylinderMethod::Robust, "robust"},
};
constexpr Named<OffsetMethod> kOffsetMethods[] = {
    {OffsetMethod::Fixed, "fixed"},
    {OffsetMethod::Normal, "normal"},
    {OffsetMethod::Scaled, "scaled"},
    {OffsetMethod::WachterBinder, "wachter-binder"},
    {OffsetMethod::ErrorBounds, "error-bounds"},
};
constexpr Named<Precision> kPrecisions[] = {
    {Precision::Float32, "float32"},
    {Precision::Float64, "float64"},
};

template <class Enum>
std::optional<Enum> lookupValue(std::span<const Named<Enum>> table, std::string_view name) {
    for (const auto& entry : table) {
        if (entry.name == name) return entry.value;
    }
    return std::nullopt;
}

// Every enumerator is in its table, so a miss means a value was cast from an
// unchecked integer: a bug in the caller, not bad input.
template <class Enum>
std::string_view lookupName(std::span<const Named<Enum>> table, Enum value) {
    for (const auto& entry : table) {
        if (entry.value == value) return entry.name;
    }
    throw BugError("toString: enum value missing from its name table");
}

template <class Enum>
std::vector<std::string> allNames(std::span<const Named<Enum>> table) {
    std::vector<std::string> names;
    for (const auto& entry : table) names.emplace_back(entry.name);
    return names;
}

}  // namespace

std::optional<TriangleMethod> parseTriangleMethod(std::string_view name) {
    return lookupValue<TriangleMethod>(kTriangleMethods, name);
}
std::optional<SphereMethod> parseSphereMethod(std::string_view name) {
    return lookupValue<SphereMethod>(kSphereMethods, name);
}
std::optional<CylinderMethod> parseCylinderMethod(std::string_view name) {
    return lookupValue<CylinderMethod>(kCylinderMethods, name);
}
std::optional<OffsetMethod> parseOffsetMethod(std::string_view name) {
    return lookupValue<OffsetMethod>(kOffsetMethods, name);
}
std::optional<Precision> parsePrecision(std::string_view name) {
    return lookupValue<Precision>(kPrecisions, name);
}

std::string_view toString(TriangleMethod method) {
    return lookupName<TriangleMethod>(kTriangleMethods, method);
}
std::string_view toString(SphereMethod method) {
    return lookupName<SphereMethod>(kSphereMethods, method);
}
std::string_view toString(CylinderMethod method) {
    return lookupName<CylinderMethod>(kCylinderMethods, method);
}
std::string_view toString(OffsetMethod method) {
    return lookupName<OffsetMethod>(kOffsetMethods, method);
}
std::string_view toString(Precision precision) {
    return lookupName<Precision>(kPrecisions, precision);
}

std::vector<std::string> triangleMethodNames() {
    return allNames<TriangleMethod>(kTriangleMethods);
}
std::vector<std::string> sphereMethodNames() {
    return allNames<SphereMethod>(kSphereMethods);
}
std::vector<std::string> cylinderMethodNames() {
    return allNames<CylinderMethod>(kCylinderMethods);
}
std::vector<std::string> offsetMethodNames() {
    return allNames<OffsetMethod>(kOffsetMethods);
}
std::vector<std::string> precisionNames() {
    return allNames<Precision>(kPrecisions);
}

}  // namespace rt
