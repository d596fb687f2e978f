#include "lab_spec.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mc::grade {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& where, const std::string& what) {
    throw std::runtime_error(path + ": " + where + ": " + what);
}

void onlyKeys(const std::string& path, const std::string& where, const json& object,
              const std::set<std::string>& allowed) {
    for (auto it = object.begin(); it != object.end(); ++it) {
        if (!allowed.count(it.key())) {
            std::string list;
            for (const std::string& k : allowed)
                list += (list.empty() ? "" : ", ") + k;
            fail(path, where + "/" + it.key(), "unknown key; expected one of: " + list);
        }
    }
}

Visibility parseVisibility(const std::string& path, const std::string& where,
                           const std::string& v) {
    if (v == "visible") return Visibility::Visible;
    if (v == "hidden") return Visibility::Hidden;
    if (v == "after_due_date") return Visibility::AfterDueDate;
    if (v == "after_published") return Visibility::AfterPublished;
    fail(path, where,
         "visibility '" + v + "' is not one of visible, hidden, after_due_date, after_published");
}

// A list of plain file names (no folder, no "..") at `where`, e.g. the lab's given sources.
std::vector<std::string> fileNames(const std::string& path, const std::string& where,
                                   const json& list) {
    if (!list.is_array()) fail(path, where, "expected a list of file names");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string name = list[i].is_string() ? list[i].get<std::string>() : "";
        if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
            fail(path, where + "/" + std::to_string(i),
                 "a file name in the lab's own folder, such as \"integrators.cpp\"");
        names.push_back(name);
    }
    return names;
}

} // namespace

LabSpec loadLabSpec(const std::string& path) {
    std::ifstream in(path);
    if (!in) fail(path, "/", "cannot open the lab's grading file");
    json j;
    try {
        j = json::parse(in);
    } catch (const json::parse_error& e) {
        fail(path, "byte " + std::to_string(e.byte), std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object()) fail(path, "/", "expected a JSON object");
    onlyKeys(path, "", j,
             {"lab", "title", "given", "program", "judge", "judge_tests", "student_files", "uses",
              "probe_sources", "limits", "tests"});

    LabSpec spec;
    try {
        spec.lab = j.at("lab").get<std::string>();
        spec.title = j.at("title").get<std::string>();
        spec.studentFiles = j.at("student_files").get<std::vector<std::string>>();
        spec.number = std::stoi(spec.lab.substr(0, 2));
        spec.uses = j.value("uses", std::vector<std::string>{});
        spec.given = fileNames(path, "/given", j.value("given", json::array()));
        fileNames(path, "/judge", j.value("judge", json::array()));
        fileNames(path, "/judge_tests", j.value("judge_tests", json::array()));
        if (j.contains("program")) {
            const json& program = j["program"];
            onlyKeys(path, "/program", program, {"outputs", "course_references"});
            fileNames(path, "/program/outputs", program.value("outputs", json::array()));
            fileNames(path, "/program/course_references",
                      program.value("course_references", json::array()));
        }
        spec.probeSources = j.value("probe_sources", std::vector<std::string>{});
        for (std::size_t i = 0; i < spec.probeSources.size(); ++i)
            if (spec.probeSources[i].empty() || spec.probeSources[i][0] == '/' ||
                spec.probeSources[i].find("..") != std::string::npos)
                fail(path, "/probe_sources/" + std::to_string(i),
                     "a path from the suite's root without '..', e.g. labs/" + spec.lab +
                         "/given.cpp");
        for (std::size_t i = 0; i < spec.uses.size(); ++i) {
            const std::string& use = spec.uses[i];
            std::size_t slash = use.find('/');
            if (slash == std::string::npos || slash == 0 || slash + 1 == use.size() ||
                use.find('/', slash + 1) != std::string::npos || use.compare(0, 2, "..") == 0)
                fail(path, "/uses/" + std::to_string(i),
                     "'" + use + "' must be <lab>/<file>, e.g. 03_sampling/sampling.cpp");
        }
        if (j.contains("limits")) {
            const json& limits = j["limits"];
            onlyKeys(path, "/limits", limits, {"seconds", "memory_mib"});
            spec.seconds = limits.value("seconds", spec.seconds);
            spec.memoryMiB = limits.value("memory_mib", spec.memoryMiB);
            if (!(spec.seconds > 0) || !(spec.memoryMiB >= 64))
                fail(path, "/limits", "seconds must be > 0 and memory_mib ≥ 64");
        }
        const json& tests = j.at("tests");
        if (!tests.is_array()) fail(path, "/tests", "expected an array of tests");
        for (std::size_t i = 0; i < tests.size(); ++i) {
            const std::string where = "/tests/" + std::to_string(i);
            const json& t = tests[i];
            onlyKeys(path, where, t, {"id", "name", "points", "visibility", "params", "examines"});
            TestSpec test;
            test.id = t.at("id").get<std::string>();
            test.name = t.at("name").get<std::string>();
            test.points = t.value("points", 1.0);
            if (!(test.points >= 0) || !std::isfinite(test.points))
                fail(path, where + "/points", "points must be a number ≥ 0");
            test.visibility =
                parseVisibility(path, where + "/visibility", t.value("visibility", "visible"));
            test.params = t.value("params", json::object());
            if (!test.params.is_object()) fail(path, where + "/params", "expected an object");
            test.examines = t.value("examines", std::vector<std::string>{});
            for (std::size_t k = 0; k < test.examines.size(); ++k)
                if (test.examines[k].empty() ||
                    test.examines[k].find_first_not_of(
                        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
                        std::string::npos)
                    fail(path, where + "/examines/" + std::to_string(k),
                         "a function's name, as the lab's header declares it, e.g. conePdf");
            spec.tests.push_back(test);
        }
    } catch (const json::exception& e) {
        fail(path, "/", std::string("missing or mistyped key: ") + e.what());
    } catch (const std::invalid_argument&) {
        fail(path, "/lab", "the lab name must start with its two-digit number, e.g. 01_integrate");
    }
    return spec;
}

double paramNumber(const TestSpec& test, const char* key) {
    if (!test.params.contains(key) || !test.params[key].is_number())
        throw std::runtime_error("test '" + test.id + "': params." + key +
                                 " is missing or not a number in the lab's lab.json");
    return test.params[key].get<double>();
}

int paramInt(const TestSpec& test, const char* key) {
    double v = paramNumber(test, key);
    if (v != std::floor(v) || v < 1 || v > 2e9)
        throw std::runtime_error("test '" + test.id + "': params." + key +
                                 " must be a whole number ≥ 1");
    return int(v);
}

} // namespace mc::grade
