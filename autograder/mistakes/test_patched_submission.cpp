// A catalogue entry's patch applies exactly, or fails naming the entry, the pair and the fix:
// through the library, and through check_submission itself (exit 2 before anything is graded).
#include "mclab_catch.h"
#include "patched_submission.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;
using catalogue::PatchError;
using nlohmann::json;

namespace {

const std::string kBase = "double f(int n) {\n    double sum = 0.0;\n    return sum / n;\n}\n"
                          "double g(int n) {\n    double sum = 0.0;\n    return sum;\n}\n";

const std::string kStratify = "double s(int n) {\n    return n;\n}\n";

json pairs(std::initializer_list<std::pair<const char*, const char*>> list) {
    json out = json::array();
    for (const auto& [old, replacement] : list)
        out.push_back({{"old", old}, {"new", replacement}});
    return out;
}

std::string messageOf(const std::string& base, const json& replace) {
    try {
        catalogue::applyReplacements(base, replace, "01_integrate/some-mistake");
    } catch (const PatchError& e) {
        return e.what();
    }
    return "(no error)";
}

// A source root of its own: a base file and a catalogue folder, removed at the end.
struct Fixture {
    fs::path root;
    Fixture() {
        char name[] = "/tmp/catalogue_patch_test-XXXXXX";
        REQUIRE(mkdtemp(name) != nullptr);
        root = name;
        fs::create_directories(root / "solutions/01_integrate");
        std::ofstream(root / "solutions/01_integrate/integrate.cpp") << kBase;
        fs::create_directories(root / "solutions/02_stratify");
        std::ofstream(root / "solutions/02_stratify/stratify.cpp") << kStratify;
    }
    ~Fixture() { fs::remove_all(root); }
    fs::path entry(const std::string& id, const json& expect) const {
        const fs::path dir = root / "autograder/mistakes/01_integrate" / id;
        fs::create_directories(dir);
        std::ofstream(dir / "expect.json") << expect.dump(2);
        return dir;
    }
};

json patchExpect(const json& replace) {
    return {{"description", "a test patch"},
            {"fails", {"integrate_unbiased"}},
            {"base", "solutions/01_integrate/integrate.cpp"},
            {"replace", replace}};
}

struct Run {
    int status;
    std::string output;
};

Run checkSubmission(const Fixture& f, const fs::path& entry) {
    const fs::path log = f.root / "check_submission.log";
    const std::string command = std::string(CHECK_SUBMISSION) + " --grader /nonexistent --root " +
                                f.root.string() + " --case " + entry.string() + " > " +
                                log.string() + " 2>&1";
    const int raw = std::system(command.c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

} // namespace

TEST_CASE("replacement pairs apply in order, each to the text the pairs before it left") {
    const std::string patched = catalogue::applyReplacements(
        kBase, pairs({{"return sum / n;", "return sum / (n - 1);"}, {"(n - 1)", "(n + 1)"}}),
        "01_integrate/x");
    CHECK(patched == "double f(int n) {\n    double sum = 0.0;\n    return sum / (n + 1);\n}\n"
                     "double g(int n) {\n    double sum = 0.0;\n    return sum;\n}\n");
}

TEST_CASE("an old text that is not in the base fails naming the entry, the pair and the fix") {
    const std::string message = messageOf(
        kBase, pairs({{"return sum / n;", "return 0;"}, {"return sum * 2;", "return 0;"}}));
    CHECK_THAT(message, Catch::Contains("01_integrate/some-mistake/expect.json"));
    CHECK_THAT(message, Catch::Contains("replace pair 2"));
    CHECK_THAT(message, Catch::Contains("\"return sum * 2;\" is not in the base"));
    CHECK_THAT(message, Catch::Contains("copy the base's current lines"));
}

TEST_CASE("an old text that occurs twice fails naming the entry, the count and the fix") {
    const std::string message = messageOf(kBase, pairs({{"double sum = 0.0;", "double sum;"}}));
    CHECK_THAT(message, Catch::Contains("01_integrate/some-mistake/expect.json"));
    CHECK_THAT(message, Catch::Contains("replace pair 1"));
    CHECK_THAT(message, Catch::Contains("occurs 2 times"));
    CHECK_THAT(message, Catch::Contains("until it occurs once"));
}

TEST_CASE("a malformed replace list fails") {
    CHECK_THAT(messageOf(kBase, json::array()), Catch::Contains("non-empty array"));
    CHECK_THAT(messageOf(kBase, json::array({{{"old", "sum"}}})),
               Catch::Contains("replace pair 1 must be"));
    CHECK_THAT(messageOf(kBase, json::array({{{"old", "sum"}, {"new", "x"}, {"nwe", "y"}}})),
               Catch::Contains("replace pair 1 must be"));
    CHECK_THAT(messageOf(kBase, pairs({{"", "x"}})), Catch::Contains("empty \"old\""));
}

TEST_CASE("a patched submission is the base patched, under the base's file name") {
    Fixture f;
    const fs::path entry =
        f.entry("divide", patchExpect(pairs({{"return sum / n;", "return 1;"}})));
    const std::vector<catalogue::PatchedFile> files = catalogue::patchedSubmission(
        json::parse(std::ifstream(entry / "expect.json")), f.root, entry);
    REQUIRE(files.size() == 1);
    const catalogue::PatchedFile& file = files[0];
    CHECK(file.name == "integrate.cpp");
    CHECK(file.text.find("return 1;") != std::string::npos);
    CHECK(file.text.find("return sum / n;") == std::string::npos);

    SECTION("a whole-file copy left beside the patch is refused") {
        std::ofstream(entry / "integrate.cpp") << kBase;
        CHECK_THROWS_WITH(catalogue::patchedSubmission(
                              json::parse(std::ifstream(entry / "expect.json")), f.root, entry),
                          Catch::Contains("01_integrate/divide: holds both a patch and a whole "
                                          "integrate.cpp"));
    }
    SECTION("a base that does not exist is named") {
        json expect = patchExpect(pairs({{"a", "b"}}));
        expect["base"] = "solutions/01_integrate/gone.cpp";
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("cannot read its base solutions/01_integrate/gone.cpp"));
    }
}

TEST_CASE("a submission of several files patches each of its bases, or copies it as it is") {
    Fixture f;
    const json files = json::array({{{"base", "solutions/01_integrate/integrate.cpp"},
                                     {"replace", pairs({{"return sum / n;", "return 1;"}})}},
                                    {{"base", "solutions/02_stratify/stratify.cpp"}}});
    json expect = {{"description", "two files"}, {"fails", json::array()}, {"files", files}};
    const fs::path entry = f.entry("two-files", expect);
    const std::vector<catalogue::PatchedFile> out =
        catalogue::patchedSubmission(expect, f.root, entry);
    REQUIRE(out.size() == 2);
    CHECK(out[0].name == "integrate.cpp");
    CHECK(out[0].text.find("return 1;") != std::string::npos);
    CHECK(out[1].name == "stratify.cpp");
    CHECK(out[1].text == kStratify);

    const fs::path written = f.root / "written";
    fs::create_directories(written);
    CHECK(catalogue::writeInto(out, written) ==
          std::vector<fs::path>{written / "integrate.cpp", written / "stratify.cpp"});
    std::ifstream in(written / "stratify.cpp", std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    CHECK(text.str() == kStratify);

    SECTION("a pair that does not apply names the file") {
        expect["files"][0]["replace"] = pairs({{"return sum * n;", "x"}});
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("01_integrate/two-files/expect.json: files[0]: replace "
                                          "pair 1: its old text \"return sum * n;\" is not"));
    }
    SECTION("two files of one name are refused") {
        expect["files"][1]["base"] = "solutions/01_integrate/integrate.cpp";
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("files[1]: a second integrate.cpp"));
    }
    SECTION("a top-level base beside files is refused") {
        expect["base"] = "solutions/01_integrate/integrate.cpp";
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("name two submissions"));
    }
    SECTION("a malformed file is refused") {
        expect["files"][1]["nwe"] = "x";
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("files[1] must be"));
        expect["files"] = json::array();
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("\"files\" must be a non-empty array"));
    }
    SECTION("a whole file of a base's name left beside the patches is refused") {
        std::ofstream(entry / "stratify.cpp") << kStratify;
        CHECK_THROWS_WITH(catalogue::patchedSubmission(expect, f.root, entry),
                          Catch::Contains("holds both a patch and a whole stratify.cpp"));
    }
}

