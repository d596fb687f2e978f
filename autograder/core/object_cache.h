// A cache of what the grader compiles from the course's own files (each lab's probe main, the
// reference solutions, the reference probe, the precompiled header of each lab's student-facing
// header), so that a grading compiles only the student's files, and those quickly.
//
// An object is keyed by the compile's flags, the compiler (path, size, modification time), the
// source's content, and the path and content of every header it included, as the compiler's
// dependency list of the object's compile names them (a manifest beside the object). A lookup
// hashes the source and those headers, and does not run the compiler: a change to the source or
// any header it includes is a miss. (Not seen: a new header that would now shadow an included
// one earlier on the include path; the course's own folders get none while a grader runs.) A
// linked program is keyed by the keys of its objects, its libraries (path, size, modification
// time) and the link's flags. Entries are written to a temporary name and renamed, so
// concurrent graders share one cache safely.
//
// Only course files may go through the cache: a student's file is compiled in its sandbox every
// time. The cache folder must be the grader's own: a folder (not a link) owned by the effective
// user with no access for group or others; otherwise, or when it cannot be made, the cache is off
// and every compile runs as before.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mc::grade {

class ObjectCache {
public:
    /// One compiler run: argv (argv[0] the compiler), expected to write `output`; true on
    /// success. Its messages are the caller's to keep.
    using Run =
        std::function<bool(const std::vector<std::string>& argv, const std::string& output)>;

    /// A cache in `folder` (made 0700 when missing); "" turns it off.
    explicit ObjectCache(std::string folder);

    bool enabled() const { return !folder_.empty(); }

    /// The object file compiled from `source` with `flags` (flags[0] the compiler, then options;
    /// no -c, -M or -o), from the cache or compiled into it now (with -MD -MF: `run` must write
    /// the dependency file too). `scratch` is a folder of the caller's for that file. Empty when
    /// the cache is off or a compile failed (the caller then compiles the source itself, and sees
    /// the compiler's messages).
    std::string object(const std::vector<std::string>& flags, const std::string& source,
                       const std::string& scratch, const Run& run) const;

    /// The precompiled header (GCC's .gch) of `header` compiled with `flags`, as object() does.
    /// GCC uses it in place of the header only where the compile's flags and macros match, and
    /// reads the header itself otherwise: it changes a compile's time, never its result.
    std::string precompiledHeader(const std::vector<std::string>& flags, const std::string& header,
                                  const std::string& scratch, const Run& run) const;

    /// The key of a program linked from `objects` (paths this cache returned, or other files,
    /// keyed by content) with `libraries` and `flags`.
    std::string programKey(const std::vector<std::string>& objects,
                           const std::vector<std::string>& libraries,
                           const std::vector<std::string>& flags) const;
    /// Copies the cached program of `key` to `to` (executable); false when there is none.
    bool fetchProgram(const std::string& key, const std::string& to) const;
    /// Stores the linked program `from` under `key`.
    void storeProgram(const std::string& key, const std::string& from) const;

private:
    std::string folder_;
    std::string compiled(const std::vector<std::string>& flags, const std::string& source,
                         const std::vector<std::string>& mode, const std::string& suffix,
                         const std::string& scratch, const Run& run) const;
    void store(const std::string& from, const std::string& name) const;
    void prune() const;
};

/// 64-bit FNV-1a of `text`, as 16 hex digits (the cache's keys).
std::string hashText(const std::string& text, const std::string& seed = "");

} // namespace mc::grade
