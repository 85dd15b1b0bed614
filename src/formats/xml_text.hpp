#pragma once
// Text made safe for XML character data and attribute values.

#include <string>
#include <string_view>

namespace skelgraph {

/// Appends `text` escaped for XML (& < > " '). Bytes that are not valid UTF-8, and control
/// characters XML 1.0 forbids, become U+FFFD, so any map path gives a well-formed file.
void appendXmlText(std::string& out, std::string_view text);

}  // namespace skelgraph
