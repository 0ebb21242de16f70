#pragma once
// Internal to core/src/scene: what is checked of a scene file's text before YAML parses it, so
// that the mistakes yaml-cpp reports in its own terms ("illegal map value", a quote that
// silently swallows the rest of the file) get a message that says what is wrong.
#include <cstddef>
#include <string>
#include <vector>

#include "sph/scene/scene_loader.hpp"

namespace sph::scene_text {

/// The largest scene file read (bytes). A scene is a few kilobytes; the cap keeps `sph validate
/// /dev/zero` or a mistyped data file from being read into memory without bound.
inline constexpr std::size_t kMaxSceneBytes = std::size_t{1} << 20;

/// The UTF-8 byte-order mark some editors write at the start of a file; YAML allows it there.
inline constexpr const char* kUtf8Bom = "\xEF\xBB\xBF";

/// `text` without a leading UTF-8 byte-order mark.
std::string without_bom(const std::string& text);

/// Problems of the text itself, with 1-based lines in their messages (key ""): a tab in the
/// indentation (YAML indents with spaces only), a quoted value not closed on its line (every
/// scene value fits on one line), a NUL byte or other control character (a scene is text).
std::vector<SceneIssue> text_issues(const std::string& text);

}  // namespace sph::scene_text
