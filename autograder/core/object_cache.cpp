#include "object_cache.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/stat.h>
#include <unistd.h>

namespace mc::grade {

namespace fs = std::filesystem;

namespace {

// Entries kept; the least recently used beyond this are removed (a probe object is ~1 MB).
constexpr std::size_t kMaxEntries = 256;

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// What identifies a file that is not hashed: its path, size and modification time.
std::string stamp(const std::string& path) {
    struct stat st;
    if (stat(path.c_str(), &st) != 0) return path + ":missing";
    return path + ":" + std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
           std::to_string(st.st_mtim.tv_nsec);
}

// The files a make-style dependency file lists after its target's colon ("a.o: a.cpp b.h", lines
// continued by a backslash), with a backslash-escaped space read as a space in a name.
std::vector<std::string> dependencies(const std::string& depfile) {
    std::vector<std::string> files;
    const std::size_t colon = depfile.find(": ");
    if (colon == std::string::npos) return files;
    std::string name;
    for (std::size_t i = colon + 2; i <= depfile.size(); ++i) {
        const char c = i < depfile.size() ? depfile[i] : '\n';
        if (c == '\\' && i + 1 < depfile.size() && depfile[i + 1] == ' ') {
            name += ' ';
            ++i;
        } else if (c == '\\' && i + 1 < depfile.size() && depfile[i + 1] == '\n') {
            ++i;
            if (!name.empty()) files.push_back(std::move(name));
            name.clear();
        } else if (c == ' ' || c == '\n' || c == '\t') {
            if (!name.empty()) files.push_back(std::move(name));
            name.clear();
        } else {
            name += c;
        }
    }
    return files;
}

// Whether every file of a manifest ("<hash>\t<path>" lines) still has the content it had.
bool manifestHolds(const std::string& manifest) {
    std::size_t begin = 0;
    while (begin < manifest.size()) {
        const std::size_t tab = manifest.find('\t', begin), end = manifest.find('\n', begin);
        if (tab == std::string::npos || end == std::string::npos || tab > end) return false;
        const std::string path = manifest.substr(tab + 1, end - tab - 1);
        std::ifstream in(path, std::ios::binary);
        if (!in) return false;
        const std::string text{std::istreambuf_iterator<char>(in),
                               std::istreambuf_iterator<char>()};
        if (hashText(text) != manifest.substr(begin, tab - begin)) return false;
        begin = end + 1;
    }
    return true;
}

std::string joined(const std::vector<std::string>& items) {
    std::string s;
    for (const std::string& item : items)
        s += item + '\0';
    return s;
}

// A name no other writer in this process or another uses at the same time.
std::string temporaryName(const std::string& folder, const std::string& name) {
    static std::atomic<unsigned> counter{0};
    return folder + "/." + name + "." + std::to_string(getpid()) + "." + std::to_string(counter++) +
           ".tmp";
}

} // namespace

std::string hashText(const std::string& text, const std::string& seed) {
    std::uint64_t h = 14695981039346656037ull;
    for (const std::string* s : {&seed, &text})
        for (unsigned char c : *s) {
            h ^= c;
            h *= 1099511628211ull;
        }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return hex;
}

ObjectCache::ObjectCache(std::string folder) {
    if (folder.empty()) return;
    if (mkdir(folder.c_str(), 0700) != 0 && errno != EEXIST) return;
    struct stat st;
    if (lstat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != geteuid() ||
        (st.st_mode & 077) != 0)
        return;
    folder_ = std::move(folder);
}

std::string ObjectCache::object(const std::vector<std::string>& flags, const std::string& source,
                                const std::string& scratch, const Run& run) const {
    return compiled(flags, source, {"-c"}, ".o", scratch, run);
}

std::string ObjectCache::precompiledHeader(const std::vector<std::string>& flags,
                                           const std::string& header, const std::string& scratch,
                                           const Run& run) const {
    return compiled(flags, header, {"-x", "c++-header"}, ".gch", scratch, run);
}

std::string ObjectCache::compiled(const std::vector<std::string>& flags, const std::string& source,
                                  const std::vector<std::string>& mode, const std::string& suffix,
                                  const std::string& scratch, const Run& run) const {
    if (!enabled() || flags.empty()) return "";
    // The source by its content (so a copy elsewhere is the same source), the headers it
    // includes by path and content, as the manifest written by its last compile lists them.
    const std::string sourceKey =
        hashText(readAll(source), joined(flags) + joined(mode) + stamp(flags[0]));
    const std::string manifestFile = folder_ + "/" + sourceKey + ".deps";
    std::error_code ec;
    if (const std::string manifest = readAll(manifestFile);
        !manifest.empty() && manifestHolds(manifest)) {
        const std::string cached = folder_ + "/" + hashText(manifest, sourceKey) + suffix;
        if (fs::is_regular_file(cached, ec)) {
            const auto now = fs::file_time_type::clock::now(); // recently used
            fs::last_write_time(cached, now, ec);
            fs::last_write_time(manifestFile, now, ec);
            return cached;
        }
    }
    const std::string depfile = (fs::path(scratch) / (hashText(source).substr(0, 8) + "-" +
                                                      fs::path(source).filename().string() + ".d"))
                                    .string();
    const std::string temporary = temporaryName(folder_, sourceKey + suffix);
    std::vector<std::string> argv = flags;
    argv.insert(argv.end(), {"-MD", "-MF", depfile});
    argv.insert(argv.end(), mode.begin(), mode.end());
    argv.insert(argv.end(), {source, "-o", temporary});
    const bool ok = run(argv, temporary);
    std::string manifest;
    for (const std::string& file : dependencies(readAll(depfile)))
        if (file != source) manifest += hashText(readAll(file)) + "\t" + file + "\n";
    fs::remove(depfile, ec);
    const std::string cached = folder_ + "/" + hashText(manifest, sourceKey) + suffix;
    if (!ok || rename(temporary.c_str(), cached.c_str()) != 0) {
        fs::remove(temporary, ec);
        return "";
    }
    const std::string temporaryManifest = temporaryName(folder_, sourceKey + ".deps");
    const bool written = bool(std::ofstream(temporaryManifest, std::ios::binary) << manifest);
    if (!written || rename(temporaryManifest.c_str(), manifestFile.c_str()) != 0)
        fs::remove(temporaryManifest, ec); // the entry stays; the next lookup compiles again
    prune();
    return cached;
}

std::string ObjectCache::programKey(const std::vector<std::string>& objects,
                                    const std::vector<std::string>& libraries,
                                    const std::vector<std::string>& flags) const {
    std::string identity = joined(flags) + stamp(flags.empty() ? "" : flags[0]);
    for (const std::string& object : objects)
        identity += fs::path(object).parent_path() == folder_ ? fs::path(object).filename().string()
                                                              : hashText(readAll(object));
    for (const std::string& library : libraries)
        identity += stamp(library);
    return hashText(identity);
}

bool ObjectCache::fetchProgram(const std::string& key, const std::string& to) const {
    if (!enabled()) return false;
    const std::string cached = folder_ + "/" + key + ".probe";
    std::error_code ec;
    if (!fs::is_regular_file(cached, ec)) return false;
    fs::last_write_time(cached, fs::file_time_type::clock::now(), ec);
    if (!fs::copy_file(cached, to, fs::copy_options::overwrite_existing, ec) || ec) return false;
    fs::permissions(to,
                    fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                        fs::perms::others_read | fs::perms::others_exec,
                    fs::perm_options::replace, ec);
    return !ec;
}

void ObjectCache::storeProgram(const std::string& key, const std::string& from) const {
    if (enabled()) store(from, key + ".probe");
}

void ObjectCache::store(const std::string& from, const std::string& name) const {
    const std::string temporary = temporaryName(folder_, name);
    std::error_code ec;
    if (fs::copy_file(from, temporary, ec) &&
        rename(temporary.c_str(), (folder_ + "/" + name).c_str()) == 0) {
        prune();
        return;
    }
    fs::remove(temporary, ec);
}

void ObjectCache::prune() const {
    std::vector<std::pair<fs::file_time_type, fs::path>> entries;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder_, ec))
        if (entry.path().filename().string().front() != '.')
            entries.emplace_back(entry.last_write_time(ec), entry.path());
    if (entries.size() <= kMaxEntries) return;
    std::sort(entries.begin(), entries.end());
    for (std::size_t i = 0; i + kMaxEntries < entries.size(); ++i)
        fs::remove(entries[i].second, ec);
}

} // namespace mc::grade
