#include "probe_build.h"

#include "probe_toolchain.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <unistd.h>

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

// One compiler run (no shell), its output appended to `log`; true when it succeeded and wrote
// `output`. A compile that runs away (a template bomb) is stopped at the time limit.
bool compile(const std::vector<std::string>& argv, const std::string& output,
             const std::optional<UserId>& as, std::string& log) {
    ChildLimits limits;
    limits.wallSeconds = 300;
    limits.memoryBytes = 0; // the compiler needs what it needs; the machine's limits apply
    limits.keepOutputBytes = 64 << 10;
    limits.runAs = as;
    const ChildResult r = runChild(argv, limits);
    log += r.output;
    const bool exited = r.outcome == ChildResult::Outcome::ExitedWithoutResult ||
                        r.outcome == ChildResult::Outcome::NonZeroExit;
    if (!exited) log += "\nthe compiler " + r.explanation() + "\n";
    std::error_code ec;
    return exited && r.exitCode == 0 && fs::exists(output, ec);
}

// A folder only its owner may use (0700), owned by `as` when given.
bool makePrivateFolder(const fs::path& dir, const std::optional<UserId>& as, std::string& log) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace, ec);
    if (!ec && as && chown(dir.c_str(), as->uid, as->gid) != 0)
        ec = std::error_code(errno, std::generic_category());
    if (ec) log = dir.string() + ": cannot prepare the folder: " + ec.message();
    return !ec;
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
                      const std::string& workDir, const std::optional<UserId>& studentUser) {
    const auto start = std::chrono::steady_clock::now();
    ProbeBuild build;
    const fs::path root = suiteRoot();
    const fs::path labDir = root / "labs" / spec.lab;
    const fs::path work = workDir, studentDir = work / "student", usesDir = work / "uses";
    std::error_code ec;
    fs::remove_all(work, ec);
    fs::create_directories(work, ec);
    if (ec) {
        build.log = workDir + ": cannot create the build folder: " + ec.message();
        return build;
    }
    // Others may run the probe here but not list or read the folder; the student's files and the
    // earlier labs' reference files each get a folder of their own that only its owner can open.
    fs::permissions(work, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::replace, ec);
    if (!makePrivateFolder(studentDir, studentUser, build.log) ||
        !makePrivateFolder(usesDir, std::nullopt, build.log))
        return build;

    std::vector<std::pair<std::string, std::string>> copies; // (copy, the student's own path)
    std::vector<std::string> studentSources, gradersSources;
    for (const std::string& file : spec.studentFiles) {
        std::string found = findStudentFile(submissionDir, spec.lab, file);
        if (found.empty()) {
            build.missing = file;
            build.log = "no " + file + " in " + submissionDir + " (looked for " + spec.lab + "/" +
                        file + " and " + file + ")";
            return build;
        }
        // The grader copies as its own user: a link could stand for a file the student's user
        // may not read (a reference solution).
        if (studentUser) {
            std::error_code fileError, dirError;
            const fs::path real = fs::canonical(found, fileError),
                           dir = fs::canonical(submissionDir, dirError);
            const fs::path inside = real.lexically_relative(dir);
            if (fileError || dirError || inside.empty() || *inside.begin() == "..") {
                build.log = found + " leads out of the submission folder (a symbolic link): " +
                            "submit the file itself";
                return build;
            }
        }
        fs::path copy = studentDir / file;
        fs::copy_file(found, copy, fs::copy_options::overwrite_existing, ec);
        if (!ec && studentUser && chown(copy.c_str(), studentUser->uid, studentUser->gid) != 0)
            ec = std::error_code(errno, std::generic_category());
        if (ec) {
            build.log = found + ": cannot copy: " + ec.message();
            return build;
        }
        studentSources.push_back(copy.string());
        copies.emplace_back(copy.string(), found);
    }
    std::vector<std::string> usedIncludes;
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
        fs::path copy = usesDir / usedLab / file;
        fs::create_directories(copy.parent_path(), ec);
        fs::copy_file(from, copy, fs::copy_options::overwrite_existing, ec);
        if (ec) {
            build.log = from.string() + ": cannot copy: " + ec.message();
            return build;
        }
        gradersSources.push_back(copy.string());
        copies.emplace_back(copy.string(), from.string());
        usedIncludes.push_back("-I" + (root / "labs" / usedLab).string());
        build.reliedOn.push_back(labName + ": " + usedLab + "/" + file + " (" + whose + ")");
    }
    gradersSources.push_back((root / "autograder" / "labs" / spec.lab / "probe.cpp").string());
    for (const std::string& extra : spec.probeSources)
        gradersSources.push_back((root / extra).string());

    // The student's files and the grader's are compiled with the same flags (one program, one
    // definition of every inline function), but the student's see only the student-facing
    // headers: the lab's own folder first, so "integrate.h" is the suite's, never a copy.
    std::vector<std::string> flags = {toolchain::kCompiler, "-std=c++17", "-O2", "-DNDEBUG",
                                      "-pthread"};
    for (const std::string& d : splitList(toolchain::kDefinitions))
        flags.push_back("-D" + d);
    flags.push_back("-I" + labDir.string());
    flags.push_back("-I" + (root / "labs").string());
    flags.push_back("-I" + (root / "common").string());
    flags.insert(flags.end(), usedIncludes.begin(), usedIncludes.end());
    const std::vector<std::string> implicit = splitList(toolchain::kImplicitIncludeDirs);
    for (const std::string& inc : splitList(toolchain::kIncludeDirs))
        if (std::find(implicit.begin(), implicit.end(), inc) == implicit.end()) {
            flags.push_back("-isystem");
            flags.push_back(inc);
        }

    // Student code runs at compile time too (an #include can read any file it names), so it is
    // compiled as the user its probe will run as.
    std::string log;
    std::vector<std::string> objects;
    build.ok = true;
    for (const std::string& source : studentSources) {
        std::vector<std::string> argv = flags;
        const std::string object = source + ".o";
        argv.insert(argv.end(), {"-c", source, "-o", object});
        build.ok = build.ok && compile(argv, object, studentUser, log);
        objects.push_back(object);
    }
    if (build.ok) {
        std::vector<std::string> argv = flags;
        // Where the probe finds the suite's data files (scenes), wherever it runs from.
        argv.push_back("-DMCLAB_SUITE_ROOT=\"" + root.string() + "\"");
        argv.push_back("-I" + (root / "autograder").string());
        argv.insert(argv.end(), gradersSources.begin(), gradersSources.end());
        argv.insert(argv.end(), objects.begin(), objects.end());
        for (const std::string& lib : splitList(toolchain::kLibraries))
            argv.push_back(lib);
        build.binary = (work / "probe").string();
        argv.insert(argv.end(), {"-o", build.binary});
        build.ok = compile(argv, build.binary, std::nullopt, log);
    }
    build.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Name the student's own file in the messages, not the scratch copy the compiler saw.
    for (const auto& [copy, original] : copies)
        for (std::size_t at = log.find(copy); at != std::string::npos;
             at = log.find(copy, at + original.size()))
            log.replace(at, copy.size(), original);
    build.log = build.ok ? log : firstErrors(log, 24);
    return build;
}

} // namespace mc::grade
