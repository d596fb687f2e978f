// One section of the lecture demo page, as a lab driver hands it to the page.
//
// Each lab driver writes OUT/section.json beside its tables and figures; mclab-demo gathers the
// sections, in lab order, into OUT/../index.html. Paths inside are relative to the section's
// folder.
#pragma once

#include <string>
#include <vector>

namespace mc {

struct DemoFigure {
    std::string file; ///< an image (PNG or SVG) in the section's folder
    std::string title;
    std::string caption; ///< plain text
};

struct DemoTable {
    std::string title;
    std::string text; ///< preformatted, monospace
};

struct DemoSection {
    std::string heading;
    std::string intro; ///< plain text paragraph
    std::vector<DemoTable> tables;
    std::vector<DemoFigure> figures;
};

/// Write `section` to dir/section.json. Returns false and sets `error`.
bool writeDemoSection(const std::string& dir, const DemoSection& section, std::string* error);
/// Read dir/section.json. Returns false and sets `error` (file and what is wrong).
bool readDemoSection(const std::string& dir, DemoSection& section, std::string* error);

} // namespace mc
