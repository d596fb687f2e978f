// Escaping text for HTML, SVG and XML documents.
#pragma once

#include <string>

namespace mc {

/// `text` with &, <, >, " and ' replaced by character references: safe as element content and as
/// a quoted attribute value in HTML, SVG and XML. Bytes are otherwise passed through unchanged.
std::string escapeMarkup(const std::string& text);

} // namespace mc
