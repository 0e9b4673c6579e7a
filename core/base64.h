// Base64 (standard alphabet, padded): image data URLs for the LLM client, binary arrays inlined
// in the HTML report.
#pragma once

#include <string>
#include <string_view>

namespace sa {

std::string base64(std::string_view bytes);

}  // namespace sa
