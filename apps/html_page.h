// The demo's self-contained HTML page: no scripts or styles fetched from anywhere, so it works
// offline from a file:// URL. Images stay beside it, referenced by relative paths.
#pragma once

#include "mc/demo_section.h"

#include <string>
#include <vector>

namespace mc {

/// A section with the folder its files are in, relative to the page.
struct PageSection {
    std::string folder; ///< "" for files beside the page
    DemoSection section;
};

/// A link the page's header shows (another page beside it).
struct PageLink {
    std::string href, text;
};

/// Write the page to `path` (atomically). Returns false and sets `error` on failure.
bool writeHtmlPage(const std::string& path, const std::string& title,
                   const std::vector<PageSection>& sections, std::string* error,
                   const std::vector<PageLink>& links = {});

} // namespace mc
