// mclab-strip-hidden: the student's copy of a lab's grading data (autograder/labs/<lab>/lab.json).
//
//   mclab-strip-hidden IN.json OUT.json     write IN without the tests whose visibility is not
//                                           "visible" (hidden, after_due_date, after_published)
//   mclab-strip-hidden --references IN.json print the reference images the visible tests use
//                                           (params.reference_images[].name), one a line
//   mclab-strip-hidden --student-files IN.json   print student_files, one a line
//   mclab-strip-hidden --ids IN.json        print each test as "<id> <visibility>", one a line
//
// The student release (tools/make-release.sh) and the Gradescope runner use it because their
// target machines have no python or jq. Key order is kept, so the student's file reads like the
// instructor's. A test without "visibility" is visible (lab_spec.cpp's default).
//
// Exit status: 0 on success, 2 for a usage error or a file that cannot be read or written.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

using Json = nlohmann::ordered_json;

namespace {

[[noreturn]] void die(const std::string& problem) {
    std::fprintf(stderr, "mclab-strip-hidden: %s\n", problem.c_str());
    std::exit(2);
}

Json readLab(const std::string& path) {
    std::ifstream in(path);
    if (!in) die(path + ": cannot open");
    Json j;
    try {
        j = Json::parse(in);
    } catch (const Json::exception& e) {
        die(path + ": not valid JSON: " + e.what());
    }
    if (!j.is_object() || !j.contains("tests") || !j["tests"].is_array())
        die(path + ": expected a lab's grading data, an object with a \"tests\" array");
    return j;
}

// One top-level key a line and one test a line, close to how instructors lay lab.json out.
std::string layout(const Json& lab) {
    std::string s = "{";
    bool first = true;
    for (auto it = lab.begin(); it != lab.end(); ++it) {
        s += (first ? "\n  " : ",\n  ") + Json(it.key()).dump() + ": ";
        first = false;
        if (it.key() != "tests" || it.value().empty()) {
            s += it.value().dump();
            continue;
        }
        s += "[";
        for (std::size_t i = 0; i < it.value().size(); ++i)
            s += (i ? ",\n    " : "\n    ") + it.value()[i].dump();
        s += "\n  ]";
    }
    return s + "\n}\n";
}

bool isVisible(const Json& test) {
    if (!test.is_object() || !test.contains("visibility")) return true;
    return test["visibility"].is_string() && test["visibility"].get<std::string>() == "visible";
}

void printReferences(const Json& lab) {
    std::set<std::string> seen;
    for (const Json& test : lab["tests"]) {
        if (!isVisible(test) || !test.contains("params") || !test["params"].is_object()) continue;
        const Json& params = test["params"];
        if (!params.contains("reference_images") || !params["reference_images"].is_array())
            continue;
        for (const Json& image : params["reference_images"])
            if (image.is_object() && image.contains("name") && image["name"].is_string() &&
                seen.insert(image["name"].get<std::string>()).second)
                std::cout << image["name"].get<std::string>() << "\n";
    }
}

} // namespace

int main(int argc, char** argv) {
    const std::string usage = "usage: mclab-strip-hidden IN.json OUT.json | --references IN.json "
                              "| --student-files IN.json | --ids IN.json";
    if (argc != 3) die(usage);
    const std::string first = argv[1];
    if (first == "--references") {
        printReferences(readLab(argv[2]));
        return 0;
    }
    if (first == "--ids") {
        const Json lab = readLab(argv[2]);
        for (const Json& test : lab["tests"])
            if (test.is_object() && test.contains("id") && test["id"].is_string())
                std::cout << test["id"].get<std::string>() << " "
                          << test.value("visibility", std::string("visible")) << "\n";
        return 0;
    }
    if (first == "--student-files") {
        const Json lab = readLab(argv[2]);
        if (!lab.contains("student_files") || !lab["student_files"].is_array())
            die(std::string(argv[2]) + ": no \"student_files\" array");
        for (const Json& f : lab["student_files"])
            if (f.is_string()) std::cout << f.get<std::string>() << "\n";
        return 0;
    }
    if (!first.empty() && first[0] == '-') die("unknown option '" + first + "'; " + usage);

    Json lab = readLab(first);
    Json kept = Json::array();
    for (const Json& test : lab["tests"])
        if (isVisible(test)) kept.push_back(test);
    lab["tests"] = kept;
    std::ofstream out(argv[2], std::ios::trunc);
    if (!out) die(std::string(argv[2]) + ": cannot write");
    out << layout(lab);
    if (!out.flush()) die(std::string(argv[2]) + ": write failed");
    return 0;
}
