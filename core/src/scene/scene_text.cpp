// Text-level checks of a scene file (scene_text.hpp).
#include "scene_text.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace sph::scene_text {

std::string without_bom(const std::string& text) {
  const std::size_t n = std::strlen(kUtf8Bom);
  return text.compare(0, n, kUtf8Bom) == 0 ? text.substr(n) : text;
}

namespace {

std::string at(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// The column (0-based) just past the quoted scalar that opens at `open`, or npos if it is not
/// closed on this line. YAML: in "..." a backslash escapes the next character; in '...' a
/// doubled '' is a quote.
std::size_t past_quoted(const std::string& line, std::size_t open) {
  const char quote = line[open];
  for (std::size_t i = open + 1; i < line.size(); ++i) {
    if (quote == '"' && line[i] == '\\') {
      ++i;
      continue;
    }
    if (line[i] != quote) continue;
    if (quote == '\'' && i + 1 < line.size() && line[i + 1] == '\'') {
      ++i;
      continue;
    }
    return i + 1;
  }
  return std::string::npos;
}

/// Issues of one line (without its newline); `number` is 1-based.
void check_line(const std::string& line, std::size_t number, std::vector<SceneIssue>& out) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", c);
      out.push_back({"", at(number, i + 1) + ": a control character (byte " + std::string(byte) +
                             "); a scene file is text (is this the right file?)"});
      return;
    }
  }
  // yaml-cpp refuses a tab before the first character of a line, blank lines included.
  const std::size_t indent_end = std::min(line.find_first_not_of(" \t"), line.size());
  if (line.find('\t') < indent_end) {
    out.push_back({"", at(number, line.find('\t') + 1) +
                           ": a tab in the indentation; YAML indents with spaces only (replace the tab with spaces)"});
    return;
  }
  // Where a value (or a key) may start, a quote opens a quoted scalar; elsewhere it is part of
  // a plain word (name: it's).
  bool value_start = true;
  for (std::size_t i = indent_end; i < line.size();) {
    const char c = line[i];
    if (c == ' ' || c == '\t') {
      ++i;
      continue;
    }
    if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) return;  // a comment
    if (value_start && (c == '"' || c == '\'')) {
      const std::size_t end = past_quoted(line, i);
      if (end == std::string::npos) {
        out.push_back({"", at(number, i + 1) + ": the quoted value opened here is not closed on this line (a missing " +
                               std::string(1, c) + "); every scene value fits on one line"});
        return;
      }
      i = end;
      value_start = false;
      continue;
    }
    const bool separator_follows = i + 1 >= line.size() || line[i + 1] == ' ' || line[i + 1] == '\t';
    value_start = c == '[' || c == '{' || c == ',' || ((c == ':' || c == '-') && separator_follows) ||
                  (value_start && c == '?' && separator_follows);
    ++i;
  }
}

}  // namespace

std::vector<SceneIssue> text_issues(const std::string& text) {
  std::vector<SceneIssue> issues;
  std::size_t number = 1;
  for (std::size_t pos = 0; pos <= text.size(); ++number) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    check_line(line, number, issues);
    pos = end + 1;
  }
  return issues;
}

}  // namespace sph::scene_text
