#include "mc/scene_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace mc {
namespace {

using Json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Small text helpers for messages.

std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string fmt(const Vec3& v) {
    return "[" + fmt(v.x) + ", " + fmt(v.y) + ", " + fmt(v.z) + "]";
}

std::string inQuotes(const std::string& s) {
    return "'" + s + "'";
}

std::string joinQuoted(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items)
        out += (out.empty() ? "" : ", ") + inQuotes(item);
    return out;
}

/// What a JSON value is, for "got X; expected Y".
std::string describe(const Json& j) {
    switch (j.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return j.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
        std::string s = j.get_ref<const std::string&>();
        if (s.size() > 40) s = s.substr(0, 37) + "...";
        return "the string \"" + s + "\"";
    }
    case Json::value_t::array:
        if (j.empty()) return "an empty array";
        return "an array of " + std::to_string(j.size()) +
               (j.size() == 1 ? " element" : " elements");
    case Json::value_t::object:
        return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
        return "the number " + j.dump();
    default:
        return "a binary value";
    }
}

/// A key as a JSON Pointer token (RFC 6901): '~' and '/' are escaped.
std::string pointerToken(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

/// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions, so "raduis"
/// is one edit from "radius".
std::size_t editDistance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        for (std::size_t j = 1; j <= m; ++j) {
            std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[n][m];
}

/// The candidate nearest to `word` within two edits (and fewer edits than the candidate has
/// letters, so "x" does not suggest "up"); empty when none is that close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestDistance = 3;
    for (const std::string& c : candidates) {
        std::size_t d = editDistance(word, c);
        if (d < bestDistance && d < c.size()) {
            best = c;
            bestDistance = d;
        }
    }
    return best;
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best = closest(word, candidates);
    return best.empty() ? "" : "did you mean " + inQuotes(best) + "? ";
}

// ---------------------------------------------------------------------------------------------
// Walking the JSON tree with its path.

/// A JSON value and where it sits in the file, so any check on it can fail with a message
/// naming the file and the JSON pointer of the value.
class Node {
public:
    Node(const Json& value, std::string path, const std::string& file)
        : value_(&value), path_(std::move(path)), file_(&file) {}

    const Json& json() const { return *value_; }
    const std::string& path() const { return path_; }
    const std::string& file() const { return *file_; }

    [[noreturn]] void fail(const std::string& message) const {
        throw SceneError(*file_ + ": " + (path_.empty() ? "top level" : path_) + ": " + message);
    }
    [[noreturn]] void wrongType(const std::string& expected) const {
        fail("got " + describe(*value_) + "; expected " + expected);
    }

    Node child(const std::string& key) const {
        return Node(value_->at(key), path_ + "/" + pointerToken(key), *file_);
    }
    Node child(std::size_t index) const {
        return Node(value_->at(index), path_ + "/" + std::to_string(index), *file_);
    }

    /// A finite number of magnitude at most kMaxSceneNumber.
    double number() const {
        if (!value_->is_number()) wrongType("a number");
        double x = value_->get<double>();
        if (!std::isfinite(x)) fail("got " + fmt(x) + "; expected a finite number");
        if (std::fabs(x) > kMaxSceneNumber)
            fail("got " + fmt(x) + ", which is out of range; expected a magnitude of at most " +
                 fmt(kMaxSceneNumber));
        return x;
    }

