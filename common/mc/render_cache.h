// A folder of finished renders and timed runs, each kept under a key made of everything that
// produced it (the program's own executable, the scene file's contents, every setting), so that a
// program run again with nothing changed reads its results back instead of computing them.
//
// An entry NAME with key KEY is two files in the folder: NAME-KEY.pfm, the image (absent for an
// entry without one), and NAME-KEY.entry, a text record written after it: the key, the image's
// byte count and checksum, the entry's named values, and a last line with the checksum of all the
// lines before it. An entry is read back only when every check holds, so a truncated or altered
// file is never taken for a result: it is a miss, reported, and rendered again.
#pragma once

#include "mc/image.h"

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace mc {

/// What one entry holds: an image (empty for a timed run that made none) and named values
/// (times, counts, a summary line), each a single line of text.
struct CacheEntry {
    Image image;
    std::map<std::string, std::string> values;
};

/// The cache folder a program writing into `outDir` shares with the demo's other programs:
/// render-cache beside it (out/04_area_light gives out/render-cache), as an absolute path.
std::string renderCacheBeside(const std::string& outDir);

/// The running program's own executable, hashed once (16 hex digits): a program rebuilt with other
/// code is another key, an unchanged rebuild the same one. "" where it cannot be read.
const std::string& runningProgramKey();

class RenderCache {
public:
    /// Entries live in `dir`, created by the first store. With an empty `programKey` the cache is
    /// off: every lookup misses and nothing is stored.
    explicit RenderCache(std::string dir, std::string programKey = runningProgramKey());

    const std::string& dir() const { return dir_; }
    bool enabled() const { return !programKey_.empty(); }

    /// The key of a result: 16 hex digits of a hash over the program key and every part, in order
    /// and each delimited, so that ("ab", "c") and ("a", "bc") differ.
    std::string key(const std::vector<std::string>& parts) const;

    /// Reads entry `name` with `key` into `entry` and counts it as reused. False, leaving `entry`
    /// unchanged, when there is none or when it fails a check (then prints a note naming the
    /// entry and what was wrong on stdout).
    bool load(const std::string& name, const std::string& key, CacheEntry& entry);

    /// Writes entry `name` with `key` (a value holding a newline is refused), then removes every
    /// other key's entry of `name`, so the folder keeps one entry per name, and any image of the
    /// cache's first layout (STEM-TAG-KEY.pfm, from before entries had records). Counts it as
    /// rendered whether or not it could be written. `name` must be a file stem without '-' or '/'.
    /// False with `error` set when the entry could not be written (or the cache is off).
    bool store(const std::string& name, const std::string& key, const CacheEntry& entry,
               std::string* error);

    int reused() const { return reused_; }
    int rendered() const { return rendered_; }
    /// "render cache: 3 rendered, 12 reused from DIR", or "render cache: off (...)".
    std::string summary() const;

private:
    std::string dir_, programKey_;
    int reused_ = 0, rendered_ = 0;
};

/// A measured result that is not an image (a benchmark's cell), as the text value "cell" of
/// entry `name` under `key`: read back with `parse(text, value)` when the cache holds a sound entry
/// that parse accepts (*reused set), else `measure()`, stored as `format(value)` writes it (a
/// failed store is noted on stdout and costs only the reuse next time).
template <class T, class Parse, class Format, class Measure>
T cachedCell(RenderCache& cache, const std::string& name, const std::string& key, Parse parse,
             Format format, Measure measure, bool* reused) {
    CacheEntry entry;
    T value{};
    if (cache.load(name, key, entry) && parse(entry.values["cell"], value)) {
        *reused = true;
        return value;
    }
    value = measure();
    entry.values = {{"cell", format(value)}};
    std::string error;
    if (!cache.store(name, key, entry, &error))
        std::printf("note: %s is not cached (%s)\n", name.c_str(), error.c_str());
    return value;
}

} // namespace mc
