#include "probe_build.h"

#include "object_cache.h"
#include "probe_toolchain.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/stat.h>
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

// A student file's compile may use this much memory, its processes together.
constexpr std::size_t kCompileMemoryBytes = std::size_t{2} << 30;
// Largest student source or object file the grader copies.
constexpr std::size_t kMaxCopyBytes = std::size_t{64} << 20;

std::string secondsText(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%g s", s);
    return text;
}

// One compiler run (no shell), its output appended to `log`; true when it succeeded and wrote
// `output`. A compile that runs away (a template bomb, a huge allocation) is stopped at the
// limits, and why goes to `stopped`, which the report always shows.
bool compile(const std::vector<std::string>& argv, const std::string& output,
             const std::optional<UserId>& as, const std::optional<SandboxSpec>& sandbox,
             double seconds, std::string& log, std::string& stopped) {
    ChildLimits limits;
    limits.wallSeconds = seconds;
    // Without a sandbox, a per-process limit stands in for the tree's.
    limits.memoryBytes = sandbox ? 0 : kCompileMemoryBytes;
    limits.keepOutputBytes = 64 << 10;
    limits.runAs = as;
    limits.userProcesses = 64; // without a sandbox: the compiler's own processes
    limits.sandbox = sandbox;
    const ChildResult r = runChild(argv, limits);
    log += r.output;
    const bool exited = r.outcome == ChildResult::Outcome::ExitedWithoutResult ||
                        r.outcome == ChildResult::Outcome::NonZeroExit ||
                        r.outcome == ChildResult::Outcome::ProtocolViolation;
    if (r.outcome == ChildResult::Outcome::TimedOut)
        stopped += "the compiler did not finish within " + secondsText(seconds) +
                   " and was stopped: something in the file makes it work that long (a huge "
                   "constant expression, a deep template recursion, an enormous array)\n";
    else if (!exited)
        stopped += "the compiler " + r.explanation() + "\n";
    std::error_code ec;
    return exited && r.exitCode == 0 && fs::exists(output, ec);
}

// Copies `from` into a new file `to` through descriptors: `to` must not exist (O_EXCL) and is
// never followed as a link (O_NOFOLLOW), nor is `from` when `fromMayBeLink` is false; it must be
// a regular file of at most kMaxCopyBytes. The copy is made owned by `owner` (fchown of the
// descriptor, never chown by path) and readable by its owner alone. An empty string on
// success, else what went wrong.
std::string copyByDescriptor(const fs::path& from, const fs::path& to, bool fromMayBeLink,
                             const std::optional<UserId>& owner) {
    const int in = open(from.c_str(), O_RDONLY | O_CLOEXEC | (fromMayBeLink ? 0 : O_NOFOLLOW));
    if (in < 0) return std::strerror(errno);
    struct stat st;
    if (fstat(in, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(in);
        return "not a regular file";
    }
    if (std::size_t(st.st_size) > kMaxCopyBytes) {
        close(in);
        return "larger than " + std::to_string(kMaxCopyBytes >> 20) + " MiB";
    }
    const int out = open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (out < 0) {
        const int error = errno;
        close(in);
        return std::strerror(error);
    }
    std::string problem;
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = read(in, buffer, sizeof buffer);
        if (n == 0) break;
        if (n < 0 || write(out, buffer, std::size_t(n)) != n) {
            problem = std::strerror(errno);
            break;
        }
    }
    if (problem.empty() && owner && fchown(out, owner->uid, owner->gid) != 0)
        problem = std::strerror(errno);
    close(in);
    if (close(out) != 0 && problem.empty()) problem = std::strerror(errno);
    return problem;
}