    /// A whole number in [lo, hi]; 16.0 is accepted as 16.
    std::int64_t integer(std::int64_t lo, std::int64_t hi) const {
        const std::string expected =
            "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        if (value_->is_number_unsigned()) {
            auto u = value_->get<std::uint64_t>();
            if (u > std::uint64_t(hi) || std::int64_t(u) < lo)
                fail("got " + value_->dump() + "; expected " + expected);
            return std::int64_t(u);
        }
        if (value_->is_number_integer()) {
            auto i = value_->get<std::int64_t>();
            if (i < lo || i > hi) fail("got " + value_->dump() + "; expected " + expected);
            return i;
        }
        if (value_->is_number_float()) {
            double x = value_->get<double>();
            if (x != std::floor(x))
                fail("got " + fmt(x) + ", not a whole number; expected " + expected);
            if (x < double(lo) || x > double(hi)) fail("got " + fmt(x) + "; expected " + expected);
            return std::int64_t(x);
        }
        wrongType(expected);
    }

    /// A non-negative whole number up to 2^64 - 1 (floats only up to 2^53, where they are exact).
    std::uint64_t unsignedInteger() const {
        const char* expected = "a whole number ≥ 0";
        if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
        if (value_->is_number_integer()) fail("got " + value_->dump() + "; expected " + expected);
        if (value_->is_number_float()) {
            double x = value_->get<double>();
            if (!(x >= 0.0 && x <= 9007199254740992.0 && x == std::floor(x)))
                fail("got " + fmt(x) + "; expected " + expected + " (as an integer literal)");
            return std::uint64_t(x);
        }
        wrongType(expected);
    }

    std::string string() const {
        if (!value_->is_string()) wrongType("a string in double quotes");
        return value_->get<std::string>();
    }

    /// Exactly three numbers; `form` names them for messages, e.g. "[x, y, z]".
    Vec3 vec3(const std::string& form) const {
        const std::string expected = "an array of 3 numbers " + form;
        if (!value_->is_array()) wrongType(expected);
        if (value_->size() != 3) wrongType(expected);
        return {child(std::size_t(0)).number(), child(1).number(), child(2).number()};
    }

    std::vector<Node> elements(const std::string& expected) const {
        if (!value_->is_array()) wrongType(expected);
        std::vector<Node> out;
        for (std::size_t i = 0; i < value_->size(); ++i)
            out.push_back(child(i));
        return out;
    }

private:
    const Json* value_;
    std::string path_;
    const std::string* file_;
};

/// Reads the keys of one JSON object. Every key asked for, present or not, becomes a known key;
/// finish() then rejects any key of the object that was never asked for, suggesting the nearest
/// known one. So every block gets unknown-key checking without listing its keys twice.
class ObjectReader {
public:
    /// `what` names the object in messages: "a sphere", "the camera".
    ObjectReader(const Node& node, std::string what) : node_(node), what_(std::move(what)) {
        if (!node.json().is_object()) node.wrongType("an object {...} for " + what_);
    }

    const Node& node() const { return node_; }
    void rename(std::string what) { what_ = std::move(what); }

    bool has(const std::string& key) const { return node_.json().contains(key); }

    /// Make keys known before reading them, so a missing key is not "corrected" to a sibling
    /// key read later (edge1 missing, edge2 present).
    void declare(std::initializer_list<const char*> keys) {
        for (const char* key : keys)
            if (!isKnown(key)) known_.push_back(key);
    }

    std::optional<Node> find(const std::string& key) {
        if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
        if (!has(key)) return std::nullopt;
        return node_.child(key);
    }

    /// A required key; `expectation` says what its value should be, for the missing-key message.
    Node get(const std::string& key, const std::string& expectation) {
        if (std::optional<Node> n = find(key)) return *n;
        // A typo of the missing key is the likely cause: report it as the unknown key it is.
        for (const auto& item : node_.json().items()) {
            if (isKnown(item.key())) continue;
            std::size_t d = editDistance(item.key(), key);
            if (d <= 2 && d < key.size())
                node_.child(item.key())
                    .fail("unknown key " + inQuotes(item.key()) + "; did you mean " +
                          inQuotes(key) + "?");
        }
        node_.fail("missing key " + inQuotes(key) + "; " + what_ + " needs " + inQuotes(key) +
                   ": " + expectation);
    }

    double number(const std::string& key, const std::string& expectation) {
        return get(key, expectation).number();
    }
    double number(const std::string& key, double fallback) {
        std::optional<Node> n = find(key);
        return n ? n->number() : fallback;
    }
    Vec3 vec3(const std::string& key, const std::string& form) {
        return get(key, "an array of 3 numbers " + form).vec3(form);
    }

