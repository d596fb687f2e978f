// A small writer for the demo's self-contained HTML page (no scripts or styles fetched from
// anywhere: it works offline from a file:// URL).
#pragma once

#include <string>
#include <vector>

namespace mc {

struct HtmlFigure {
    std::string image;   ///< path of the image, relative to the page
    std::string title;
    std::string caption; ///< plain text; escaped when written
};

struct HtmlSection {
    std::string heading;
    std::string intro; ///< plain text paragraph
    std::vector<HtmlFigure> figures;
};

/// Escape &, <, >, " and ' for use in HTML text and attribute values.
std::string escapeHtml(const std::string& text);

/// Write the page to `path` (through a temporary file, so a reader never sees half a page).
/// Returns false and sets `error` on failure.
bool writeHtmlPage(const std::string& path, const std::string& title,
                   const std::vector<HtmlSection>& sections, std::string* error);

} // namespace mc
