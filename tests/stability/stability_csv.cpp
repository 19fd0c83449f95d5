#include "stability_csv.h"

#include <cstdlib>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

namespace rt::stability {
namespace {

std::vector<SweepRow>& rows() {
    static std::vector<SweepRow> all;
    return all;
}

std::string csvPath() {
    const char* path = std::getenv("RT_STABILITY_CSV");
    return path ? path : RT_STABILITY_DEFAULT_CSV;
}

class CsvWriter : public ::testing::Environment {
public:
    void TearDown() override {
        std::ofstream out(csvPath());
        ASSERT_TRUE(out) << "error: cannot write " << csvPath();
        out << "method,case,difficulty,rays,failures,failure_rate,median_rel_error,max_rel_error,excluded\n";
        out.precision(6);
        for (const SweepRow& r : rows())
            out << r.method << ',' << r.caseName << ',' << r.difficulty << ',' << r.rays << ',' << r.failures << ','
                << failureRate(r) << ',' << r.medianRelError << ',' << r.maxRelError << ',' << r.excluded << '\n';
    }
};
const auto* gCsvWriter = ::testing::AddGlobalTestEnvironment(new CsvWriter);

}  // namespace

void record(const SweepRow& row) { rows().push_back(row); }

double failureRate(const SweepRow& row) { return row.rays ? double(row.failures) / double(row.rays) : 0.0; }

}  // namespace rt::stability