// The section names of an ELF64 little-endian object file (empty for anything else).
std::vector<std::string> elfSectionNames(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto u = [&](std::size_t at, int size) -> std::uint64_t {
        std::uint64_t v = 0;
        for (int i = 0; i < size && at + std::size_t(i) < bytes.size(); ++i)
            v |= std::uint64_t(static_cast<unsigned char>(bytes[at + std::size_t(i)])) << (8 * i);
        return v;
    };
    std::vector<std::string> names;
    if (bytes.size() < 64 ||
        bytes.compare(0, 4,
                      "\x7f"
                      "ELF") != 0 ||
        bytes[4] != 2 || bytes[5] != 1)
        return names;
    const std::uint64_t offset = u(0x28, 8), entry = u(0x3A, 2), count = u(0x3C, 2),
                        strings = u(0x3E, 2);
    if (entry < 64 || count > 65535 || offset > bytes.size() || strings >= count ||
        (bytes.size() - offset) / entry < count)
        return names;
    const std::uint64_t table = u(offset + strings * entry + 0x18, 8),
                        tableSize = u(offset + strings * entry + 0x20, 8);
    if (table > bytes.size() || tableSize > bytes.size() - table) return names;
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::uint64_t name = u(offset + i * entry, 4);
        if (name >= tableSize) continue;
        const std::size_t begin = std::size_t(table + name);
        const std::size_t end = bytes.find('\0', begin);
        names.push_back(
            bytes.substr(begin, (end == std::string::npos ? bytes.size() : end) - begin));
    }
    return names;
}

// What the link's "multiple definition of `X'" lines say, as one sentence for the student.
std::string harnessClash(const std::string& log) {
    // GNU ld quotes the name `so', gold 'so'.
    const std::string marker = "multiple definition of ";
    std::vector<std::string> names;
    for (std::size_t at = log.find(marker); at != std::string::npos;
         at = log.find(marker, at + 1)) {
        const std::size_t begin = at + marker.size() + 1, end = log.find('\'', begin);
        if (begin >= log.size() || (log[begin - 1] != '`' && log[begin - 1] != '\'') ||
            end == std::string::npos)
            continue;
        const std::string name = log.substr(begin, end - begin);
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    if (names.empty()) return "";
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < 5; ++i)
        list += (i ? ", " : "") + names[i];
    return "your file defines " + list +
           ", which the suite or the grader's probe already defines, so the probe cannot be "
           "linked: a lab file defines only the lab's functions (and helpers in an unnamed "
           "namespace or marked static), never main() or the suite's own functions\n";
}

// A new folder only the grader may use (0700); it must not exist yet.
bool makePrivateFolder(const fs::path& dir, std::string& log) {
    if (mkdir(dir.c_str(), 0700) == 0) return true;
    log = dir.string() + ": cannot make the folder: " + std::strerror(errno);
    return false;
}

// Hands a folder the grader made to `as`, by descriptor.
bool giveFolder(const fs::path& dir, const UserId& as, std::string& log) {
    const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    const bool ok = fd >= 0 && fchown(fd, as.uid, as.gid) == 0;
    if (!ok)
        log = dir.string() + ": cannot give the folder to " + as.name + ": " + std::strerror(errno);
    if (fd >= 0) close(fd);
    return ok;
}

// Whether `file` is really (links resolved) outside `folder`. The grader copies a student's file
// as its own user: a link could stand for a file the student's user may not read.
bool leadsOutOf(const fs::path& file, const fs::path& folder) {
    std::error_code fileError, dirError;
    const fs::path real = fs::canonical(file, fileError), dir = fs::canonical(folder, dirError);
    const fs::path inside = real.lexically_relative(dir);
    return fileError || dirError || inside.empty() || *inside.begin() == "..";
}
const char* const kLeadsOut =
    " leads out of the submission folder (a symbolic link): submit the file itself";

// The cache of compiled course files: $MCLAB_PROBE_CACHE ("off" for none), else the build's.
std::string cacheFolder() {
    const char* env = std::getenv("MCLAB_PROBE_CACHE");
    if (env && std::strcmp(env, "off") == 0) return "";
    return env && *env ? env : toolchain::kProbeCacheDir;
}

