#include "data/motion/joint_names.h"

#include <cctype>

namespace sa {
namespace {

bool is_upper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool is_lower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_separator(char c) {
  return c == '_' || c == '.' || c == ':' || c == '-' || c == ' ' || c == '|';
}

}  // namespace

std::vector<NameWord> name_word_spans(const std::string& s) {
  std::vector<NameWord> out;
  size_t begin = std::string::npos;
  for (size_t i = 0; i <= s.size(); ++i) {
    const bool end = i == s.size() || is_separator(s[i]);
    bool boundary = false;
    if (!end && begin != std::string::npos && i > begin) {
      const char a = s[i - 1], b = s[i];
      boundary = (is_lower(a) && is_upper(b)) || (is_digit(a) != is_digit(b)) ||
                 (is_upper(a) && is_upper(b) && i + 1 < s.size() && is_lower(s[i + 1]));
    }
    if ((end || boundary) && begin != std::string::npos) {
      out.push_back({begin, i - begin});
      begin = std::string::npos;
    }
    if (!end && begin == std::string::npos) begin = i;
  }
  return out;
}

std::vector<std::string> name_words(const std::string& name) {
  std::vector<std::string> out;
  for (const NameWord& w : name_word_spans(name))
    out.push_back(to_lower(name.substr(w.begin, w.size)));
  return out;
}

std::string to_lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int side_of_word(const std::string& word) {
  const std::string w = to_lower(word);
  if (w == "l" || w == "left") return 1;
  if (w == "r" || w == "right") return -1;
  return 0;
}

}  // namespace sa
