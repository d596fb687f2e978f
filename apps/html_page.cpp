#include "html_page.h"

#include "mc/markup.h"
#include "mc/text_file.h"

#include <sstream>

namespace mc {

namespace {

const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; padding: 0 1em; color: #222; }
h1 { font-weight: 600; }
nav a { margin-right: 1em; }
p.links a { font-size: 1.2em; font-weight: 600; }
section { margin-bottom: 3em; border-top: 1px solid #ddd; padding-top: 1em; }
.figures { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
figure { margin: 0; }
figure img { display: block; max-width: 100%; border: 1px solid #ccc; }
figcaption { font-size: 0.85em; color: #555; max-width: 640px; margin-top: 0.4em; }
figcaption b { color: #222; }
pre { background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.9em; }
.stepper { display: flex; flex-wrap: wrap; gap: 0.3em; margin-top: 0.4em; }
.stepper button { font: inherit; font-size: 0.85em; padding: 0.15em 0.6em; cursor: pointer; }
.stepper button[aria-pressed="true"] { background: #222; color: #fff; }
section.pending h2, nav a.pending { color: #a05a00; }
section.pending p { background: #fff6e5; border-left: 4px solid #e09a30; padding: 0.6em 1em; }
)";

// Steps a series figure: its buttons swap the image; the arrow keys step while a button has
// focus. Inline and self-contained, so the page works from file:// with no network.
const char* kStepperScript = R"(
document.querySelectorAll('figure.series').forEach(function (fig) {
  var img = fig.querySelector('img');
  var buttons = Array.prototype.slice.call(fig.querySelectorAll('.stepper button'));
  function show(i) {
    img.src = buttons[i].getAttribute('data-src');
    img.alt = buttons[i].textContent;
    buttons.forEach(function (b, j) { b.setAttribute('aria-pressed', j === i ? 'true' : 'false'); });
  }
  buttons.forEach(function (b, i) {
    b.addEventListener('click', function () { show(i); });
    b.addEventListener('keydown', function (e) {
      var j = e.key === 'ArrowRight' ? i + 1 : e.key === 'ArrowLeft' ? i - 1 : -1;
      if (j >= 0 && j < buttons.length) { show(j); buttons[j].focus(); e.preventDefault(); }
    });
  });
});
)";

// A figure: one image, or a series with one button per image.
void writeFigure(std::ostringstream& html, const std::string& prefix, const DemoFigure& f) {
    if (f.series.empty()) {
        html << "<figure><img src=\"" << escapeMarkup(prefix + f.file) << "\" alt=\""
             << escapeMarkup(f.title) << "\"><figcaption><b>" << escapeMarkup(f.title) << "</b><br>"
             << escapeMarkup(f.caption) << "</figcaption></figure>\n";
        return;
    }
    html << "<figure class=\"series\"><img src=\"" << escapeMarkup(prefix + f.series[0].file)
         << "\" alt=\"" << escapeMarkup(f.series[0].label) << "\"><div class=\"stepper\">";
    for (std::size_t i = 0; i < f.series.size(); ++i)
        html << "<button type=\"button\" aria-pressed=\"" << (i == 0 ? "true" : "false")
             << "\" data-src=\"" << escapeMarkup(prefix + f.series[i].file) << "\">"
             << escapeMarkup(f.series[i].label) << "</button>";
    html << "</div><figcaption><b>" << escapeMarkup(f.title) << "</b><br>"
         << escapeMarkup(f.caption) << "</figcaption></figure>\n";
}

std::string anchor(std::size_t i) {
    return "s" + std::to_string(i + 1);
}

// A section with nothing to show (a lab not written yet, or whose program did not run) is marked,
// so that it stands out on the page and in the list of sections.
std::string pendingClass(const DemoSection& s) {
    return s.tables.empty() && s.figures.empty() ? " class=\"pending\"" : "";
}

} // namespace

bool writeHtmlPage(const std::string& path, const std::string& title,
                   const std::vector<PageSection>& sections, std::string* error,
                   const std::vector<PageLink>& links) {
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         << "<title>" << escapeMarkup(title) << "</title>\n<style>" << kStyle << "</style>\n"
         << "</head>\n<body>\n<h1>" << escapeMarkup(title) << "</h1>\n";
    for (const PageLink& l : links)
        html << "<p class=\"links\"><a href=\"" << escapeMarkup(l.href) << "\">"
             << escapeMarkup(l.text) << "</a></p>\n";
    html << "<nav>";
    for (std::size_t i = 0; i < sections.size(); ++i)
        html << "<a href=\"#" << anchor(i) << "\"" << pendingClass(sections[i].section) << ">"
             << escapeMarkup(sections[i].section.heading) << "</a>";
    html << "</nav>\n";
    for (std::size_t i = 0; i < sections.size(); ++i) {
        const PageSection& ps = sections[i];
        const std::string prefix = ps.folder.empty() ? "" : ps.folder + "/";
        html << "<section id=\"" << anchor(i) << "\"" << pendingClass(ps.section) << ">\n<h2>"
             << escapeMarkup(ps.section.heading) << "</h2>\n";
        if (!ps.section.intro.empty()) html << "<p>" << escapeMarkup(ps.section.intro) << "</p>\n";
        for (const DemoTable& t : ps.section.tables)
            html << "<h3>" << escapeMarkup(t.title) << "</h3>\n<pre>" << escapeMarkup(t.text)
                 << "</pre>\n";
        html << "<div class=\"figures\">\n";
        for (const DemoFigure& f : ps.section.figures)
            writeFigure(html, prefix, f);
        html << "</div>\n</section>\n";
    }
    html << "<script>" << kStepperScript << "</script>\n</body>\n</html>\n";
    return writeTextFileAtomically(path, html.str(), error);
}

} // namespace mc
