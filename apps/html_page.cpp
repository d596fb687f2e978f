#include "html_page.h"

#include "mc/text_file.h"

#include <sstream>

namespace mc {

std::string escapeHtml(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&#39;"; break;
        default: out += c;
        }
    }
    return out;
}

namespace {

const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-weight: 600; }
section { margin-bottom: 3em; }
.figures { display: flex; flex-wrap: wrap; gap: 1.5em; }
figure { margin: 0; }
figure img { display: block; max-width: 100%; image-rendering: pixelated; border: 1px solid #ccc; }
figcaption { font-size: 0.85em; color: #555; max-width: 520px; margin-top: 0.4em; }
figcaption b { color: #222; }
)";

} // namespace

bool writeHtmlPage(const std::string& path, const std::string& title,
                   const std::vector<HtmlSection>& sections, std::string* error) {
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<title>" << escapeHtml(title) << "</title>\n<style>" << kStyle << "</style>\n"
         << "</head>\n<body>\n<h1>" << escapeHtml(title) << "</h1>\n";
    for (const HtmlSection& section : sections) {
        html << "<section>\n<h2>" << escapeHtml(section.heading) << "</h2>\n";
        if (!section.intro.empty()) html << "<p>" << escapeHtml(section.intro) << "</p>\n";
        html << "<div class=\"figures\">\n";
        for (const HtmlFigure& f : section.figures) {
            html << "<figure><img src=\"" << escapeHtml(f.image) << "\" alt=\"" << escapeHtml(f.title)
                 << "\"><figcaption><b>" << escapeHtml(f.title) << "</b><br>" << escapeHtml(f.caption)
                 << "</figcaption></figure>\n";
        }
        html << "</div>\n</section>\n";
    }
    html << "</body>\n</html>\n";

    return writeTextFileAtomically(path, html.str(), error);
}

} // namespace mc
