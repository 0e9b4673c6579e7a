// The viewer's scripts as the report and the live page inline them: three.js r147 (npm, under
// experiments/viewer/node_modules), its controls and loader, and the viewer's own files.
#pragma once

#include <string>
#include <vector>

namespace sa::exp {

// The folder of viewer.js and node_modules/three: `given`, else $SA_VIEWER_DIR, else the source
// tree's experiments/viewer.
std::string viewer_dir(const std::string& given = "");

// "</script" inside an inlined script or text block would end it early.
std::string inline_safe(std::string text);

// <script> blocks of three.min.js, OrbitControls.js and GLTFLoader.js, then each of `own` (file
// names in the viewer folder). "" and `why` set when a file is missing.
std::string viewer_scripts(const std::string& dir, const std::vector<std::string>& own,
                           std::string& why);

}  // namespace sa::exp
