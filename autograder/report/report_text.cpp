#include "report_text.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace mc::grade {

namespace {

const char kReplacement[] = "\xEF\xBF\xBD"; // U+FFFD

bool isContinuation(unsigned char c) {
    return (c & 0xC0) == 0x80;
}

// Length of the valid UTF-8 sequence starting at s[i], its code point in *cp; 0 when invalid, with
// *bad set to how many bytes form the invalid prefix (at least 1), so that one U+FFFD replaces
// each maximal ill-formed subpart, as Unicode recommends.
std::size_t decodeUtf8(std::string_view s, std::size_t i, char32_t* cp, std::size_t* bad) {
    const auto c0 = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF; // allowed range of the second byte
    if (c0 >= 0xC2 && c0 <= 0xDF) {
        len = 2;
    } else if (c0 >= 0xE0 && c0 <= 0xEF) {
        len = 3;
        if (c0 == 0xE0) lo = 0xA0; // overlong
        if (c0 == 0xED) hi = 0x9F; // surrogates
    } else if (c0 >= 0xF0 && c0 <= 0xF4) {
        len = 4;
        if (c0 == 0xF0) lo = 0x90; // overlong
        if (c0 == 0xF4) hi = 0x8F; // above U+10FFFF
    } else {
        *bad = 1;
        return 0;
    }
    char32_t value = c0 & (0xFF >> (len + 1));
    for (std::size_t k = 1; k < len; ++k) {
        if (i + k >= s.size()) {
            *bad = k;
            return 0;
        }
        const auto c = static_cast<unsigned char>(s[i + k]);
        const bool ok = k == 1 ? (c >= lo && c <= hi) : isContinuation(c);
        if (!ok) {
            *bad = k;
            return 0;
        }
        value = (value << 6) | (c & 0x3F);
    }
    *cp = value;
    return len;
}

std::size_t backToCharBoundary(const std::string& s, std::size_t cut) {
    while (cut > 0 && cut < s.size() && isContinuation(static_cast<unsigned char>(s[cut])))
        --cut;
    return cut;
}

std::string printf1(const char* format, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v);
    return buffer;
}

} // namespace

std::string cleanText(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            if (c == '\r') {
                // "\r\n" is one newline; a lone "\r" (a progress bar) starts a new line too.
                if (i + 1 >= s.size() || s[i + 1] != '\n') out += '\n';
            } else if (c == '\t' || c == '\n' || (c >= 0x20 && c != 0x7F)) {
                out += static_cast<char>(c);
            }
            ++i;
            continue;
        }
        char32_t cp = 0;
        std::size_t bad = 0;
        const std::size_t len = decodeUtf8(s, i, &cp, &bad);
        if (len == 0) {
            out += kReplacement;
            i += bad;
            continue;
        }
        const bool c1Control = cp >= 0x80 && cp <= 0x9F;
        const bool nonCharacter = cp == 0xFFFE || cp == 0xFFFF;
        if (!c1Control && !nonCharacter) out.append(s.data() + i, len);
        i += len;
    }
    return out;
}

std::string truncateText(const std::string& s, std::size_t maxBytes) {
    if (s.size() <= maxBytes) return s;
    constexpr std::size_t kNoteRoom = 48; // "\n… [18446744073709551615 more bytes left off]"
    std::size_t cut = maxBytes > kNoteRoom ? maxBytes - kNoteRoom : maxBytes;
    cut = backToCharBoundary(s, cut);
    std::string out = s.substr(0, cut);
    if (maxBytes > kNoteRoom)
        out += "\n\xE2\x80\xA6 [" + std::to_string(s.size() - cut) + " more bytes left off]";
    return out;
}

std::string oneLine(std::string_view s, std::size_t maxBytes) {
    std::string out = cleanText(s);
    for (char& c : out)
        if (c == '\n' || c == '\t') c = ' ';
    if (out.size() > maxBytes)
        out = out.substr(0, backToCharBoundary(out, maxBytes)) + "\xE2\x80\xA6";
    return out;
}

std::string firstLines(const std::string& s, std::size_t maxLines, std::size_t maxColumns) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < s.size()) {
        std::size_t end = s.find('\n', start);
        if (end == std::string::npos) end = s.size();
        lines.push_back(s.substr(start, end - start));
        start = end + 1;
    }
    std::string out;
    for (std::size_t k = 0; k < lines.size() && k < maxLines; ++k) {
        std::string line = lines[k];
        if (line.size() > maxColumns)
            line = line.substr(0, backToCharBoundary(line, maxColumns)) + "\xE2\x80\xA6";
        out += line + "\n";
    }
    if (lines.size() > maxLines)
        out += "\xE2\x80\xA6 (" + std::to_string(lines.size() - maxLines) + " more lines)\n";
    return out;
}

