// One section of the lecture demo page, as a lab driver hands it to the page.
//
// Each lab driver writes OUT/section.json beside its tables and figures; mclab-demo gathers the
// sections, in lab order, into OUT/../index.html. Paths inside are relative to the section's
// folder.
#pragma once

#include <string>
#include <vector>

namespace mc {

/// One image of a figure's series, with the label its step shows (e.g. "16 samples").
struct DemoFrame {
    std::string file; ///< an image in the section's folder
    std::string label;
};

struct DemoFigure {
    std::string file; ///< an image (PNG or SVG) in the section's folder; a series' first image
    std::string title;
    std::string caption; ///< plain text
    /// When not empty, the page shows these images one at a time in `file`'s place, with a
    /// control to step through them (all of the same size, for a flicker comparison).
    std::vector<DemoFrame> series = {};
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
