#include "patched_submission.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace catalogue {

namespace {

std::size_t occurrences(const std::string& text, const std::string& part) {
    std::size_t count = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
        ++count;
    return count;
}

// The old text as the message quotes it: its first line, shortened.
std::string quoted(const std::string& old) {
    const std::string line = old.substr(0, std::min<std::size_t>(old.find('\n'), 60));
    return "\"" + line + (line.size() < old.size() ? "..." : "") + "\"";
}

} // namespace

std::string entryName(const fs::path& entryDir) {
    const fs::path normal = entryDir.lexically_normal();
    const fs::path dir = normal.filename().empty() ? normal.parent_path() : normal;
    return (dir.parent_path().filename() / dir.filename()).generic_string();
}

bool isMistakeEntry(const std::string& entry) {
    const std::size_t slash = entry.find('/');
    if (slash == std::string::npos || slash < 4) return false;
    const auto digit = [&](std::size_t i) {
        return std::isdigit(static_cast<unsigned char>(entry[i])) != 0;
    };
    const bool labFolder = digit(0) && digit(1) && entry[2] == '_'; // 01_integrate, not hostile
    return labFolder && entry.compare(slash + 1, 8, "correct-") != 0;
}

bool isPatch(const json& expect) {
    return expect.contains("base") || expect.contains("replace");
}

std::string applyReplacements(const std::string& base, const json& replace,
                              const std::string& entry) {
    const std::string where = entry + "/expect.json: ";
    if (!replace.is_array() || replace.empty())
        throw PatchError(where + "\"replace\" must be a non-empty array of {\"old\": ..., "
                                 "\"new\": ...} pairs");
    std::string text = base;
    for (std::size_t i = 0; i < replace.size(); ++i) {
        const json& pair = replace[i];
        const std::string name = where + "replace pair " + std::to_string(i + 1);
        if (!pair.is_object() || !pair.contains("old") || !pair["old"].is_string() ||
            !pair.contains("new") || !pair["new"].is_string() || pair.size() != 2)
            throw PatchError(name + " must be {\"old\": \"text\", \"new\": \"text\"}");
        const std::string old = pair["old"], replacement = pair["new"];
        if (old.empty()) throw PatchError(name + " has an empty \"old\"");
        const std::size_t count = occurrences(text, old);
        if (count == 0)
            throw PatchError(name + ": its old text " + quoted(old) +
                             " is not in the base (it changed?): copy the base's current "
                             "lines into \"old\"");
        if (count > 1)
            throw PatchError(name + ": its old text " + quoted(old) + " occurs " +
                             std::to_string(count) +
                             " times in the base: lengthen \"old\" with the line before or "
                             "after it until it occurs once");
        text.replace(text.find(old), old.size(), replacement);
    }
    return text;
}

PatchedFile patchedSubmission(const json& expect, const fs::path& root, const fs::path& entryDir) {
    const std::string entry = entryName(entryDir);
    if (!expect.contains("base") || !expect["base"].is_string())
        throw PatchError(entry + "/expect.json: a patch needs \"base\": the file it patches, "
                                 "relative to the source root (solutions/<lab>/<file>.cpp)");
    const fs::path basePath = expect["base"].get<std::string>();
    if (basePath.is_absolute() || basePath.empty())
        throw PatchError(entry + "/expect.json: \"base\" must be relative to the source root");
    std::ifstream in(root / basePath, std::ios::binary);
    if (!in) throw PatchError(entry + "/expect.json: cannot read its base " + basePath.string());
    std::stringstream base;
    base << in.rdbuf();
    const fs::path name = basePath.filename();
    if (fs::exists(entryDir / name))
        throw PatchError(entry + ": holds both a patch and a whole " + name.string() +
                         ": delete the file (the patch is the mistake) or the patch");
    return {name, applyReplacements(base.str(), expect.value("replace", json()), entry)};
}

fs::path writeInto(const PatchedFile& file, const fs::path& dir) {
    const fs::path out = dir / file.name;
    std::ofstream stream(out, std::ios::binary);
    stream << file.text;
    stream.close();
    if (!stream) throw PatchError("cannot write " + out.string());
    return out;
}

} // namespace catalogue
