#include "mc/image.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <locale>
#include <sstream>
#include <stb/stb_image_write.h>
#include <stdexcept>
#include <unistd.h> // fsync: the data must be on disk before the rename makes it visible

namespace mc {

Image::Image(int width, int height, const Vec3& fill) {
    if (width < 0 || height < 0)
        throw std::invalid_argument("mc::Image: negative size " + std::to_string(width) + " x " +
                                    std::to_string(height));
    width_ = width;
    height_ = height;
    pixels_.resize(std::size_t(width) * std::size_t(height) * 3);
    for (std::size_t i = 0; i < pixels_.size(); i += 3) {
        pixels_[i] = float(fill.x);
        pixels_[i + 1] = float(fill.y);
        pixels_[i + 2] = float(fill.z);
    }
}

std::optional<PixelCoord> findNonFinite(const Image& image) {
    const std::vector<float>& d = image.data();
    for (std::size_t i = 0; i < d.size(); ++i) {
        if (!std::isfinite(d[i])) {
            std::size_t pixel = i / 3;
            std::size_t w = std::size_t(image.width());
            return PixelCoord{int(pixel % w), int(pixel / w)};
        }
    }
    return std::nullopt;
}

std::uint8_t toSrgb8(double linear) {
    if (!(linear > 0.0)) return 0; // also catches NaN
    if (linear >= 1.0) return 255;
    double encoded =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    return std::uint8_t(std::clamp(std::lround(encoded * 255.0), 0L, 255L));
}

namespace {

void setError(std::string* error, const std::string& message) {
    if (error) *error = message;
}

// Numbers in messages are formatted in the classic locale, so they read the same everywhere.
std::string formatNumber(double v) {
    std::ostringstream out;
    out.imbue(std::locale::classic());
    out.precision(9);
    out << v;
    return out.str();
}

std::string quoted(const std::string& path) {
    return "\"" + path + "\"";
}

// Writes `bytes` to path + ".tmp", flushes it to disk, then renames it over `path`: readers see
// either the old file or the complete new one. On failure the temporary file is removed.
bool writeFileAtomically(const std::string& path, const std::string& bytes, std::string* error) {
    const std::string tmp = path + ".tmp";
    const std::string prefix = "cannot write " + quoted(path) + ": ";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) {
        setError(error, prefix + "cannot create " + quoted(tmp) + ": " + std::strerror(errno));
        return false;
    }
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = ok && std::fflush(f) == 0 && fsync(fileno(f)) == 0;
    int savedErrno = errno;
    if (std::fclose(f) != 0 && ok) {
        ok = false;
        savedErrno = errno;
    }
    if (!ok) {
        std::remove(tmp.c_str());
        setError(error,
                 prefix + "writing " + quoted(tmp) + " failed: " + std::strerror(savedErrno));
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        savedErrno = errno;
        std::remove(tmp.c_str());
        setError(error,
                 prefix + "cannot rename " + quoted(tmp) + " to it: " + std::strerror(savedErrno));
        return false;
    }
    return true;
}

void appendToString(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}

} // namespace

bool writePng(const std::string& path, const Image& image, double exposure, std::string* error) {
    const std::string prefix = "cannot write " + quoted(path) + ": ";
    if (image.empty()) {
        setError(error, prefix + "the image is empty (" + std::to_string(image.width()) + " x " +
                            std::to_string(image.height()) + " pixels)");
        return false;
    }
    const double scale = std::exp2(exposure);
    if (!std::isfinite(exposure) || !std::isfinite(scale)) {
        setError(error, prefix + "exposure " + formatNumber(exposure) +
                            " is out of range (2^exposure must be a finite number)");
        return false;
    }
    if (std::optional<PixelCoord> bad = findNonFinite(image)) {
        Vec3 v = image.at(bad->x, bad->y);
        const char* names = "RGB";
        int channel = std::isfinite(v.x) ? (std::isfinite(v.y) ? 2 : 1) : 0;
        setError(error, prefix + "pixel (" + std::to_string(bad->x) + ", " +
                            std::to_string(bad->y) + ") has channel " + names[channel] + " = " +
                            formatNumber(v[channel]) + " (RGB " + formatNumber(v.x) + ", " +
                            formatNumber(v.y) + ", " + formatNumber(v.z) +
                            "); a NaN or Inf radiance usually comes from dividing by a zero pdf, "
                            "0/0 when normalising a zero vector, or sqrt/log of a negative "
                            "number. Write the image with writePfm to inspect it.");
        return false;
    }
    if (image.width() > INT_MAX / 3) {
        setError(error, prefix + "the image is too wide for a PNG row (" +
                            std::to_string(image.width()) + " pixels)");
        return false;
    }

    const std::vector<float>& d = image.data();
    std::vector<unsigned char> rgb8(d.size());
    for (std::size_t i = 0; i < d.size(); ++i)
        rgb8[i] = toSrgb8(double(d[i]) * scale);

    std::string png;
    if (!stbi_write_png_to_func(appendToString, &png, image.width(), image.height(), 3, rgb8.data(),
                                image.width() * 3)) {
        setError(error, prefix + "stb_image_write could not encode the PNG (out of memory?)");
        return false;
    }
    return writeFileAtomically(path, png, error);
}

