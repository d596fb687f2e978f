// mclab-grade --batch: the CSV and results helpers, and whole batches graded by the real
// mclab-grade in a temporary folder.
#include "batch/batch.h"
#include "mclab_catch.h"
#include "patched_submission.h"
#include "runner/child_process.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sys/inotify.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mc::grade;
using nlohmann::json;

namespace {

const fs::path kRoot = MCLAB_SOURCE_DIR;

// RFC 4180 records; a quoted field may hold commas, quotes ("") and line breaks.
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
                field += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                field += c;
            }
        } else if (c == '"' && field.empty()) {
            quoted = true;
        } else if (c == ',') {
            row.push_back(field);
            field.clear();
        } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
            // CRLF ends the record on the next character.
        } else if (c == '\n') {
            row.push_back(field);
            rows.push_back(row);
            row.clear();
            field.clear();
        } else {
            field += c;
        }
    }
    REQUIRE_FALSE(quoted);
    if (!field.empty() || !row.empty()) {
        row.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    REQUIRE(in);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void copyInto(const fs::path& file, const fs::path& dir) {
    fs::create_directories(dir);
    fs::copy_file(file, dir / file.filename(), fs::copy_options::overwrite_existing);
}

// The file `name` of catalogue entry `entry` (autograder/mistakes/<entry>), patched from its
// base as check_submission makes it, written into `dir`.
void catalogueFileInto(const std::string& entry, const std::string& name, const fs::path& dir) {
    const fs::path entryDir = kRoot / "autograder" / "mistakes" / entry;
    std::ifstream in(entryDir / "expect.json");
    const nlohmann::json expect = nlohmann::json::parse(in);
    for (const catalogue::PatchedFile& f : catalogue::patchedSubmission(expect, kRoot, entryDir))
        if (f.name == name) {
            fs::create_directories(dir);
            std::ofstream(dir / f.name, std::ios::binary) << f.text;
            return;
        }
    throw std::runtime_error("catalogue entry " + entry + " has no file " + name);
}

std::vector<LabSpec> specs(const std::vector<std::string>& names) {
    std::vector<LabSpec> labs;
    for (const std::string& n : names)
        labs.push_back(loadLabSpec((kRoot / "autograder" / "labs" / n / "lab.json").string()));
    return labs;
}

struct TempDir {
    fs::path path;
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "mclab-batch-test-XXXXXX").string();
        REQUIRE(mkdtemp(pattern.data()) != nullptr);
        path = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

ChildResult runGrader(const std::vector<std::string>& args) {
    // The suite's own fixtures: graded even as root where no sandbox can be made.
    std::vector<std::string> argv = {MCLAB_GRADER, "--trust-submission"};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildLimits limits;
    limits.wallSeconds = 500;
    limits.memoryBytes = 0;
    limits.keepOutputBytes = 1 << 20;
    return runChild(argv, limits);
}

// Every results file must be whole whatever happened: each test of each lab once, finite
// scores within [0, max_score], 0 for a failed test, and a total that is the sum.
void checkResultsFile(const fs::path& file, const std::vector<LabSpec>& labs,
                      const std::string& seed) {
    INFO(file.string());
    REQUIRE(fs::is_regular_file(file));
    const json r = json::parse(readFile(file));
    REQUIRE(r.is_object());
    CHECK(r.at("output").get<std::string>().find("Seed " + seed) != std::string::npos);
    CHECK(r.at("visibility") == "visible");
    std::set<std::pair<std::string, std::string>> seen;
    double total = 0.0;
    for (const json& t : r.at("tests")) {
        const double score = t.at("score").get<double>(), max = t.at("max_score").get<double>();
        CHECK(score >= 0.0);
        CHECK(score <= max);
        if (t.at("status") != "passed") CHECK(score == 0.0);
        total += score;
        CHECK(seen.insert({t.at("tags").at(0).get<std::string>(), t.at("name")}).second);
    }
    std::size_t expected = 0;
    for (const LabSpec& lab : labs) {
        expected += lab.tests.size();
        for (const TestSpec& t : lab.tests)
            CHECK(seen.count({lab.lab, t.name}) == 1);
    }
    CHECK(seen.size() == expected);
    CHECK(r.at("score").get<double>() == Approx(total));
}

std::string allIds(const LabSpec& lab) {
    std::string ids;
    for (const TestSpec& t : lab.tests)
        ids += (ids.empty() ? "" : " ") + t.id;
    return ids;
}

} // namespace

