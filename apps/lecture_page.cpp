#include "lecture_page.h"

#include "mc/markup.h"
#include "mc/text_file.h"

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

namespace mc {

namespace {

using nlohmann::json;

bool readFile(const std::string& path, std::string& text, std::string* error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (error) *error = path + ": cannot read it";
        return false;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return true;
}

const PageSection* findSection(const std::vector<PageSection>& sections,
                               const std::string& folder) {
    for (const PageSection& s : sections)
        if (s.folder == folder) return &s;
    return nullptr;
}

// A figure by its file (a series' first image) or the start of its title.
const DemoFigure* findFigure(const PageSection& s, const json& ref) {
    for (const DemoFigure& f : s.section.figures) {
        if (ref.contains("file") && f.file == ref["file"].get<std::string>()) return &f;
        if (ref.contains("title") && f.title.rfind(ref["title"].get<std::string>(), 0) == 0)
            return &f;
    }
    return nullptr;
}

// A lab's preformatted table as an HTML table: columns are separated by two or more spaces.
void writeTable(std::ostringstream& html, const DemoTable& t) {
    std::istringstream lines(t.text);
    std::string line;
    bool header = true;
    html << "<table class=\"numbers\"><caption>" << escapeMarkup(t.title) << "</caption>\n";
    static const std::regex gap(" {2,}");
    while (std::getline(lines, line)) {
        const std::size_t begin = line.find_first_not_of(' ');
        if (begin == std::string::npos) continue;
        line = line.substr(begin);
        html << "<tr>";
        for (std::sregex_token_iterator cell(line.begin(), line.end(), gap, -1), end; cell != end;
             ++cell)
            html << (header ? "<th>" : "<td>") << escapeMarkup(cell->str())
                 << (header ? "</th>" : "</td>");
        html << "</tr>\n";
        header = false;
    }
    html << "</table>\n";
}

void writeFigure(std::ostringstream& html, const std::string& prefix, const DemoFigure& f) {
    html << "<figure";
    if (!f.series.empty()) {
        json frames = json::array();
        for (const DemoFrame& frame : f.series)
            frames.push_back({{"src", prefix + frame.file}, {"label", frame.label}});
        html << " class=\"series\" data-frames=\"" << escapeMarkup(frames.dump()) << "\"";
    }
    const std::string first = prefix + (f.series.empty() ? f.file : f.series[0].file);
    html << "><img src=\"" << escapeMarkup(first) << "\" alt=\"" << escapeMarkup(f.title)
         << "\"><figcaption>" << escapeMarkup(f.title) << "<span class=\"frame\">"
         << (f.series.empty() ? "" : " — " + escapeMarkup(f.series[0].label))
         << "</span></figcaption></figure>\n";
}

void writeSlide(std::ostringstream& html, const json& slide, std::size_t index, std::size_t count,
                const std::vector<PageSection>& sections) {
    const std::string title = slide.value("title", "");
    html << "<section class=\"slide\" id=\"slide-" << index + 1 << "\">\n<h1>"
         << escapeMarkup(title) << "</h1>\n";
    if (slide.contains("formula"))
        html << "<p class=\"formula\">" << escapeMarkup(slide["formula"].get<std::string>())
             << "</p>\n";
    html << "<div class=\"body\">\n";
    if (slide.contains("live")) {
        html << "<div class=\"live\" data-live=\"" << escapeMarkup(slide["live"].get<std::string>())
             << "\"></div>\n";
    } else if (slide.contains("table")) {
        const json& t = slide["table"];
        const PageSection* s = findSection(sections, t.value("section", ""));
        const std::size_t k = t.value("index", 0);
        if (s && k < s->section.tables.size())
            writeTable(html, s->section.tables[k]);
        else
            html << "<p class=\"missing\">Not rendered yet: "
                 << escapeMarkup(t.value("section", ""))
                 << "'s program has not written this table (is its lab written?)</p>\n";
    } else if (slide.contains("figures")) {
        const bool wipe = slide.value("wipe", false) && slide["figures"].size() == 2;
        html << "<div class=\"figures n" << slide["figures"].size() << (wipe ? " wipe" : "")
             << "\">\n";
        for (const json& ref : slide["figures"]) {
            const std::string folder = ref.value("section", "");
            const PageSection* s = findSection(sections, folder);
            const DemoFigure* f = s ? findFigure(*s, ref) : nullptr;
            if (f)
                writeFigure(html, folder + "/", *f);
            else
                html << "<p class=\"missing\">Not rendered yet: " << escapeMarkup(folder)
                     << "'s program has not written this figure (is its lab written?)</p>\n";
        }
        html << "</div>\n";
    }
    html << "</div>\n";
    if (slide.contains("takeaway"))
        html << "<p class=\"takeaway\">" << escapeMarkup(slide["takeaway"].get<std::string>())
             << "</p>\n";
    html << "<p class=\"number\">" << index + 1 << " / " << count << "</p>\n</section>\n";
}

} // namespace

bool writeLecturePage(const std::string& path, const std::string& slidesFile,
                      const std::string& assetsDir, const std::vector<PageSection>& sections,
                      std::string* error) {
    std::string planText, style, script, live;
    if (!readFile(slidesFile, planText, error) ||
        !readFile(assetsDir + "/lecture.css", style, error) ||
        !readFile(assetsDir + "/lecture.js", script, error) ||
        !readFile(assetsDir + "/live_mc.js", live, error))
        return false;
    json plan;
    try {
        plan = json::parse(planText);
        if (!plan.at("slides").is_array() || plan["slides"].empty())
            throw std::runtime_error("\"slides\" must be a list of slides");
        for (const json& s : plan["slides"])
            if (!s.contains("title") ||
                !(s.contains("live") || s.contains("table") || s.contains("figures")))
                throw std::runtime_error("every slide needs a \"title\" and one of \"live\", "
                                         "\"table\" or \"figures\" (docs/lecture.md)");
    } catch (const std::exception& e) {
        if (error) *error = slidesFile + ": " + e.what();
        return false;
    }
    const std::string title = plan.value("title", "Monte Carlo rendering");
    const std::size_t count = plan["slides"].size();
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
         << escapeMarkup(title) << "</title>\n<style>" << style << "</style>\n</head>\n<body>\n";
    for (std::size_t i = 0; i < count; ++i)
        writeSlide(html, plan["slides"][i], i, count, sections);
    html << "<script>" << live << "</script>\n<script>" << script
         << "</script>\n</body>\n</html>\n";
    return writeTextFileAtomically(path, html.str(), error);
}

} // namespace mc
