// The lecture: OUT/lecture.html, one slide per figure of the lecture, for a projector.
//
// The slides are apps/lecture/slides.json (docs/lecture.md says how to add one): each names a
// title, the one formula it is about, a takeaway line, and what it shows: a live Monte Carlo
// demonstration computed in the browser (apps/lecture/live_mc.js), a table of a lab's section,
// or one to three of its figures (a series gets a stepper shared by the slide's figures; two
// figures of the same size can be compared with a wipe). The page is one self-contained file:
// its style and scripts are inlined, its images are the sections' own files beside it.
#pragma once

#include "html_page.h"

#include <string>
#include <vector>

namespace mc {

/// Writes the lecture to `path` (atomically) from the plan `slidesFile`, the scripts and style
/// in `assetsDir` (lecture.css, lecture.js, live_mc.js) and the demo's `sections` (whose folders
/// are relative to the page). A slide whose figure or table is not among the sections (its lab
/// not written yet) says so in its place. Returns false and sets `error` (the file and what is
/// wrong) when the plan cannot be read or the page cannot be written.
bool writeLecturePage(const std::string& path, const std::string& slidesFile,
                      const std::string& assetsDir, const std::vector<PageSection>& sections,
                      std::string* error);

} // namespace mc