    /// Rejects every key that was never asked for.
    void finish() const {
        for (const auto& item : node_.json().items()) {
            if (isKnown(item.key())) continue;
            node_.child(item.key())
                .fail("unknown key " + inQuotes(item.key()) + "; " +
                      didYouMean(item.key(), known_) + "(" + what_ + " takes " +
                      joinQuoted(known_) + ")");
        }
    }

private:
    bool isKnown(const std::string& key) const {
        return std::find(known_.begin(), known_.end(), key) != known_.end();
    }

    Node node_;
    std::string what_;
    std::vector<std::string> known_;
};

// ---------------------------------------------------------------------------------------------
// Syntax errors: position, excerpt and hints.

struct TextPlace {
    std::size_t line = 1, column = 1; // 1-based; column in UTF-8 code points
    std::string excerpt;              // the line (or a window of it) and a caret under the place
};

bool isContinuationByte(char c) {
    return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

TextPlace locate(const std::string& text, std::size_t offset) {
    offset = std::min(offset, text.size());
    // At the very end (an unclosed bracket), point just after the last visible character.
    if (offset == text.size())
        while (offset > 0 && std::isspace(static_cast<unsigned char>(text[offset - 1])))
            --offset;
    TextPlace place;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < offset; ++i) {
        if (text[i] == '\n') {
            ++place.line;
            lineStart = i + 1;
        }
    }
    for (std::size_t i = lineStart; i < offset; ++i)
        if (!isContinuationByte(text[i])) ++place.column;

    std::size_t lineEnd = text.find('\n', lineStart);
    if (lineEnd == std::string::npos) lineEnd = text.size();
    if (lineEnd > lineStart && text[lineEnd - 1] == '\r') --lineEnd;

    // Show at most ~50 bytes either side of the place, so a one-line file stays readable.
    constexpr std::size_t kWindow = 50;
    std::size_t from = offset > lineStart + kWindow ? offset - kWindow : lineStart;
    while (from > lineStart && isContinuationByte(text[from]))
        --from;
    std::size_t to = std::min(lineEnd, std::max(offset, from) + kWindow);
    while (to < lineEnd && isContinuationByte(text[to]))
        ++to;

    std::string shown = from > lineStart ? "..." : "";
    std::size_t caret = shown.size();
    for (std::size_t i = from; i < to; ++i) {
        char c = text[i];
        shown += (c == '\t' || c == '\r') ? ' ' : c;
        if (i < offset && !isContinuationByte(c)) ++caret;
    }
    if (to < lineEnd) shown += "...";
    place.excerpt = "    " + shown + "\n    " + std::string(caret, ' ') + "^";
    return place;
}

bool contains(const std::string& s, const char* part) {
    return s.find(part) != std::string::npos;
}

/// nlohmann's description without its "[json.exception...] parse error at line L, column C: "
/// prefix and its "last read: '...'" parts (the excerpt shows the text better).
std::string coreMessage(const std::string& what) {
    std::string msg = what;
    std::size_t col = msg.find("column ");
    if (col != std::string::npos) {
        std::size_t colon = msg.find(": ", col);
        if (colon != std::string::npos) msg = msg.substr(colon + 2);
    }
    std::size_t lastRead = msg.find("; last read: '");
    if (lastRead != std::string::npos) {
        std::size_t next = msg.find("'; ", lastRead + 14);
        msg = msg.substr(0, lastRead) + (next == std::string::npos ? "" : msg.substr(next + 1));
    }
    return msg;
}

