#include "patched_submission.h"

#include <algorithm>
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

bool isPatch(const json& expect) {
    return expect.contains("base") || expect.contains("replace") || expect.contains("files");
}

std::string applyReplacements(const std::string& base, const json& replace,
                              const std::string& entry, const std::string& file) {
    const std::string where = entry + "/expect.json: " + (file.empty() ? "" : file + ": ");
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

namespace {

// One file of the submission: `patch`'s base (relative to `root`), patched by its "replace" when
// `replaceNeeded` or when it has one; `file` names it in messages ("files[1]", or "" for the
// entry's only file).
PatchedFile patchedFile(const json& patch, const fs::path& root, const fs::path& entryDir,
                        const std::string& entry, const std::string& file, bool replaceNeeded) {
    const std::string where = entry + "/expect.json: " + (file.empty() ? "" : file + ": ");
    if (!patch.contains("base") || !patch["base"].is_string())
        throw PatchError(where + "a patch needs \"base\": the file it patches, "
                                 "relative to the source root (solutions/<lab>/<file>.cpp)");
    const fs::path basePath = patch["base"].get<std::string>();
    if (basePath.is_absolute() || basePath.empty())
        throw PatchError(where + "\"base\" must be relative to the source root");
    std::ifstream in(root / basePath, std::ios::binary);
    if (!in) throw PatchError(where + "cannot read its base " + basePath.string());
    std::stringstream base;
    base << in.rdbuf();
    const fs::path name = basePath.filename();
    if (fs::exists(entryDir / name))
        throw PatchError(entry + ": holds both a patch and a whole " + name.string() +
                         ": delete the file (the patch is the submission) or the patch");
    if (!replaceNeeded && !patch.contains("replace")) return {name, base.str()};
    return {name, applyReplacements(base.str(), patch.value("replace", json()), entry, file)};
}

} // namespace

std::vector<PatchedFile> patchedSubmission(const json& expect, const fs::path& root,
                                           const fs::path& entryDir) {
    const std::string entry = entryName(entryDir);
    if (!expect.contains("files")) return {patchedFile(expect, root, entryDir, entry, "", true)};
    const json& files = expect["files"];
    if (expect.contains("base") || expect.contains("replace"))
        throw PatchError(entry + "/expect.json: \"files\" and a top-level \"base\" or "
                                 "\"replace\" name two submissions: move the patch into \"files\"");
    if (!files.is_array() || files.empty())
        throw PatchError(entry + "/expect.json: \"files\" must be a non-empty array of "
                                 "{\"base\": ..., \"replace\": [...]} patches");
    std::vector<PatchedFile> out;
    for (std::size_t i = 0; i < files.size(); ++i) {
        const json& patch = files[i];
        const std::string file = "files[" + std::to_string(i) + "]";
        const std::string where = entry + "/expect.json: " + file;
        if (!patch.is_object() || patch.size() != (patch.contains("replace") ? 2u : 1u))
            throw PatchError(where + " must be {\"base\": \"path\"} or {\"base\": \"path\", "
                                     "\"replace\": [...]}");
        PatchedFile patched = patchedFile(patch, root, entryDir, entry, file, false);
        for (const PatchedFile& other : out)
            if (other.name == patched.name)
                throw PatchError(where + ": a second " + patched.name.string() +
                                 ": each file of the submission is patched once");
        out.push_back(std::move(patched));
    }
    return out;
}

std::vector<fs::path> writeInto(const std::vector<PatchedFile>& files, const fs::path& dir) {
    std::vector<fs::path> written;
    for (const PatchedFile& file : files) {
        const fs::path out = dir / file.name;
        std::ofstream stream(out, std::ios::binary);
        stream << file.text;
        stream.close();
        if (!stream) throw PatchError("cannot write " + out.string());
        written.push_back(out);
    }
    return written;
}

} // namespace catalogue
