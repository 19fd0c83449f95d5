// Spelling of sweep values in the CSV, so the chart tool can parse them back.
#pragma once

#include <cstdio>
#include <string>

namespace rt::stability {

inline std::string sweepValue(const char* name, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s=%g", name, value);
    return buf;
}

}  // namespace rt::stability