/// A fix for the common hand-editing mistakes, judged from the text around the error.
std::string syntaxHint(const std::string& msg, const std::string& text, std::size_t offset) {
    char here = offset < text.size() ? text[offset] : '\0';
    std::size_t before = offset;
    while (before > 0 && std::isspace(static_cast<unsigned char>(text[before - 1])))
        --before;
    char previous = before > 0 ? text[before - 1] : '\0';
    // nlohmann stops inside a bad literal; find where the word started.
    std::size_t wordStart = offset;
    while (wordStart > 0 && std::isalpha(static_cast<unsigned char>(text[wordStart - 1])))
        --wordStart;
    char wordFirst = wordStart < text.size() ? text[wordStart] : '\0';

    if (here == '/' || (wordStart < offset && text[wordStart] == '/'))
        return "JSON has no comments: put notes in a \"description\" string";
    if (here == '\'') return "JSON strings and keys take double quotes: \"like this\"";
    if ((here == '}' || here == ']') && previous == ',')
        return std::string("remove the comma before '") + here + "': JSON allows no trailing comma";
    if (contains(msg, "invalid literal") && std::strchr("NnIi", wordFirst) && wordFirst != '\0')
        return "JSON has no NaN or Infinity: write a finite number";
    if (contains(msg, "invalid literal"))
        return "text must be a \"quoted string\", a number, true, false or null";
    if (contains(msg, "control character U+000A"))
        return "a string must end with '\"' on the line where it starts";
    if (contains(msg, "unexpected end of input"))
        return "the text ends before every '{' and '[' is closed";
    if (contains(msg, "expected end of input"))
        return "there is text after the closing '}' of the scene: is a bracket unbalanced?";
    if (contains(msg, "expected '}'") || contains(msg, "expected ']'"))
        return "is a ',' missing before this?";
    if (contains(msg, "expected ':'")) return "a key needs a ':' before its value";
    return "";
}

/// nlohmann reports an unexpected string or number at its last character; point at its first.
std::size_t tokenStart(const std::string& msg, const std::string& text, std::size_t offset) {
    if (offset >= text.size()) return offset;
    if (contains(msg, "unexpected string literal") && text[offset] == '"') {
        for (std::size_t i = offset; i-- > 0;) {
            std::size_t backslashes = 0;
            while (backslashes < i && text[i - 1 - backslashes] == '\\')
                ++backslashes;
            if (text[i] == '"' && backslashes % 2 == 0) return i;
        }
    }
    if (contains(msg, "unexpected number literal")) {
        while (offset > 0 && text[offset - 1] != '\0' &&
               std::strchr("0123456789.eE+-", text[offset - 1]))
            --offset;
    }
    return offset;
}

[[noreturn]] void throwSyntaxError(const std::string& file, const std::string& text,
                                   std::size_t offset, const std::string& message) {
    TextPlace place = locate(text, offset);
    throw SceneError(file + ":" + std::to_string(place.line) + ":" + std::to_string(place.column) +
                     ": " + message + "\n" + place.excerpt);
}

/// Where number token `token` (from nlohmann's overflow message) starts in the text: the first
/// occurrence that is a whole token.
std::size_t findNumberToken(const std::string& text, const std::string& token) {
    auto isNumberChar = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
    };
    for (std::size_t at = text.find(token); at != std::string::npos;
         at = text.find(token, at + 1)) {
        bool startsToken = at == 0 || !isNumberChar(text[at - 1]);
        bool endsToken = at + token.size() >= text.size() || !isNumberChar(text[at + token.size()]);
        if (startsToken && endsToken) return at;
    }
    return text.size();
}

/// Rejects a key repeated in one object, which JSON parsers silently resolve to the last one.
/// Runs as nlohmann's parser callback, tracking the path of the value being parsed.
class DuplicateKeyCheck {
public:
    explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}

    bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start:
            enterValue();
            frames_.push_back(Frame{true, {}, {}, 0});
            break;
        case Json::parse_event_t::array_start:
            enterValue();
            frames_.push_back(Frame{false, {}, {}, 0});
            break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end:
            frames_.pop_back();
            break;
        case Json::parse_event_t::key: {
            Frame& frame = frames_.back();
            frame.key = parsed.get<std::string>();
            if (!frame.keys.insert(frame.key).second)
                throw SceneError(file_ + ": " + path() + ": duplicate key " + inQuotes(frame.key) +
                                 "; each key may appear once in an object (JSON would silently "
                                 "keep only the last): remove or rename one");
            break;
        }
        case Json::parse_event_t::value:
            enterValue();
            break;
        }
        return true;
    }

