#include "probe_build.h"

#include "probe_toolchain.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>

namespace mc::grade {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitList(const std::string& list) {
    std::vector<std::string> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ';'))
        if (!item.empty()) out.push_back(item);
    return out;
}

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// Run a command through the shell, capturing stdout and stderr together.
int runCapture(const std::string& command, std::string& output) {
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buffer;
    std::size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
        output.append(buffer.data(), n);
    int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The compiler's first errors: the lines that name an error, with the line after each.
std::string firstErrors(const std::string& log, int maxLines) {
    std::stringstream in(log);
    std::string line, out;
    int kept = 0;
    bool keepNext = false;
    while (std::getline(in, line) && kept < maxLines) {
        bool isError = line.find("error") != std::string::npos;
        if (isError || keepNext) {
            out += line + "\n";
            ++kept;
        }
        keepNext = isError;
    }
    return out.empty() ? log.substr(0, 4000) : out;
}

} // namespace

std::string suiteRoot() {
    const char* env = std::getenv("MCLAB_ROOT");
    return env && *env ? env : toolchain::kSourceDir;
}

std::string findStudentFile(const std::string& submissionDir, const std::string& lab,
                            const std::string& file) {
    for (const fs::path& p :
         {fs::path(submissionDir) / lab / file, fs::path(submissionDir) / file}) {
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) return p.string();
    }
    return "";
}

ProbeBuild buildProbe(const LabSpec& spec, const std::string& submissionDir,
                      const std::string& workDir) {
    const auto start = std::chrono::steady_clock::now();
    ProbeBuild build;
    const fs::path root = suiteRoot();
    const fs::path labDir = root / "labs" / spec.lab;
    std::error_code ec;
    fs::remove_all(workDir, ec);
    fs::create_directories(workDir, ec);
    if (ec) {
        build.log = workDir + ": cannot create the build folder: " + ec.message();
        return build;
    }

    std::vector<std::string> sources;
    std::vector<std::pair<std::string, std::string>> copies; // (copy, the student's own path)
    for (const std::string& file : spec.studentFiles) {
        std::string found = findStudentFile(submissionDir, spec.lab, file);
        if (found.empty()) {
            build.missing = file;
            build.log = "no " + file + " in " + submissionDir + " (looked for " + spec.lab + "/" +
                        file + " and " + file + ")";
            return build;
        }
        fs::path copy = fs::path(workDir) / file;
        fs::copy_file(found, copy, fs::copy_options::overwrite_existing, ec);
        if (ec) {
            build.log = found + ": cannot copy: " + ec.message();
            return build;
        }
        sources.push_back(copy.string());
        copies.emplace_back(copy.string(), found);
    }
    std::string usedIncludes;
    for (const std::string& use : spec.uses) {
        const std::string usedLab = use.substr(0, use.find('/')),
                          file = use.substr(use.find('/') + 1);
        const std::string labName = "lab " + std::to_string(std::stoi(usedLab.substr(0, 2)));
        fs::path from = root / "solutions" / usedLab / file;
        std::string whose = "the reference solution's, so your own is graded in " + labName +
                            " alone and costs no points here";
        if (!fs::is_regular_file(from, ec)) {
            from = findStudentFile(submissionDir, usedLab, file);
            whose = "your own";
        }
        if (from.empty()) {
            from = root / "labs" / usedLab / file;
            whose = "the copy in labs/" + usedLab + "/, as it is";
        }
        fs::path copy = fs::path(workDir) / "uses" / usedLab / file;
        fs::create_directories(copy.parent_path(), ec);
        fs::copy_file(from, copy, fs::copy_options::overwrite_existing, ec);
        if (ec) {
            build.log = from.string() + ": cannot copy: " + ec.message();
            return build;
        }
        sources.push_back(copy.string());
        copies.emplace_back(copy.string(), from.string());
        usedIncludes += " -I" + shellQuote((root / "labs" / usedLab).string());
        build.reliedOn.push_back(labName + ": " + usedLab + "/" + file + " (" + whose + ")");
    }
    sources.push_back((root / "autograder" / "labs" / spec.lab / "probe.cpp").string());
    for (const std::string& extra : spec.probeSources)
        sources.push_back((root / extra).string());

    std::string cmd = shellQuote(toolchain::kCompiler) + " -std=c++17 -O2 -DNDEBUG -pthread";
    for (const std::string& d : splitList(toolchain::kDefinitions))
        cmd += " -D" + shellQuote(d);
    // Where the probe finds the suite's data files (scenes), wherever it runs from.
    cmd += " -DMCLAB_SUITE_ROOT=" + shellQuote("\"" + root.string() + "\"");
    // The lab's own folder first, so "integrate.h" is the suite's, never a student's copy.
    cmd += " -I" + shellQuote(labDir.string()) + " -I" + shellQuote((root / "labs").string()) +
           " -I" + shellQuote((root / "common").string()) + " -I" +
           shellQuote((root / "autograder").string()) + usedIncludes;
    const std::vector<std::string> implicit = splitList(toolchain::kImplicitIncludeDirs);
    for (const std::string& inc : splitList(toolchain::kIncludeDirs))
        if (std::find(implicit.begin(), implicit.end(), inc) == implicit.end())
            cmd += " -isystem " + shellQuote(inc);
    for (const std::string& s : sources)
        cmd += " " + shellQuote(s);
    for (const std::string& lib : splitList(toolchain::kLibraries))
        cmd += " " + shellQuote(lib);
    build.binary = (fs::path(workDir) / "probe").string();
    cmd += " -o " + shellQuote(build.binary);

    std::string log;
    int rc = runCapture(cmd, log);
    build.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    build.ok = rc == 0 && fs::exists(build.binary);
    // Name the student's own file in the messages, not the scratch copy the compiler saw.
    for (const auto& [copy, original] : copies)
        for (std::size_t at = log.find(copy); at != std::string::npos;
             at = log.find(copy, at + original.size()))
            log.replace(at, copy.size(), original);
    build.log = build.ok ? log : firstErrors(log, 24);
    return build;
}

} // namespace mc::grade
