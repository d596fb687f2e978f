// The labs' manifests and their self-registered judges agree: every manifest has a judge that
// implements each test it lists, and every judge has a manifest that lists each test it
// implements (a test left out of lab.json would never run, and one without a judge cannot).
#include "core/lab_registry.h"
#include "core/lab_spec.h"
#include "mclab_catch.h"

#include <algorithm>
#include <filesystem>
#include <set>

using namespace mc::grade;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> manifestLabs() {
    std::vector<std::string> labs;
    for (const auto& e : fs::directory_iterator(fs::path(MCLAB_SOURCE_DIR) / "autograder" / "labs"))
        if (fs::exists(e.path() / "lab.json")) labs.push_back(e.path().filename().string());
    std::sort(labs.begin(), labs.end());
    return labs;
}

// The test ids of `a` missing from `b`.
std::vector<std::string> missing(const std::set<std::string>& a, const std::set<std::string>& b) {
    std::vector<std::string> out;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
}

} // namespace

TEST_CASE("every lab's manifest has a registered judge, and every judge a manifest", "[registry]") {
    const std::vector<std::string> labs = manifestLabs();
    REQUIRE(labs.size() >= 6);
    CHECK(registeredLabs() == labs);
}

TEST_CASE("each manifest lists exactly the tests its judge implements", "[registry]") {
    for (const std::string& lab : manifestLabs()) {
        const LabSpec spec = loadLabSpec(
            (fs::path(MCLAB_SOURCE_DIR) / "autograder" / "labs" / lab / "lab.json").string());
        std::set<std::string> listed, implemented;
        for (const TestSpec& t : spec.tests)
            listed.insert(t.id);
        for (const TestDefinition& d : labTests(lab))
            implemented.insert(d.id);
        INFO(lab);
        CHECK(missing(listed, implemented).empty());
        CHECK(missing(implemented, listed).empty());
    }
}

TEST_CASE("the comparison sees a test listed but not implemented", "[registry]") {
    CHECK(missing({"a", "b", "c"}, {"a", "c"}) == std::vector<std::string>{"b"});
    CHECK(labTests("99_no_such_lab").empty());
}