private:
    struct Frame {
        bool isObject;
        std::set<std::string> keys;
        std::string key;       // the current key of an object
        std::size_t count = 0; // values seen so far in an array
    };
    void enterValue() {
        if (!frames_.empty() && !frames_.back().isObject) ++frames_.back().count;
    }
    std::string path() const {
        std::string p;
        for (const Frame& f : frames_)
            p += "/" + (f.isObject ? pointerToken(f.key) : std::to_string(f.count - 1));
        return p;
    }

    const std::string& file_;
    std::vector<Frame> frames_;
};

Json parseJson(const std::string& text, const std::string& file) {
    DuplicateKeyCheck duplicates(file);
    Json::parser_callback_t callback = [&duplicates](int depth, Json::parse_event_t event,
                                                     Json& parsed) {
        return duplicates(depth, event, parsed);
    };
    try {
        return Json::parse(text, callback);
    } catch (const Json::parse_error& e) {
        // e.byte is the 1-based index of the last character read: the one that broke the syntax.
        std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        std::string msg = coreMessage(e.what());
        offset = tokenStart(msg, text, offset);
        std::string hint = syntaxHint(msg, text, offset);
        throwSyntaxError(file, text, offset, msg + (hint.empty() ? "" : "; " + hint));
    } catch (const Json::out_of_range& e) {
        // 406: a number too large for a double ("1e999"); nlohmann gives the token, not its place.
        std::string what = e.what();
        std::size_t open = what.find('\''), close = what.rfind('\'');
        std::string token = open < close ? what.substr(open + 1, close - open - 1) : "";
        throwSyntaxError(file, text, findNumberToken(text, token),
                         "number " + token +
                             " overflows a double (it would be infinite); "
                             "expected a finite number of magnitude at most " +
                             fmt(kMaxSceneNumber));
    }
}

// ---------------------------------------------------------------------------------------------
// The blocks of a scene.

/// `upNode` is the "up" value, or the camera block when "up" was left out (default [0, 1, 0]).
void checkUpVector(const Node& upNode, bool given, const Vec3& eye, const Vec3& lookAt,
                   const Vec3& up) {
    double upLength = glm::length(up);
    if (!(upLength > 0.0))
        upNode.fail("the up vector is zero; expected a direction, e.g. [0, 1, 0]");
    Vec3 forward = glm::normalize(lookAt - eye);
    if (glm::length(glm::cross(forward, up / upLength)) < kMinCameraUpSine)
        upNode.fail(std::string(given ? "" : "\"up\" is left out, and ") + "the up vector " +
                    fmt(up) + " is parallel to the view direction " + fmt(forward) +
                    "; expected an \"up\" across it, e.g. [0, 0, -1] when looking straight down");
}

Camera readCamera(const Node& node) {
    ObjectReader r(node, "the camera");
    const Camera defaults;
    Vec3 eye = r.vec3("eye", "[x, y, z]");
    Node lookAtNode = r.get("look_at", "an array of 3 numbers [x, y, z]");
    Vec3 lookAt = lookAtNode.vec3("[x, y, z]");
    std::optional<Node> upNode = r.find("up");
    Vec3 up = upNode ? upNode->vec3("[x, y, z]") : defaults.up();
    std::optional<Node> fovNode = r.find("fov");
    double fov = fovNode ? fovNode->number() : defaults.fovY();
    std::optional<Node> widthNode = r.find("width"), heightNode = r.find("height");
    int width = widthNode ? int(widthNode->integer(1, kMaxImageSide)) : defaults.width();
    int height = heightNode ? int(heightNode->integer(1, kMaxImageSide)) : defaults.height();
    r.finish();

    double distance = glm::length(lookAt - eye);
    if (!(distance > 0.0) || !std::isfinite(distance) || !isFinite(glm::normalize(lookAt - eye)))
        lookAtNode.fail("look_at " + fmt(lookAt) +
                        " is the eye point; expected a point the camera "
                        "looks toward, away from the eye");
    checkUpVector(upNode ? *upNode : node, upNode.has_value(), eye, lookAt, up);
    if (fovNode && !(fov > 0.0 && fov < 180.0))
        fovNode->fail("got " + fmt(fov) +
                      "; expected a vertical field of view in degrees, "
                      "strictly between 0 and 180 (typically 30 to 60)");
    return Camera(eye, lookAt, up, fov, width, height);
}

