#include <gtest/gtest.h>

#include "methods.h"

namespace rt {
namespace {

// Every listed name parses to a value whose name is that same name.
template <class Enum>
void expectRoundTrip(const std::vector<std::string>& names, std::optional<Enum> (*parse)(std::string_view)) {
    for (const std::string& name : names) {
        const std::optional<Enum> value = parse(name);
        ASSERT_TRUE(value.has_value()) << name;
        EXPECT_EQ(toString(*value), name);
    }
}

TEST(Methods, EveryNameRoundTrips) {
    expectRoundTrip(triangleMethodNames(), parseTriangleMethod);
    expectRoundTrip(sphereMethodNames(), parseSphereMethod);
    expectRoundTrip(cylinderMethodNames(), parseCylinderMethod);
    expectRoundTrip(offsetMethodNames(), parseOffsetMethod);
    expectRoundTrip(precisionNames(), parsePrecision);
}

TEST(Methods, NamesMatchTheFileFormat) {
    EXPECT_EQ(triangleMethodNames(), (std::vector<std::string>{"cramer", "moller-trumbore", "watertight"}));
    EXPECT_EQ(sphereMethodNames(), (std::vector<std::string>{"naive", "stable"}));
    EXPECT_EQ(cylinderMethodNames(), (std::vector<std::string>{"basic", "robust"}));
    EXPECT_EQ(offsetMethodNames(),
              (std::vector<std::string>{"fixed", "normal", "scaled", "wachter-binder", "error-bounds"}));
    EXPECT_EQ(precisionNames(), (std::vector<std::string>{"float32", "float64"}));
}

TEST(Methods, EachNameSelectsItsOwnEnumerator) {
    EXPECT_EQ(parseTriangleMethod("cramer"), TriangleMethod::Cramer);
    EXPECT_EQ(parseTriangleMethod("moller-trumbore"), TriangleMethod::MollerTrumbore);
    EXPECT_EQ(parseTriangleMethod("watertight"), TriangleMethod::Watertight);
    EXPECT_EQ(parseSphereMethod("naive"), SphereMethod::Naive);
    EXPECT_EQ(parseSphereMethod("stable"), SphereMethod::Stable);
    EXPECT_EQ(parseCylinderMethod("basic"), CylinderMethod::Basic);
    EXPECT_EQ(parseCylinderMethod("robust"), CylinderMethod::Robust);
    EXPECT_EQ(parseOffsetMethod("fixed"), OffsetMethod::Fixed);
    EXPECT_EQ(parseOffsetMethod("normal"), OffsetMethod::Normal);
    EXPECT_EQ(parseOffsetMethod("scaled"), OffsetMethod::Scaled);
    EXPECT_EQ(parseOffsetMethod("wachter-binder"), OffsetMethod::WachterBinder);
    EXPECT_EQ(parsePrecision("float32"), Precision::Float32);
    EXPECT_EQ(parsePrecision("float64"), Precision::Float64);
}

TEST(Methods, RejectsUnknownAndNearMissNames) {
    EXPECT_FALSE(parseTriangleMethod("moller").has_value());
    EXPECT_FALSE(parseTriangleMethod("Watertight").has_value());  // names are case-sensitive
    EXPECT_FALSE(parseSphereMethod("").has_value());
    EXPECT_FALSE(parseCylinderMethod("robust ").has_value());
    EXPECT_FALSE(parseOffsetMethod("wachter_binder").has_value());
    EXPECT_FALSE(parsePrecision("float16").has_value());
}

}  // namespace
}  // namespace rt