// A student's file begins with its own header ("sphere_light.h"), which brings in most of the
// tracer, the standard library and glm: parsing them is most of the file's compile. With GCC,
// each such header is precompiled once (in the cache, from the course's files) and put in
// `folder`, which the returned flags search first: GCC then reads the precompiled form where
// the file's first include is that header and the flags and macros match, and the header itself
// otherwise, so the object is the same either way. Returns `flags` unchanged when nothing was
// precompiled.
std::vector<std::string> withPrecompiledHeaders(const std::vector<std::string>& flags,
                                                const std::vector<fs::path>& headers,
                                                const fs::path& folder, const ObjectCache& cache,
                                                const ObjectCache::Run& compile) {
    if (!toolchain::kPrecompiledHeaders || !cache.enabled()) return flags;
    std::error_code ec;
    if (mkdir(folder.c_str(), 0755) != 0) return flags;
    bool any = false;
    for (const fs::path& header : headers) {
        if (!fs::is_regular_file(header, ec)) continue;
        const std::string gch =
            cache.precompiledHeader(flags, header.string(), folder.string(), compile);
        if (gch.empty()) continue;
        const fs::path into = folder / (header.filename().string() + ".gch");
        fs::create_hard_link(gch, into, ec);
        if (ec) fs::copy_file(gch, into, ec);
        any = any || !ec;
    }
    if (!any) return flags;
    std::vector<std::string> searched = flags;
    const auto firstInclude = std::find_if(searched.begin(), searched.end(),
                                           [](const auto& f) { return f.rfind("-I", 0) == 0; });
    searched.insert(firstInclude, "-I" + folder.string());
    return searched;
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

SandboxSpec probeSandbox(const LabSpec& spec) {
    SandboxSpec sandbox;
    sandbox.readOnly = {(fs::path(suiteRoot()) / "scenes").string()};
    sandbox.treeMemoryBytes = std::size_t(spec.memoryMiB * 1024.0 * 1024.0);
    sandbox.maxProcesses = 32;
    sandbox.tmpBytes = std::size_t{64} << 20;
    sandbox.maxFileBytes = std::size_t{32} << 20; // below /tmp's size: a big file is SIGXFSZ
    return sandbox;
}

ProbeBuild buildProbe(const LabSpec& spec, const std::string& submissionDir,
                      const std::string& workDir, const std::optional<UserId>& studentUser,
                      bool sandboxed, double compileSeconds, bool courseFiles) {
    const auto start = std::chrono::steady_clock::now();
    ProbeBuild build;
    const fs::path root = suiteRoot();
    const fs::path labDir = root / "labs" / spec.lab;
    const fs::path work = workDir, studentDir = work / "student", usesDir = work / "uses",
                   objectsDir = work / "objects";
    std::error_code ec;
    fs::remove_all(work, ec);
    fs::create_directories(work.parent_path(), ec);
    if (mkdir(work.c_str(), 0700) != 0) {
        build.log = workDir + ": cannot create the build folder: " + std::strerror(errno);
        return build;
    }
    // Others may run the probe here but not list or read the folder; the student's files and the
    // earlier labs' reference files each get a folder of their own that only its owner can open.
    fs::permissions(work, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::replace, ec);
    if (!makePrivateFolder(studentDir, build.log) || !makePrivateFolder(usesDir, build.log) ||
        !makePrivateFolder(objectsDir, build.log))
        return build;

    std::vector<std::pair<std::string, std::string>> copies; // (copy, the student's own path)
    std::vector<std::string> studentSources, gradersSources;
    std::vector<fs::path> studentHeaders; // each student file's own header, "sphere_light.h"
    for (const std::string& file : spec.studentFiles) {
        std::string found = findStudentFile(submissionDir, spec.lab, file);
        if (found.empty()) {
            build.missing = file;
            build.log = "no " + file + " in " + submissionDir + " (looked for " + spec.lab + "/" +
                        file + " and " + file + ")";
            return build;
        }
        if (studentUser && leadsOutOf(found, submissionDir)) {
            build.log = found + kLeadsOut;
            return build;
        }
        fs::path copy = studentDir / file;
        const std::string problem = copyByDescriptor(found, copy, true, studentUser);
        if (!problem.empty()) {
            build.log = found + ": cannot copy: " + problem;
            return build;
        }
        studentSources.push_back(copy.string());
        studentHeaders.push_back(labDir / (fs::path(file).stem().string() + ".h"));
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
        if (from.parent_path().parent_path() != root / "solutions") {
            // The student's own file (or the skeleton's): compiled like the lab's own files.
            if (studentUser && whose == "your own" && leadsOutOf(from, submissionDir)) {
                build.log = from.string() + kLeadsOut;
                return build;
            }
            const fs::path copy = studentDir / file;
            const std::string problem = copyByDescriptor(from, copy, true, studentUser);
            if (!problem.empty()) {
                build.log = from.string() + ": cannot copy: " + problem;
                return build;
            }
            studentSources.push_back(copy.string());
            studentHeaders.push_back(root / "labs" / usedLab /
                                     (fs::path(file).stem().string() + ".h"));
            copies.emplace_back(copy.string(), from.string());
        } else {
            fs::path copy = usesDir / usedLab / file;
            fs::create_directories(copy.parent_path(), ec);
            fs::copy_file(from, copy, fs::copy_options::overwrite_existing, ec);
            if (ec) {
                build.log = from.string() + ": cannot copy: " + ec.message();
                return build;
            }
            gradersSources.push_back(copy.string());
            copies.emplace_back(copy.string(), from.string());
        }
        usedIncludes.push_back("-I" + (root / "labs" / usedLab).string());
        build.reliedOn.push_back(labName + ": " + usedLab + "/" + file + " (" + whose + ")");
    }
    gradersSources.push_back((root / "autograder" / "labs" / spec.lab / "probe.cpp").string());
    for (const std::string& given : spec.given)
        gradersSources.push_back((root / "labs" / spec.lab / given).string());
    for (const std::string& extra : spec.probeSources)
        gradersSources.push_back((root / extra).string());

    // The student's files and the grader's are compiled with the same flags (one program, one
    // definition of every inline function), but the student's see only the student-facing
    // headers: the lab's own folder first, so "integrate.h" is the suite's, never a copy.
    std::vector<std::string> flags = {toolchain::kCompiler};
    for (const std::string& f : splitList(toolchain::kCompileFlags))
        flags.push_back(f);
    flags.push_back("-pthread");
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
    // compiled as the user its probe will run as, in a sandbox that holds only the headers.
    if (studentUser && !giveFolder(studentDir, *studentUser, build.log)) return build;
    std::optional<SandboxSpec> compileSandbox;
    if (sandboxed) {
        SandboxSpec box;
        box.readOnly = {(root / "labs").string(), (root / "common").string()};
        for (const std::string& inc : splitList(toolchain::kIncludeDirs))
            if (inc.rfind("/usr/", 0) != 0 && fs::is_directory(inc, ec))
                box.readOnly.push_back(inc);
        box.writable = studentDir.string();
        box.workingDir = studentDir.string();
        box.treeMemoryBytes = kCompileMemoryBytes;
        box.tmpBytes = std::size_t{256} << 20;
        box.maxFileBytes = kMaxCopyBytes;
        compileSandbox = box;
    }
    std::string log, stopped;
    std::vector<std::string> objects;
    build.ok = true;
    const ObjectCache cache(cacheFolder());
    auto courseCompile = [&](const std::vector<std::string>& argv, const std::string& output) {
        return compile(argv, output, std::nullopt, std::nullopt, kCompileSeconds, log, stopped);
    };
    const std::vector<std::string> studentFlags =
        withPrecompiledHeaders(flags, studentHeaders, work / "pch", cache, courseCompile);
    if (compileSandbox && studentFlags != flags)
        compileSandbox->readOnly.push_back((work / "pch").string());
    for (const std::string& source : studentSources) {
        if (courseFiles) {
            if (std::string cached = cache.object(flags, source, objectsDir, courseCompile);
                !cached.empty()) {
                objects.push_back(cached);
                continue;
            }
        }
        std::vector<std::string> argv = studentFlags;
        const std::string object = source + ".o";
        argv.insert(argv.end(), {"-c", source, "-o", object});
        build.ok = build.ok &&
                   compile(argv, object, studentUser, compileSandbox, compileSeconds, log, stopped);
        if (!build.ok && build.failedSource.empty())
            for (const auto& [copy, original] : copies)
                if (copy == source) build.failedSource = original;
        // The object is the student's file: the grader takes a copy it owns, never a link.
        if (build.ok) {
            const fs::path copy = objectsDir / fs::path(object).filename();
            const std::string problem = copyByDescriptor(object, copy, false, std::nullopt);
            if (!problem.empty()) {
                stopped += "the compiled " + fs::path(object).filename().string() +
                           " cannot be read: " + problem + "\n";
                build.ok = false;
            }
            objects.push_back(copy.string());
            for (const std::string& section : elfSectionNames(copy.string()))
                if (section.rfind(".init_array", 0) == 0 || section.rfind(".ctors", 0) == 0) {
                    build.notes.push_back(
                        fs::path(source).filename().string() +
                        " runs code before main (a constructor function, or a global object "
                        "with a constructor): allowed, and shown because that code runs before "
                        "the grader's harness starts");
                    break;
                }
        }
    }
    if (build.ok) {
        std::vector<std::string> argv = flags;
        // Where the probe finds the suite's data files (scenes), wherever it runs from.
        argv.push_back("-DMCLAB_SUITE_ROOT=\"" + root.string() + "\"");
        argv.push_back("-I" + (root / "autograder").string());
        // The grader's files are the same in every grading: compiled once, into the cache.
        std::vector<std::string> uncached;
        for (const std::string& source : gradersSources) {
            std::string cached = cache.object(argv, source, objectsDir, courseCompile);
            if (cached.empty())
                uncached.push_back(source);
            else
                objects.push_back(cached);
        }
        argv.insert(argv.end(), uncached.begin(), uncached.end());
        argv.insert(argv.end(), objects.begin(), objects.end());
        for (const std::string& f : splitList(toolchain::kLinkFlags))
            argv.push_back(f);
            // Every object of the suite's libraries is linked, used or not, so that a student's
            // definition of one of their functions (the harness's runProbe, say) clashes at link
            // time instead of silently replacing it.
#ifdef __APPLE__
        for (const std::string& lib : splitList(toolchain::kLibraries))
            argv.push_back("-Wl,-force_load," + lib);
#else
        argv.push_back("-Wl,--whole-archive");
        for (const std::string& lib : splitList(toolchain::kLibraries))
            argv.push_back(lib);
        argv.push_back("-Wl,--no-whole-archive");
#endif
        build.binary = (work / "probe").string();
        // A probe of course files alone (the reference solution's) is linked once, too.
        const std::string programKey =
            courseFiles && uncached.empty()
                ? cache.programKey(objects, splitList(toolchain::kLibraries), argv)
                : "";
        if (!programKey.empty() && cache.fetchProgram(programKey, build.binary)) {
            build.ok = true;
        } else {
            argv.insert(argv.end(), {"-o", build.binary});
            std::string linkLog;
            build.ok = compile(argv, build.binary, std::nullopt, std::nullopt, kCompileSeconds,
                               linkLog, stopped);
            if (!build.ok) stopped += harnessClash(linkLog);
            log += linkLog;
            if (build.ok && !programKey.empty()) cache.storeProgram(programKey, build.binary);
        }
    }

    // The reference solution's probe runs as the student's user, who may run it but not read
    // it (a binary needs no read permission to run).
    if (courseFiles && build.ok)
        fs::permissions(build.binary,
                        fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::replace, ec);
    build.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Name the student's own file in the messages, not the scratch copy the compiler saw.
    for (const auto& [copy, original] : copies)
        for (std::size_t at = log.find(copy); at != std::string::npos;
             at = log.find(copy, at + original.size()))
            log.replace(at, copy.size(), original);
    build.log = build.ok ? log : stopped + firstErrors(log, 24);
    return build;
}

std::string buildFolderParent() {
    std::error_code ec;
    const fs::path given = fs::temp_directory_path(ec);
    if (ec) return "/tmp";
    if (geteuid() != 0) return given.string();
    struct stat st;
    const bool rootsAlone = lstat(given.c_str(), &st) == 0 && S_ISDIR(st.st_mode) &&
                            st.st_uid == 0 &&
                            (!(st.st_mode & (S_IWGRP | S_IWOTH)) || (st.st_mode & S_ISVTX));
    return rootsAlone ? given.string() : "/tmp";
}

} // namespace mc::grade
