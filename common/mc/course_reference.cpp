#include "mc/course_reference.h"

#include "mc/text_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

// stb's zlib: the compressor is compiled with stb_image_write (stb_impl.cpp); the decompressor
// comes from stb_image, compiled here with internal linkage only (STB_IMAGE_STATIC) so that it
// cannot clash with another translation unit's copy. Its warnings are not ours.
extern "C" unsigned char* stbi_zlib_compress(unsigned char* data, int data_len, int* out_len,
                                             int quality);

#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wall"
#pragma clang diagnostic ignored "-Wextra"
#pragma clang diagnostic ignored "-Wpedantic"
#pragma clang diagnostic ignored "-Wshadow"
#pragma clang diagnostic ignored "-Wunused-function"
#pragma clang diagnostic ignored "-Wcast-qual"
#elif defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG // brings the zlib decoder; nothing else of stb_image is used
#define STBI_NO_STDIO
#define STBI_NO_LINEAR
#define STBI_NO_HDR
#include <stb/stb_image.h>
#if defined(__clang__)
#pragma clang diagnostic pop
#elif defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace mc {

namespace {

constexpr const char* kMagic = "mclab course reference 1";
constexpr int kCodeSteps = 65534; // codes 1..65535

bool fail(std::string* error, const std::string& path, const std::string& message) {
    if (error) *error = path + ": " + message;
    return false;
}

std::string hex16(std::uint64_t v) {
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)v);
    return buf;
}

} // namespace

std::uint64_t sceneTextHash(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : text) {
        if (c == '\r') continue;
        h ^= std::uint64_t(static_cast<unsigned char>(c));
        h *= 0x100000001b3ULL;
    }
    return h;
}

std::string courseReferenceDir(const std::string& root) {
    return root + "/autograder/references/course";
}

std::string courseReferencePath(const std::string& root, const std::string& lab,
                                const std::string& scene, int width, int height,
                                std::uint64_t seed) {
    return courseReferenceDir(root) + "/" + lab + "/" + scene + "_" + std::to_string(width) + "x" +
           std::to_string(height) + "_seed" + std::to_string(seed) + ".mcref";
}

bool writeCourseReference(const std::string& path, const CourseReference& r, std::string* error) {
    const Image& im = r.image;
    if (im.empty()) return fail(error, path, "the image is empty");
    if (r.spp < 1) return fail(error, path, "spp must be at least 1");
    if (r.producedBy.find('\n') != std::string::npos)
        return fail(error, path, "produced_by must be one line");
    const std::vector<float>& v = im.data();
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i]) || v[i] < 0.0f) {
            const std::size_t p = i / 3;
            return fail(error, path,
                        "pixel (" + std::to_string(p % std::size_t(im.width())) + ", " +
                            std::to_string(p / std::size_t(im.width())) +
                            ") is NaN, Inf or negative; a reference holds radiance only");
        }
        if (v[i] > 0.0f) {
            lo = std::fmin(lo, double(v[i]));
            hi = std::fmax(hi, double(v[i]));
        }
    }
    // Whole stops, so the header's numbers are exact in text.
    int log2Min = 0, log2Max = 1;
    if (hi > 0.0) {
        log2Min = int(std::floor(std::log2(lo)));
        log2Max = std::max(log2Min + 1, int(std::ceil(std::log2(hi))));
    }
    const double span = double(log2Max - log2Min);
    const std::size_t n = v.size();
    std::vector<unsigned char> planes(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        unsigned code = 0;
        if (v[i] > 0.0f) {
            const double t = (std::log2(double(v[i])) - log2Min) / span * kCodeSteps;
            code = 1u + unsigned(std::lround(std::fmin(std::fmax(t, 0.0), double(kCodeSteps))));
        }
        planes[i] = static_cast<unsigned char>(code >> 8);
        planes[n + i] = static_cast<unsigned char>(code & 0xffu);
    }
    int packedBytes = 0;
    unsigned char* packed = stbi_zlib_compress(planes.data(), int(planes.size()), &packedBytes, 9);
    if (!packed) return fail(error, path, "could not compress the pixels");
    std::ostringstream header;
    header << kMagic << "\nwidth " << im.width() << "\nheight " << im.height() << "\nseed "
           << r.seed << "\nspp " << r.spp << "\nscene_hash " << hex16(r.sceneHash) << "\nlog2_min "
           << log2Min << "\nlog2_max " << log2Max << "\nproduced_by " << r.producedBy << "\nend\n";
    std::string contents = header.str();
    contents.append(reinterpret_cast<const char*>(packed), std::size_t(packedBytes));
    std::free(packed);
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) return fail(error, path, "cannot create its folder: " + ec.message());
    return writeTextFileAtomically(path, contents, error);
}

