// Golden fixtures: small inputs under tests/data/golden with their expected
// .edges, .geojson and .csv bytes, so that "the same bytes" holds across
// versions, not only across paths. PEEL_UPDATE_GOLDEN=1 rewrites the expected
// files (after a deliberate change; review the diff).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "test_support.hpp"

namespace fs = std::filesystem;
using peel::testing::read_file;
using peel::testing::run_peel;
using peel::testing::shell_quoted;
using peel::testing::temp_path;

namespace {

const fs::path kGolden = fs::path(PEEL_SOURCE_DIR) / "tests" / "data" / "golden";
constexpr const char* kFormats[] = {"edges", "geojson", "csv"};

// One line of cases.txt: the input's name and the options it runs with.
struct GoldenCase {
    std::string name;
    std::string options;
};

// The cases of cases.txt (comments and blank lines skipped).
std::vector<GoldenCase> golden_cases() {
    std::ifstream in(kGolden / "cases.txt");
    std::vector<GoldenCase> cases;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        const std::size_t space = line.find(' ');
        cases.push_back({line.substr(0, space), space == std::string::npos ? "" : line.substr(space + 1)});
    }
    return cases;
}

bool updating() {
    const char* update = std::getenv("PEEL_UPDATE_GOLDEN");
    return update && *update && std::string(update) != "0";
}

}  // namespace

TEST_CASE("golden: every case writes its expected bytes", "[golden]") {
    const std::vector<GoldenCase> cases = golden_cases();
    REQUIRE(cases.size() >= 6);
    for (const GoldenCase& c : cases) {
        for (const char* format : kFormats) {
            INFO(c.name << " " << c.options << " ." << format);
            const std::string out = temp_path("golden_" + c.name + "." + format);
            const auto run = run_peel("reconstruct " + shell_quoted((kGolden / "inputs" / (c.name + ".xy")).string()) +
                                      " " + c.options + " -q -o " + shell_quoted(out));
            REQUIRE(run.exit_code == 0);
            const fs::path expected = kGolden / "expected" / (c.name + "." + format);
            if (updating()) {
                std::ofstream(expected, std::ios::binary) << read_file(out);
                WARN("rewrote " << expected.string());
                continue;
            }
            REQUIRE(fs::exists(expected));
            CHECK(read_file(out) == read_file(expected.string()));
        }
    }
}

TEST_CASE("golden: no expected file without its case", "[golden]") {
    std::vector<std::string> names;
    for (const GoldenCase& c : golden_cases())
        for (const char* format : kFormats) names.push_back(c.name + "." + format);
    for (const auto& entry : fs::directory_iterator(kGolden / "expected")) {
        INFO(entry.path().filename().string());
        CHECK(std::find(names.begin(), names.end(), entry.path().filename().string()) != names.end());
    }
}
