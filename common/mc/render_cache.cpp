#include "mc/render_cache.h"

#include "mc/text_file.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace mc {

namespace fs = std::filesystem;

namespace {

const char* const kHeader = "mclab render cache entry 1";

bool readBytes(const std::string& path, std::string& bytes) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return !in.bad();
}

std::uint64_t fnv(const std::string& text, std::uint64_t h = 14695981039346656037ull) {
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string hex(std::uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

bool isKeyFile(const std::string& file, const std::string& prefix) {
    if (file.rfind(prefix, 0) != 0) return false;
    const std::string rest = file.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    if (dot != 16 || (rest.substr(dot) != ".pfm" && rest.substr(dot) != ".entry")) return false;
    return rest.find_first_not_of("0123456789abcdef") == dot;
}

// A slide render of the cache's first layout (stem-tag-key.pfm, no record): a name never holds a
// '-' now, so nothing stored today looks like one, and a folder from before sheds them.
bool isFirstLayoutFile(const std::string& file) {
    const std::size_t dash = file.find('-');
    return dash != std::string::npos && file.find('-', dash + 1) != std::string::npos &&
           file.size() > 4 && file.compare(file.size() - 4, 4, ".pfm") == 0;
}

// The record's text: every line but the last, which is "end <checksum of those lines>".
std::string recordText(const std::string& key, const std::string& imageLine,
                       const std::map<std::string, std::string>& values) {
    std::string text = std::string(kHeader) + "\nkey " + key + "\n" + imageLine + "\n";
    for (const auto& [name, value] : values)
        text += "value " + name + " " + value + "\n";
    return text;
}

} // namespace

std::string renderCacheBeside(const std::string& outDir) {
    return (fs::absolute(outDir).lexically_normal().parent_path() / "render-cache").string();
}

const std::string& runningProgramKey() {
    static const std::string key = [] {
        std::error_code ec;
        const fs::path self = fs::read_symlink("/proc/self/exe", ec);
        std::string bytes;
        if (ec || !readBytes(self.string(), bytes) || bytes.empty()) return std::string();
        return hex(fnv(bytes));
    }();
    return key;
}

RenderCache::RenderCache(std::string dir, std::string programKey)
    : dir_(std::move(dir)), programKey_(std::move(programKey)) {}

std::string RenderCache::key(const std::vector<std::string>& parts) const {
    std::uint64_t h = fnv(programKey_);
    for (const std::string& part : parts)
        h = fnv(std::to_string(part.size()) + ":" + part, h);
    return hex(h);
}

bool RenderCache::load(const std::string& name, const std::string& key, CacheEntry& entry) {
    if (!enabled()) return false;
    const std::string base = (fs::path(dir_) / (name + "-" + key)).string();
    std::string record;
    if (!readBytes(base + ".entry", record)) return false; // not there: a plain miss
    auto corrupt = [&](const std::string& why) {
        std::printf("note: render cache entry %s.entry is damaged (%s); rendering it again\n",
                    base.c_str(), why.c_str());
        return false;
    };
    const std::size_t endLine = record.rfind("end ");
    if (endLine == std::string::npos || (endLine > 0 && record[endLine - 1] != '\n'))
        return corrupt("no end line: truncated");
    const std::string body = record.substr(0, endLine);
    if (record.substr(endLine) != "end " + hex(fnv(body)) + "\n")
        return corrupt("its checksum does not match its contents");

    std::istringstream lines(body);
    std::string line, imageBytes, imageSum;
    CacheEntry read;
    std::getline(lines, line);
    if (line != kHeader) return corrupt("not a cache entry of this version");
    std::getline(lines, line);
    if (line != "key " + key) return corrupt("it holds another key");
    std::getline(lines, line);
    std::istringstream imageLine(line);
    std::string word;
    imageLine >> word >> imageBytes >> imageSum;
    if (word != "image") return corrupt("no image line");
    while (std::getline(lines, line)) {
        if (line.rfind("value ", 0) != 0) return corrupt("an unknown line");
        const std::size_t space = line.find(' ', 6);
        if (space == std::string::npos) return corrupt("a value without a name");
        read.values[line.substr(6, space - 6)] = line.substr(space + 1);
    }
    if (imageBytes != "none") {
        std::string pfm, error;
        if (!readBytes(base + ".pfm", pfm)) return corrupt("its image " + base + ".pfm is missing");
        if (std::to_string(pfm.size()) != imageBytes)
            return corrupt("its image has " + std::to_string(pfm.size()) + " bytes, not " +
                           imageBytes);
        if (hex(fnv(pfm)) != imageSum) return corrupt("its image's checksum does not match");
        if (!readPfm(base + ".pfm", read.image, &error)) return corrupt(error);
    }
    entry = std::move(read);
    ++reused_;
    return true;
}

bool RenderCache::store(const std::string& name, const std::string& key, const CacheEntry& entry,
                        std::string* error) {
    ++rendered_;
    auto fail = [&](const std::string& why) {
        if (error) *error = why;
        return false;
    };
    if (!enabled()) return fail("the render cache is off (the program's executable is unreadable)");
    if (name.empty() || name.find_first_of("-/") != std::string::npos)
        return fail("a render cache name must be a file stem without '-' or '/': '" + name + "'");
    for (const auto& [valueName, value] : entry.values)
        if (valueName.find_first_of(" \n") != std::string::npos ||
            value.find('\n') != std::string::npos)
            return fail("render cache value '" + valueName + "' has a space or newline");
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) return fail("cannot create " + dir_ + ": " + ec.message());

    const std::string base = (fs::path(dir_) / (name + "-" + key)).string();
    std::string imageLine = "image none";
    if (!entry.image.empty()) {
        std::string pfm;
        if (!writePfm(base + ".pfm", entry.image, error)) return false;
        if (!readBytes(base + ".pfm", pfm)) return fail("cannot read back " + base + ".pfm");
        imageLine = "image " + std::to_string(pfm.size()) + " " + hex(fnv(pfm));
    }
    const std::string body = recordText(key, imageLine, entry.values);
    if (!writeTextFileAtomically(base + ".entry", body + "end " + hex(fnv(body)) + "\n", error))
        return false;

    const std::string prefix = name + "-", kept = name + "-" + key + ".";
    for (const auto& file : fs::directory_iterator(dir_, ec)) {
        const std::string filename = file.path().filename().string();
        if ((isKeyFile(filename, prefix) && filename.rfind(kept, 0) != 0) ||
            isFirstLayoutFile(filename))
            fs::remove(file.path(), ec);
    }
    return true;
}

std::string RenderCache::summary() const {
    if (!enabled()) return "render cache: off (the program's executable is unreadable)";
    return "render cache: " + std::to_string(rendered_) + " rendered, " + std::to_string(reused_) +
           " reused from " + dir_;
}

} // namespace mc