bool readCourseReference(const std::string& path, CourseReference& out, std::string* error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(error, path, "no such file (or it cannot be read)");
    std::string line;
    if (!std::getline(in, line) || line != kMagic)
        return fail(error, path,
                    "not a course reference (its first line is not \"" + std::string(kMagic) +
                        "\")");
    CourseReference r;
    long long width = -1, height = -1, spp = -1;
    long long log2Min = 0, log2Max = 0;
    bool haveSeed = false, haveHash = false, haveMin = false, haveMax = false, haveBy = false;
    for (;;) {
        if (!std::getline(in, line)) return fail(error, path, "the header has no \"end\" line");
        if (line == "end") break;
        const std::size_t space = line.find(' ');
        const std::string key = line.substr(0, space);
        const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
        char* end = nullptr;
        auto integer = [&](long long& to) {
            errno = 0;
            to = std::strtoll(value.c_str(), &end, 10);
            return !value.empty() && *end == '\0' && errno == 0;
        };
        bool ok = true;
        if (key == "width")
            ok = integer(width);
        else if (key == "height")
            ok = integer(height);
        else if (key == "spp")
            ok = integer(spp);
        else if (key == "log2_min")
            ok = haveMin = integer(log2Min);
        else if (key == "log2_max")
            ok = haveMax = integer(log2Max);
        else if (key == "seed") {
            errno = 0;
            r.seed = std::strtoull(value.c_str(), &end, 10);
            ok = haveSeed = !value.empty() && *end == '\0' && errno == 0;
        } else if (key == "scene_hash") {
            errno = 0;
            r.sceneHash = std::strtoull(value.c_str(), &end, 16);
            ok = haveHash = value.size() == 16 && *end == '\0' && errno == 0;
        } else if (key == "produced_by") {
            r.producedBy = value;
            haveBy = true;
        } else
            return fail(error, path, "unknown header field \"" + key + "\"");
        if (!ok) return fail(error, path, "header field \"" + line + "\" is not a valid number");
    }
    if (width < 1 || height < 1 || width > kMaxPfmDimension || height > kMaxPfmDimension)
        return fail(error, path,
                    "width and height must be whole numbers in [1, " +
                        std::to_string(kMaxPfmDimension) + "]");
    if (spp < 1 || spp > (1LL << 30)) return fail(error, path, "spp must be at least 1");
    if (!haveSeed || !haveHash || !haveMin || !haveMax || !haveBy)
        return fail(error, path,
                    "the header lacks one of seed, scene_hash, log2_min, log2_max, produced_by");
    if (!(log2Max > log2Min) || log2Min < -1100 || log2Max > 1100)
        return fail(error, path, "log2_min must be below log2_max, both within ±1100");
    const std::string packed((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
    const std::size_t n = std::size_t(width) * std::size_t(height) * 3;
    int got = 0;
    char* planes = packed.size() > std::size_t(std::numeric_limits<int>::max())
                       ? nullptr
                       : stbi_zlib_decode_malloc(packed.data(), int(packed.size()), &got);
    if (!planes) return fail(error, path, "the pixel data does not inflate (truncated or corrupt)");
    if (std::size_t(got) != 2 * n) {
        std::free(planes);
        return fail(error, path,
                    "the pixel data holds " + std::to_string(got / 2) + " values; a " +
                        std::to_string(width) + "x" + std::to_string(height) + " RGB image has " +
                        std::to_string(n));
    }
    r.image = Image(int(width), int(height));
    r.spp = int(spp);
    std::vector<float>& v = r.image.data();
    const double step = double(log2Max - log2Min) / kCodeSteps;
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned code = unsigned(static_cast<unsigned char>(planes[i])) << 8 |
                              unsigned(static_cast<unsigned char>(planes[n + i]));
        // A value beyond float's range (a far log2 range) saturates rather than become Inf.
        v[i] = code == 0 ? 0.0f
                         : float(std::fmin(std::exp2(double(log2Min) + double(code - 1) * step),
                                           double(std::numeric_limits<float>::max())));
    }
    std::free(planes);
    out = std::move(r);
    return true;
}

std::optional<CourseReference> findCourseReference(const std::string& root, const std::string& lab,
                                                   const std::string& scene, int width, int height,
                                                   std::uint64_t seed, std::string* why) {
    const std::string path = courseReferencePath(root, lab, scene, width, height, seed);
    auto no = [&](const std::string& reason) -> std::optional<CourseReference> {
        if (why) *why = reason;
        return std::nullopt;
    };
    if (!std::filesystem::exists(path))
        return no("none for " + scene + " at " + std::to_string(width) + "x" +
                  std::to_string(height) + " with seed " + std::to_string(seed) + " (no " + path +
                  ")");
    CourseReference r;
    std::string error;
    if (!readCourseReference(path, r, &error)) return no(error);
    const std::string scenePath = root + "/scenes/" + scene + ".json";
    std::ifstream in(scenePath, std::ios::binary);
    if (!in) return no(scenePath + ": cannot read the scene to check the reference against");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (sceneTextHash(text) != r.sceneHash)
        return no(path + " was made from another version of " + scenePath +
                  " (its scene_hash differs)");
    if (r.image.width() != width || r.image.height() != height || r.seed != seed)
        return no(path + ": its header says another size or seed than its name");
    return r;
}

} // namespace mc
