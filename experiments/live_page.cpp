#include "experiments/live_page.h"

#include "experiments/html_report.h"
#include "experiments/html_tables.h"
#include "experiments/viewer_assets.h"

namespace sa::exp {

std::string live_page_html(const std::string& dir) {
  std::string why;
  const std::string scripts =
      viewer_scripts(viewer_dir(dir), {"people.js", "live_mic.js", "live.js"}, why);
  std::string h =
      "<!doctype html><html><head><meta charset='utf-8'><title>Social Agent: live</title>"
      "<style>body{font-family:sans-serif;margin:1.5em;color:#222}canvas{border:1px solid "
      "#ccc}.note{color:#555}</style></head><body><h1>Both people, live</h1>";
  if (scripts.empty())
    return h + "<p id='live-status'>The live view cannot start: " + html_escape(why) +
           "</p></body></html>";
  h += std::string(
           "<div id='live-mic'></div><canvas id='view3d' width='960' height='540'></canvas>"
           "<p id='live-signals' class=note></p><p id='live-status' class=note>Connecting to "
           "the stream.</p><p class=note>Person A orange, "
           "person B blue; each head's nose and gaze ray point where it faces. Drag to "
           "orbit, scroll to zoom. Viewer: three.js ") +
       kThreeVersion + " (MIT), inlined.</p>" + scripts + "</body></html>";
  return h;
}

}  // namespace sa::exp