RenderSettings readRender(const Node& node) {
    ObjectReader r(node, "the render block");
    RenderSettings s;
    if (auto n = r.find("spp")) s.samplesPerPixel = int(n->integer(1, kMaxSamplesPerPixel));
    if (auto n = r.find("seed")) s.seed = n->unsignedInteger();
    if (auto n = r.find("threads")) s.threads = int(n->integer(0, kMaxThreads));
    if (auto n = r.find("exposure")) {
        s.exposure = n->number();
        if (std::fabs(s.exposure) > kMaxExposure)
            n->fail("got " + fmt(s.exposure) + "; expected an exposure in stops within ±" +
                    fmt(kMaxExposure) + " (the image is scaled by 2^exposure)");
    }
    if (auto n = r.find("max_depth")) s.maxDepth = int(n->integer(1, kMaxPathDepth));
    r.finish();
    return s;
}

/// A colour with every channel in [lo, hi].
Vec3 readColour(const Node& node, double lo, double hi, const std::string& meaning) {
    Vec3 c = node.vec3("[r, g, b]");
    for (int i = 0; i < 3; ++i) {
        if (c[i] < lo || c[i] > hi) {
            std::string range =
                hi == kMaxSceneNumber ? "≥ " + fmt(lo) : "in [" + fmt(lo) + ", " + fmt(hi) + "]";
            node.child(std::size_t(i))
                .fail("got " + fmt(c[i]) + "; expected " + meaning + " " + range);
        }
    }
    return c;
}

Material readMaterial(const Node& node, const std::string& name) {
    ObjectReader r(node, "a material");
    Material m;
    m.name = name;
    std::optional<Node> diffuse = r.find("diffuse"), specular = r.find("specular");
    if (diffuse) m.diffuse = readColour(*diffuse, 0.0, 1.0, "an albedo");
    if (specular) m.specular = readColour(*specular, 0.0, 1.0, "a specular weight");
    if (auto n = r.find("exponent")) {
        m.exponent = n->number();
        if (m.exponent < 0.0) n->fail("got " + fmt(m.exponent) + "; expected a Phong exponent ≥ 0");
    }
    r.finish();
    // A surface reflecting more than it receives breaks the estimators' energy bounds.
    for (int i = 0; i < 3; ++i) {
        if (m.diffuse[i] + m.specular[i] > 1.0 + 1e-9) {
            const char* channel[] = {"red", "green", "blue"};
            node.fail("diffuse + specular is " + fmt(m.diffuse[i] + m.specular[i]) + " in the " +
                      channel[i] +
                      " channel, so the surface would reflect more light than it "
                      "receives; expected at most 1: lower diffuse or specular");
        }
    }
    return m;
}

const std::vector<std::string> kShapeTypes = {"sphere", "triangle", "quad", "disc"};

