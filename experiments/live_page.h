// The page `socialagent stream --serve` shows at its address: the report viewer's people
// (experiments/viewer/people.js) drawn live from the stream's events (experiments/viewer/live.js),
// three.js inlined, so it needs nothing but the stream's own server.
#pragma once

#include <string>

namespace sa::exp {

// The page's HTML; without the viewer's scripts, a page that says which file is missing.
std::string live_page_html(const std::string& viewer_dir = "");

}  // namespace sa::exp