bool writePfm(const std::string& path, const Image& image, std::string* error) {
    if (image.empty()) {
        setError(error, "cannot write " + quoted(path) + ": the image is empty (" +
                            std::to_string(image.width()) + " x " + std::to_string(image.height()) +
                            " pixels)");
        return false;
    }
    const int w = image.width(), h = image.height();
    std::string bytes = "PF\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1.0\n";
    const std::size_t header = bytes.size();
    const std::size_t rowFloats = std::size_t(w) * 3;
    bytes.resize(header + std::size_t(h) * rowFloats * 4);
    const std::vector<float>& d = image.data();
    char* out = &bytes[header];
    for (int y = h - 1; y >= 0; --y) { // the file starts with the bottom row
        const float* row = &d[std::size_t(y) * rowFloats];
        for (std::size_t i = 0; i < rowFloats; ++i) {
            // memcpy, never a float value in a register: that could quiet a signalling NaN.
            std::uint32_t u;
            std::memcpy(&u, &row[i], sizeof u);
            // Little-endian byte by byte, whatever the host's byte order.
            *out++ = char(u & 0xffu);
            *out++ = char((u >> 8) & 0xffu);
            *out++ = char((u >> 16) & 0xffu);
            *out++ = char((u >> 24) & 0xffu);
        }
    }
    return writeFileAtomically(path, bytes, error);
}