TEST_CASE("an entry is named by its lab folder and its own") {
    CHECK(catalogue::entryName("autograder/mistakes/05_sphere_light/cone-pdf-no-2pi/") ==
          "05_sphere_light/cone-pdf-no-2pi");
}

TEST_CASE("check_submission stops with exit 2 and the entry's name on a patch that does not "
          "apply, before grading") {
    Fixture f;
    const Run missing =
        checkSubmission(f, f.entry("stale", patchExpect(pairs({{"return sum * n;", "x"}}))));
    CHECK(missing.status == 2);
    CHECK_THAT(missing.output,
               Catch::Contains("01_integrate/stale/expect.json: replace pair 1: its old text "
                               "\"return sum * n;\" is not in the base"));
    const Run twice =
        checkSubmission(f, f.entry("ambiguous", patchExpect(pairs({{"double sum", "int sum"}}))));
    CHECK(twice.status == 2);
    CHECK_THAT(twice.output, Catch::Contains("01_integrate/ambiguous/expect.json: replace pair 1"));
    CHECK_THAT(twice.output, Catch::Contains("occurs 2 times"));
}

TEST_CASE("check_submission refuses a whole file that does not say why, whatever the entry") {
    Fixture f;
    for (const std::string id : {"copied", "correct-copied"}) {
        const fs::path entry =
            f.entry(id, {{"description", "a copy"}, {"fails", {"integrate_unbiased"}}});
        std::ofstream(entry / "integrate.cpp") << kBase;
        const Run run = checkSubmission(f, entry);
        CHECK(run.status == 2);
        CHECK_THAT(run.output,
                   Catch::Contains("01_integrate/" + id + "/expect.json: a submission is a patch"));
    }
    const fs::path hostile = f.root / "autograder/mistakes/hostile/copied";
    fs::create_directories(hostile);
    std::ofstream(hostile / "expect.json")
        << json({{"description", "a copy"}, {"fails", json::array()}, {"labs", {"1"}}}).dump();
    std::ofstream(hostile / "integrate.cpp") << kBase;
    const Run run = checkSubmission(f, hostile);
    CHECK(run.status == 2);
    CHECK_THAT(run.output, Catch::Contains("hostile/copied/expect.json: a submission is a patch"));
}