/// The shape of one "shapes" or "lights" entry, added to the scene. `role` is "" for a shape,
/// " light" for a light. Returns the primitive index.
std::uint32_t addGeometry(ObjectReader& r, Scene& scene, std::int32_t material,
                          const std::string& type, const std::string& role) {
    r.rename("a " + type + role);
    if (type == "sphere") {
        r.declare({"center", "radius"});
        Sphere s;
        s.center = r.vec3("center", "[x, y, z]");
        Node radius = r.get("radius", "a number > 0");
        s.radius = radius.number();
        if (!(s.radius > 0.0)) radius.fail("got " + fmt(s.radius) + "; expected a radius > 0");
        return scene.add(s, material);
    }
    if (type == "triangle") {
        r.declare({"vertices"});
        Node vertices = r.get("vertices", "3 points [[x, y, z], [x, y, z], [x, y, z]]");
        std::vector<Node> v = vertices.elements("3 points [[x, y, z], [x, y, z], [x, y, z]]");
        if (v.size() != 3) vertices.wrongType("3 points [[x, y, z], [x, y, z], [x, y, z]]");
        Triangle t{v[0].vec3("[x, y, z]"), v[1].vec3("[x, y, z]"), v[2].vec3("[x, y, z]")};
        double longest = std::max(
            {glm::length(t.p1 - t.p0), glm::length(t.p2 - t.p1), glm::length(t.p0 - t.p2)});
        double area = t.area();
        if (!(longest > 0.0) || !(2.0 * area >= kMinShapeSine * longest * longest) ||
            !isFinite(t.normal()))
            vertices.fail("the triangle has zero area (its vertices are collinear or coincide); "
                          "expected 3 points that span a plane");
        return scene.add(t, material);
    }
    if (type == "quad") {
        r.declare({"corner", "edge1", "edge2"});
        Quad q;
        q.corner = r.vec3("corner", "[x, y, z]");
        q.edge1 = r.vec3("edge1", "[x, y, z]");
        Node edge2 = r.get("edge2", "an array of 3 numbers [x, y, z]");
        q.edge2 = edge2.vec3("[x, y, z]");
        double lengths = glm::length(q.edge1) * glm::length(q.edge2);
        if (!(lengths > 0.0) || !(q.area() >= kMinShapeSine * lengths) || !isFinite(q.normal()))
            edge2.fail("the quad has zero area (edge1 " + fmt(q.edge1) + " and edge2 " +
                       fmt(q.edge2) +
                       " are parallel or zero); expected two edges that span "
                       "a plane, e.g. [1, 0, 0] and [0, 0, 1]");
        return scene.add(q, material);
    }
    r.declare({"center", "normal", "radius"});
    Disc d;
    d.center = r.vec3("center", "[x, y, z]");
    Node normal = r.get("normal", "an array of 3 numbers [x, y, z]");
    Vec3 n = normal.vec3("[x, y, z]");
    // Scale before normalising, so a tiny but valid direction does not underflow to zero.
    double largest = maxComponent(absVec(n));
    if (!(largest > 0.0))
        normal.fail("the normal is [0, 0, 0]; expected a non-zero direction "
                    "(it is normalised on load), e.g. [0, 1, 0]");
    d.normal = glm::normalize(n / largest);
    Node radius = r.get("radius", "a number > 0");
    d.radius = radius.number();
    if (!(d.radius > 0.0)) radius.fail("got " + fmt(d.radius) + "; expected a radius > 0");
    return scene.add(d, material);
}

/// The "type" of a shape or light, checked against the valid ones.
std::string readType(ObjectReader& r) {
    Node typeNode = r.get("type", "one of " + joinQuoted(kShapeTypes));
    std::string type = typeNode.string();
    if (std::find(kShapeTypes.begin(), kShapeTypes.end(), type) == kShapeTypes.end())
        typeNode.fail("unknown shape type " + inQuotes(type) + "; " +
                      didYouMean(type, kShapeTypes) + "(valid types: " + joinQuoted(kShapeTypes) +
                      ")");
    return type;
}

void readShape(const Node& node, Scene& scene,
               const std::map<std::string, std::int32_t>& materials) {
    ObjectReader r(node, "a shape");
    std::string type = readType(r);
    Node materialNode = r.get("material", "the name of a material defined in \"materials\"");
    std::string name = materialNode.string();
    auto it = materials.find(name);
    if (it == materials.end()) {
        std::vector<std::string> defined;
        for (const auto& m : materials)
            defined.push_back(m.first);
        materialNode.fail(
            "no material named " + inQuotes(name) + "; " + didYouMean(name, defined) +
            (defined.empty() ? std::string("(no materials are defined: add a \"materials\" block, "
                                           "e.g. {\"white\": {\"diffuse\": [0.7, 0.7, 0.7]}})")
                             : "(defined: " + joinQuoted(defined) + ")"));
    }
    if (r.has("radiance"))
        node.child("radiance")
            .fail("a shape does not emit; to make it a light, move it to "
                  "\"lights\" (a light has \"radiance\" and no \"material\")");
    addGeometry(r, scene, it->second, type, "");
    r.finish();
}