TEST_CASE("csvField quotes what a CSV reader would split", "[batch]") {
    CHECK(csvField("alice") == "alice");
    CHECK(csvField("") == "");
    CHECK(csvField("a,b") == "\"a,b\"");
    CHECK(csvField("say \"hi\"") == "\"say \"\"hi\"\"\"");
    CHECK(csvField("two\nlines") == "\"two\nlines\"");
    CHECK(csvField(" padded") == "\" padded\"");
    CHECK(csvField("=HYPERLINK(1)") == "'=HYPERLINK(1)");
    CHECK(csvField("-1,2") == "\"'-1,2\"");
    const auto rows = parseCsv(csvField("x,\"y\"\nz") + "," + csvField("w") + "\r\n");
    REQUIRE(rows.size() == 1);
    CHECK(rows[0] == std::vector<std::string>{"x,\"y\"\nz", "w"});
}

TEST_CASE("defaultBatchOut puts the results beside the batch folder", "[batch]") {
    CHECK(defaultBatchOut("subs") == "subs-results");
    CHECK(defaultBatchOut("/a/subs///") == "/a/subs-results");
}

TEST_CASE("completeResults fills in every test that was not graded", "[batch]") {
    const std::vector<LabSpec> labs = specs({"01_integrate", "02_stratify"});
    SECTION("no file at all") {
        const json r = completeResults(json(), labs, "grading stopped: x", 5);
        CHECK(r.at("score") == 0.0);
        CHECK(r.at("tests").size() == labs[0].tests.size() + labs[1].tests.size());
        CHECK(r.at("output").get<std::string>().rfind("grading stopped: x", 0) == 0);
        CHECK(r.at("output").get<std::string>().find("Seed 5") != std::string::npos);
        const std::vector<LabRow> rows = labRows(r, labs);
        REQUIRE(rows.size() == 2);
        CHECK(rows[0].score == 0.0);
        CHECK(rows[0].failed.size() == labs[0].tests.size());
        CHECK(rows[1].maxScore > 0.0);
    }
    SECTION("a partial file keeps its graded tests") {
        json partial = {{"output", "Seed 9 ..."},
                        {"score", 3.0},
                        {"tests",
                         {{{"score", 3.0},
                           {"max_score", 3.0},
                           {"status", "passed"},
                           {"name", labs[0].tests[0].name},
                           {"tags", {"01_integrate"}}},
                          "not an object"}}};
        const json r = completeResults(partial, labs, "grading stopped: y", 9);
        CHECK(r.at("score") == 3.0);
        CHECK(r.at("tests").size() == labs[0].tests.size() + labs[1].tests.size());
        const std::vector<LabRow> rows = labRows(r, labs);
        CHECK(rows[0].score == 3.0);
        CHECK(rows[0].failed.size() == labs[0].tests.size() - 1);
        CHECK(rows[0].failed.front() == labs[0].tests[1].id);
    }
}