namespace {

bool isSpace(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// A header token as shown in a message: at most 20 characters, non-printable bytes escaped.
std::string printable(const std::string& token) {
    std::string s;
    for (std::size_t i = 0; i < token.size() && i < 20; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f) {
            s += char(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", unsigned(c));
            s += buf;
        }
    }
    if (token.size() > 20) s += "...";
    return "\"" + s + "\"";
}

// Reads whitespace-separated header fields from a whole file held in memory.
struct HeaderReader {
    const std::vector<unsigned char>& bytes;
    std::size_t pos = 0;

    // The next token, or an empty string at the end of the file.
    std::string next() {
        while (pos < bytes.size() && isSpace(bytes[pos]))
            ++pos;
        std::size_t start = pos;
        while (pos < bytes.size() && !isSpace(bytes[pos]))
            ++pos;
        return std::string(bytes.begin() + std::ptrdiff_t(start),
                           bytes.begin() + std::ptrdiff_t(pos));
    }
};

// Parses a width or height; returns an empty string on success, else what is wrong.
std::string parseDimension(const std::string& token, const char* name, int& value) {
    if (token.empty()) return std::string("the header ends before the ") + name;
    bool negative = token[0] == '-';
    if (token.size() == std::size_t(negative) ||
        !std::all_of(token.begin() + negative, token.end(),
                     [](char c) { return c >= '0' && c <= '9'; }))
        return std::string(name) + " " + printable(token) + " is not a whole number";
    if (negative) return std::string("negative ") + name + " " + printable(token);
    long long v = 0;
    for (char c : token) {
        v = v * 10 + (c - '0');
        if (v > kMaxPfmDimension)
            return std::string(name) + " " + printable(token) + " is larger than the " +
                   std::to_string(kMaxPfmDimension) + " allowed; the header is probably corrupt";
    }
    if (v == 0) return std::string(name) + " is 0; a PFM image needs at least one pixel";
    value = int(v);
    return {};
}

} // namespace

bool readPfm(const std::string& path, Image& image, std::string* error) {
    const std::string prefix = "cannot read PFM " + quoted(path) + ": ";
    auto fail = [&](const std::string& what) {
        setError(error, prefix + what);
        return false;
    };

    std::vector<unsigned char> bytes;
    {
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) return fail(std::strerror(errno));
        unsigned char chunk[1 << 16];
        std::size_t n;
        while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0)
            bytes.insert(bytes.end(), chunk, chunk + n);
        bool readError = std::ferror(f) != 0;
        int savedErrno = errno;
        std::fclose(f);
        if (readError) return fail(std::string("read error: ") + std::strerror(savedErrno));
    }

    if (bytes.empty()) return fail("the file is empty");
    if (bytes.size() < 3 || bytes[0] != 'P' || (bytes[1] != 'F' && bytes[1] != 'f') ||
        !isSpace(bytes[2])) {
        std::string start(bytes.begin(),
                          bytes.begin() + std::ptrdiff_t(std::min<std::size_t>(bytes.size(), 8)));
        return fail("not a PFM file: it starts with " + printable(start) +
                    ", not \"PF\" (RGB) or \"Pf\" (grey) followed by whitespace");
    }
    const int channels = bytes[1] == 'F' ? 3 : 1;

    HeaderReader header{bytes, 2};
    int width = 0, height = 0;
    std::string problem = parseDimension(header.next(), "width", width);
    if (problem.empty()) problem = parseDimension(header.next(), "height", height);
    if (!problem.empty()) return fail(problem);

    const std::string scaleToken = header.next();
    if (scaleToken.empty()) return fail("the header ends before the scale");
    double scale = 0.0;
    {
        std::istringstream in(scaleToken);
        in.imbue(std::locale::classic()); // "-1.0" must parse in any global locale
        in >> scale;
        if (in.fail() || in.peek() != std::char_traits<char>::eof() || !std::isfinite(scale))
            return fail("scale " + printable(scaleToken) +
                        " is not a number; it should be -1.0 (little-endian) or 1.0 (big-endian)");
    }
    if (scale == 0.0)
        return fail("scale is 0; its sign gives the byte order (-1.0: little-endian, 1.0: "
                    "big-endian), so it must not be zero");
    const bool bigEndian = scale > 0.0;

    // Exactly one whitespace character ends the header; the token reader stopped on it.
    std::size_t pos = header.pos;
    const bool crEnding = pos < bytes.size() && bytes[pos] == '\r';
    if (pos < bytes.size()) ++pos;

    const std::uint64_t expected =
        std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(channels) * 4;
    std::uint64_t found = bytes.size() - pos;
    if (crEnding && found == expected + 1 && bytes[pos] == '\n') { // a "\r\n" header ending
        ++pos;
        --found;
    }
    if (found != expected) {
        std::string what = "expected " + std::to_string(expected) + " bytes of pixel data (" +
                           std::to_string(width) + " x " + std::to_string(height) + " x " +
                           std::to_string(channels) + " floats), found " + std::to_string(found);
        return fail(found < expected ? "truncated: " + what
                                     : what + "; the header's size does not match the data");
    }

    Image result(width, height);
    std::vector<float>& d = result.data();
    const unsigned char* in = bytes.data() + pos;
    for (int row = 0; row < height; ++row) {
        float* dst = &d[std::size_t(height - 1 - row) * std::size_t(width) * 3];
        for (int x = 0; x < width; ++x) {
            for (int c = 0; c < channels; ++c, in += 4) {
                std::uint32_t u =
                    bigEndian ? (std::uint32_t(in[0]) << 24) | (std::uint32_t(in[1]) << 16) |
                                    (std::uint32_t(in[2]) << 8) | std::uint32_t(in[3])
                              : (std::uint32_t(in[3]) << 24) | (std::uint32_t(in[2]) << 16) |
                                    (std::uint32_t(in[1]) << 8) | std::uint32_t(in[0]);
                float* px = &dst[std::size_t(x) * 3];
                if (channels == 3) {
                    std::memcpy(&px[c], &u, sizeof u);
                } else { // grey: the value in all three channels
                    for (int k = 0; k < 3; ++k)
                        std::memcpy(&px[k], &u, sizeof u);
                }
            }
        }
    }
    image = std::move(result);
    return true;
}

double relativeMse(const Image& image, const Image& reference) {
    const std::vector<float>& x = image.data();
    const std::vector<float>& r = reference.data();
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size() && i < r.size(); ++i)
        sum += sqr(double(x[i]) - r[i]) / (sqr(double(r[i])) + 0.01);
    return x.empty() ? 0.0 : sum / double(x.size());
}

} // namespace mc