void readLight(const Node& node, Scene& scene) {
    ObjectReader r(node, "a light");
    std::string type = readType(r);
    if (r.has("material"))
        node.child("material")
            .fail("a light has no material (it is black where it does not "
                  "emit); remove \"material\", or put a reflecting copy in "
                  "\"shapes\"");
    std::uint32_t primitive = addGeometry(r, scene, kNone, type, " light");
    Node radianceNode = r.get("radiance", "an array of 3 numbers [r, g, b] ≥ 0");
    Vec3 radiance = readColour(radianceNode, 0.0, kMaxSceneNumber, "a radiance");
    if (!(maxComponent(radiance) > 0.0))
        radianceNode.fail("the radiance is [0, 0, 0], so the light emits nothing; expected a "
                          "positive channel, or move the shape to \"shapes\"");
    r.finish();
    scene.makeLight(primitive, radiance);
}

Scene readScene(const Json& root, const std::string& file) {
    Node top(root, "", file);
    if (!root.is_object())
        top.wrongType("one JSON object {...} holding \"camera\", \"materials\", \"shapes\", "
                      "\"lights\" (see docs/scene-format.md)");
    ObjectReader r(top, "a scene");
    std::optional<Node> name = r.find("name"), description = r.find("description"),
                        camera = r.find("camera"), render = r.find("render"),
                        materials = r.find("materials"), shapes = r.find("shapes"),
                        lights = r.find("lights");
    r.finish();

    Scene scene;
    scene.name = name ? name->string() : std::filesystem::path(file).stem().string();
    if (description) description->string();
    if (camera) scene.camera = readCamera(*camera);
    if (render) scene.render = readRender(*render);

    std::map<std::string, std::int32_t> materialIndex;
    if (materials) {
        if (!materials->json().is_object())
            materials->wrongType("an object of named materials, e.g. {\"white\": {\"diffuse\": "
                                 "[0.7, 0.7, 0.7]}}");
        for (const auto& item : materials->json().items()) {
            if (item.key().empty())
                materials->child(item.key())
                    .fail("a material needs a name; "
                          "expected a non-empty key");
            materialIndex[item.key()] = std::int32_t(scene.materials.size());
            scene.materials.push_back(readMaterial(materials->child(item.key()), item.key()));
        }
    }
    if (shapes)
        for (const Node& shape : shapes->elements("an array of shapes [{\"type\": ...}, ...]"))
            readShape(shape, scene, materialIndex);
    if (lights)
        for (const Node& light : lights->elements("an array of lights [{\"type\": ...}, ...]"))
            readLight(light, scene);
    if (scene.lights.empty())
        (lights ? *lights : top)
            .fail("the scene has no lights, so every image would be black; expected a \"lights\" "
                  "array with at least one light, e.g. {\"type\": \"quad\", \"corner\": ..., "
                  "\"edge1\": ..., \"edge2\": ..., \"radiance\": [10, 10, 10]}");
    scene.build();
    return scene;
}

bool isBlank(const std::string& text) {
    std::size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0; // UTF-8 byte-order mark
    return std::all_of(text.begin() + std::ptrdiff_t(start), text.end(),
                       [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

} // namespace

Scene parseScene(const std::string& text, const std::string& nameForMessages) {
    if (isBlank(text))
        throw SceneError(nameForMessages + ": the file is empty; expected one JSON object "
                                           "describing a scene (see docs/scene-format.md)");
    return readScene(parseJson(text, nameForMessages), nameForMessages);
}

Scene loadScene(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(path + ": cannot read: it is a directory; expected a scene file (.json)");
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        int err = errno;
        std::string fix = err == ENOENT ? "check the path (relative paths start at " +
                                              std::filesystem::current_path(ec).string() + ")"
                                        : "check the file's permissions";
        throw SceneError(path + ": cannot open: " + std::strerror(err) + "; " + fix);
    }
    std::string text;
    char buffer[1 << 16];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
        text.append(buffer, n);
    bool failed = std::ferror(f) != 0;
    int err = errno;
    std::fclose(f);
    if (failed) throw SceneError(path + ": cannot read: " + std::strerror(err));
    return parseScene(text, path);
}

} // namespace mc