double finiteOr0(double v) {
    return std::isfinite(v) ? v : 0.0;
}

std::string formatPoints(double points) {
    const double v = finiteOr0(points);
    std::string out =
        std::abs(std::round(v * 10.0) / 10.0 - v) < 1e-9 ? printf1("%.1f", v) : printf1("%.2f", v);
    if (out == "-0.0" || out == "-0.00") out.erase(0, 1);
    return out;
}

std::string formatProbability(double p) {
    const double v = finiteOr0(p);
    if (v == 0.0) return "0";
    if (std::abs(v) >= 1e-3) return printf1("%.3g", v);
    std::string s = printf1("%.1e", v); // "2.5e-06"
    const std::size_t e = s.find('e');
    std::string mantissa = s.substr(0, e);
    if (mantissa.size() > 2 && mantissa.compare(mantissa.size() - 2, 2, ".0") == 0)
        mantissa.resize(mantissa.size() - 2);
    return mantissa + "e" + std::to_string(std::stoi(s.substr(e + 1)));
}

std::string formatSeconds(double seconds) {
    const double v = finiteOr0(seconds);
    if (v < 1.0) return printf1("%.3f s", v);
    if (v < 60.0) return printf1("%.1f s", v);
    const long whole = std::lround(v);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", whole / 60, whole % 60);
    return buffer;
}

std::string formatFixed(double v, int decimals) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, finiteOr0(v));
    return buffer;
}

std::string visibilityNote(Visibility v) {
    switch (v) {
    case Visibility::Visible:
        return "";
    case Visibility::Hidden:
        return "hidden";
    case Visibility::AfterDueDate:
        return "after due date";
    case Visibility::AfterPublished:
        return "after published";
    }
    return "";
}

std::vector<LabGroup> groupByLab(const GradeReport& report) {
    std::vector<LabGroup> groups;
    auto find = [&](const std::string& lab) -> LabGroup& {
        for (LabGroup& g : groups)
            if (g.lab == lab) return g;
        groups.push_back(LabGroup{});
        groups.back().lab = lab;
        return groups.back();
    };
    for (const LabSummary& summary : report.labs) {
        LabGroup& g = find(summary.lab);
        if (!g.summary) g.summary = &summary;
    }
    for (const TestResult& t : report.tests)
        find(t.lab).tests.push_back(&t);

    // Leading digits give "1.3" for lab 01's third test, as students know the labs; when some lab
    // lacks them or two share them, positions keep the numbers unique instead.
    std::vector<int> leading;
    std::set<int> distinct;
    for (const LabGroup& g : groups) {
        std::size_t k = 0;
        int n = 0;
        while (k < g.lab.size() && k < 6 && g.lab[k] >= '0' && g.lab[k] <= '9')
            n = n * 10 + (g.lab[k++] - '0');
        leading.push_back(k > 0 ? n : -1);
        if (k > 0) distinct.insert(n);
    }
    const bool useLeading = distinct.size() == groups.size();
    for (std::size_t i = 0; i < groups.size(); ++i) {
        LabGroup& g = groups[i];
        g.number = useLeading ? leading[i] : static_cast<int>(i) + 1;
        for (const TestResult* t : g.tests) {
            g.score += finiteOr0(t->score);
            g.maxScore += finiteOr0(t->maxScore);
        }
        if (g.tests.empty() && g.summary) {
            g.score = finiteOr0(g.summary->score);
            g.maxScore = finiteOr0(g.summary->maxScore);
        }
    }
    return groups;
}

double totalScore(const GradeReport& report) {
    double s = 0.0;
    for (const TestResult& t : report.tests)
        s += finiteOr0(t.score);
    return s;
}

double totalMaxScore(const GradeReport& report) {
    double s = 0.0;
    for (const TestResult& t : report.tests)
        s += finiteOr0(t.maxScore);
    return s;
}

std::string testNumber(const LabGroup& group, std::size_t indexInGroup) {
    return std::to_string(group.number) + "." + std::to_string(indexInGroup + 1);
}

} // namespace mc::grade