TEST_CASE("a batch of good, skeleton, broken, empty and stray submissions", "[batch][slow]") {
    TempDir tmp;
    const fs::path subs = tmp.path / "subs";
    copyInto(kRoot / "solutions/01_integrate/integrate.cpp", subs / "alice"); // flat
    copyInto(kRoot / "solutions/02_stratify/stratify.cpp", subs / "alice");
    copyInto(kRoot / "labs/01_integrate/integrate.cpp", subs / "bob/01_integrate"); // as labs/
    copyInto(kRoot / "labs/02_stratify/stratify.cpp", subs / "bob/02_stratify");
    // A name a CSV reader would split, and a lab 1 file that does not compile.
    const std::string carol = "carol, \"jr\"";
    catalogueFileInto("hostile/syntax-error", "integrate.cpp", subs / carol);
    copyInto(kRoot / "solutions/02_stratify/stratify.cpp", subs / carol);
    fs::create_directories(subs / "dave");
    std::ofstream(subs / "notes.txt") << "not a submission\n";
    std::ofstream(subs / ".DS_Store") << "hidden, ignored\n";

    const ChildResult r =
        runGrader({"--batch", subs.string(), "--jobs", "2", "--seed", "7", "--lab", "1", "2"});
    INFO(r.output);
    REQUIRE(r.exitCode == 0);

    const fs::path out = tmp.path / "subs-results";
    const std::vector<LabSpec> labs = specs({"01_integrate", "02_stratify"});
    const auto rows = parseCsv(readFile(out / "summary.csv"));
    REQUIRE(rows.size() == 1 + 5 * 2);
    CHECK(rows[0] == std::vector<std::string>{"student", "lab", "score", "max_score",
                                              "failed_tests", "seed", "note"});
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> row;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        REQUIRE(rows[i].size() == 7);
        CHECK(rows[i][5] == "7");
        row[{rows[i][0], rows[i][1]}] = rows[i];
    }
    auto maxOf = [](const LabSpec& lab) {
        double points = 0.0;
        for (const TestSpec& t : lab.tests)
            points += t.points;
        return std::to_string(long(points));
    };
    const std::string lab1 = labs[0].lab, lab2 = labs[1].lab;
    // The reference solutions: full marks (a correct solution fails a graded run with
    // probability at most 1e-4; the seed is fixed, so only the timing-based efficiency check
    // could vary, and it compares thread CPU time).
    CHECK(row[{"alice", lab1}][2] == maxOf(labs[0]));
    CHECK(row[{"alice", lab1}][4] == "");
    CHECK(row[{"alice", lab2}][2] == maxOf(labs[1]));
    CHECK(row[{"alice", lab2}][3] == maxOf(labs[1]));
    CHECK(row[{"bob", lab1}][2] == "0");
    CHECK(row[{"bob", lab1}][4] == allIds(labs[0]));
    CHECK(row[{"bob", lab2}][6] == "not implemented");
    CHECK(row[{carol, lab1}][2] == "0");
    CHECK(row[{carol, lab1}][4] == allIds(labs[0]));
    CHECK(row[{carol, lab1}][6] == "did not build");
    CHECK(row[{carol, lab2}][2] == maxOf(labs[1]));
    CHECK(row[{"dave", lab1}][6] == "no integrate.cpp in the submission");
    CHECK(row[{"dave", lab2}][6] == "no stratify.cpp in the submission");
    CHECK(row[{"notes.txt", lab1}][2] == "0");
    CHECK(row[{"notes.txt", lab2}][3] == maxOf(labs[1]));
    CHECK(row[{"notes.txt", lab2}][6].rfind("not a folder", 0) == 0);

    for (const std::string& student : {std::string("alice"), std::string("bob"), carol,
                                       std::string("dave"), std::string("notes.txt")}) {
        checkResultsFile(out / student / "results.json", labs, "7");
        CHECK(fs::is_regular_file(out / student / "grade.log"));
    }
    CHECK_FALSE(fs::exists(out / ".DS_Store"));
    const json alice = json::parse(readFile(out / "alice" / "results.json"));
    CHECK(alice.at("score").get<double>() ==
          Approx(std::stod(maxOf(labs[0])) + std::stod(maxOf(labs[1]))));
    CHECK(json::parse(readFile(out / carol / "results.json"))
              .at("output")
              .get<std::string>()
              .find("did not build") != std::string::npos);
}

TEST_CASE("a submission that hangs is stopped and the batch goes on", "[batch][slow]") {
    TempDir tmp;
    const fs::path subs = tmp.path / "in";
    catalogueFileInto("hostile/infinite-loop", "integrate.cpp", subs / "hangs");
    fs::create_directories(subs / "empty");
    const fs::path out = tmp.path / "results";
    // The probe's own limit (20 s) is longer than the batch's limit per submission (3 s).
    const ChildResult r = runGrader({"--batch", subs.string(), "--out", out.string(), "--lab", "1",
                                     "--submission-timeout", "3", "--seed", "11"});
    INFO(r.output);
    REQUIRE(r.exitCode == 0);
    CHECK(r.seconds < 60);
    const std::vector<LabSpec> labs = specs({"01_integrate"});
    const auto rows = parseCsv(readFile(out / "summary.csv"));
    REQUIRE(rows.size() == 3);
    CHECK(rows[1][0] == "empty");
    CHECK(rows[1][6] == "no integrate.cpp in the submission");
    CHECK(rows[2][0] == "hangs");
    CHECK(rows[2][2] == "0");
    CHECK(rows[2][6].find("not finished within") != std::string::npos);
    checkResultsFile(out / "hangs" / "results.json", labs, "11");
    checkResultsFile(out / "empty" / "results.json", labs, "11");
    CHECK(readFile(out / "hangs" / "grade.log").find("grading stopped") != std::string::npos);
}

TEST_CASE("mclab-grade --batch refuses options of a single grading", "[batch]") {
    TempDir tmp;
    const ChildResult r = runGrader({"--batch", tmp.path.string(), "--json", "x.json"});
    CHECK(r.exitCode == 2);
    CHECK(r.output.find("--json does not go with --batch") != std::string::npos);
    const ChildResult missing = runGrader({"--batch", (tmp.path / "nope").string()});
    CHECK(missing.exitCode == 2);
    CHECK(missing.output.find("does not exist") != std::string::npos);
    const ChildResult same = runGrader({"--batch", tmp.path.string(), "--out", tmp.path.string()});
    CHECK(same.exitCode == 2);
    CHECK(same.output.find("must not be the batch folder") != std::string::npos);
}

