// Names of the numerical-method enums in scene.h, as written in scene files and
// on the command line. methods.cpp holds one table per enum, the only place the
// spellings live; the loader and the CLI both go through these functions.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene.h"

namespace rt {

std::optional<TriangleMethod> parseTriangleMethod(std::string_view name);
std::optional<SphereMethod> parseSphereMethod(std::string_view name);
std::optional<CylinderMethod> parseCylinderMethod(std::string_view name);
std::optional<OffsetMethod> parseOffsetMethod(std::string_view name);
std::optional<Precision> parsePrecision(std::string_view name);

std::string_view toString(TriangleMethod method);
std::string_view toString(SphereMethod method);
std::string_view toString(CylinderMethod method);
std::string_view toString(OffsetMethod method);
std::string_view toString(Precision precision);

// Every valid name, in table order (baseline first), for messages and CLI choices.
std::vector<std::string> triangleMethodNames();
std::vector<std::string> sphereMethodNames();
std::vector<std::string> cylinderMethodNames();
std::vector<std::string> offsetMethodNames();
std::vector<std::string> precisionNames();

}  // namespace rt