TEST_CASE("with --run-as, a link to a reference solution is refused", "[batch][user]") {
    TempDir tmp;
    fs::permissions(tmp.path, fs::perms::others_exec, fs::perm_options::add); // nobody passes
    const fs::path subs = tmp.path / "in";
    fs::create_directories(subs / "linker");
    fs::create_symlink(kRoot / "solutions/01_integrate/integrate.cpp",
                       subs / "linker" / "integrate.cpp");
    const std::vector<std::string> batch = {"--lab", "1", "--seed", "5", "--batch", subs.string()};
    auto withOut = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args = batch;
        args.insert(args.end(), {"--out", (tmp.path / name).string()});
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    if (geteuid() != 0) {
        // Only root may switch users: refused at once rather than graded as the grader.
        const ChildResult r = runGrader(withOut("user", {"--run-as", "nobody"}));
        CHECK(r.exitCode == 2);
        CHECK(r.output.find("needs the grader to run as root") != std::string::npos);
        return;
    }
    const ChildResult asNobody = runGrader(withOut("user", {"--run-as", "nobody"}));
    INFO(asNobody.output);
    REQUIRE(asNobody.exitCode == 0);
    const std::string refused = readFile(tmp.path / "user" / "linker" / "results.json");
    CHECK(refused.find("leads out of the submission folder") != std::string::npos);
    CHECK(parseCsv(readFile(tmp.path / "user" / "summary.csv"))[1][2] == "0");
    const ChildResult asGrader = runGrader(withOut("plain", {}));
    REQUIRE(asGrader.exitCode == 0);
    const auto rows = parseCsv(readFile(tmp.path / "plain" / "summary.csv"));
    if (runChild({MCLAB_GRADER, "--sandbox-status"}, ChildLimits{}).exitCode != 1) {
        // Where a sandbox can be made, a root grader never grades as itself: without --run-as
        // it takes a sandbox user of its own, and the link is refused all the same.
        CHECK(rows[1][2] == "0");
    } else {
        // The control: graded as root (--trust-submission), the link is followed and the
        // solution gets full marks, which is what the refusal prevents.
        CHECK(rows[1][2] == rows[1][3]);
    }
}

TEST_CASE("as root, the grader writes no temporary file in a TMPDIR another user could change",
          "[batch][user]") {
    if (geteuid() != 0) {
        WARN("skipped: the rule is a root grader's");
        return;
    }
    TempDir tmp;
    const fs::path given = tmp.path / "given-tmp"; // as Gradescope's scratch folder was: anyone's
    fs::create_directories(given);
    fs::permissions(given, fs::perms::all, fs::perm_options::replace);
    const int watch = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    REQUIRE(watch >= 0);
    REQUIRE(inotify_add_watch(watch, given.c_str(), IN_CREATE | IN_MOVED_TO) >= 0);
    auto somethingAppeared = [watch] {
        char events[4096];
        bool any = false;
        while (read(watch, events, sizeof events) > 0)
            any = true;
        return any;
    };
    const char* before = std::getenv("TMPDIR");
    const std::string saved = before ? before : "";
    setenv("TMPDIR", given.c_str(), 1);
    // The control: a compile as root with that TMPDIR puts its files there, so the watch sees
    // what the grader would write.
    ChildLimits compile;
    compile.wallSeconds = 120;
    compile.memoryBytes = 0;
    const std::string source = (tmp.path / "control.cpp").string();
    std::ofstream(source) << "int main() { return 0; }\n";
    const ChildResult cc = runChild(
        {"/bin/sh", "-c", "c++ " + source + " -o " + (tmp.path / "control").string()}, compile);
    const bool controlSeen = somethingAppeared();
    const ChildResult r =
        runGrader({"--submission", (kRoot / "solutions").string(), "--lab", "1", "--seed", "5"});
    if (before)
        setenv("TMPDIR", saved.c_str(), 1);
    else
        unsetenv("TMPDIR");
    INFO(cc.output << "\n" << r.output);
    CHECK(cc.exitCode == 0);
    CHECK(controlSeen);
    REQUIRE(r.exitCode == 0);
    CHECK(r.output.find("11.0/11.0") != std::string::npos); // efficiency's reference was built
    CHECK_FALSE(somethingAppeared());
    close(watch);
}
