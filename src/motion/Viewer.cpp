#include "src/motion/Viewer.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace clamber {
namespace {

// The template's stand-in for the motion; it occurs exactly once in a built page.
constexpr const char* kPlaceholder = "__CLAMBER_GLB_BASE64__";
constexpr std::uintmax_t kMaxPageBytes = 64u << 20;

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = bytes.size() - i;
    std::uint32_t chunk = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
    if (left > 1) chunk |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (left > 2) chunk |= std::uint32_t(static_cast<unsigned char>(bytes[i + 2]));
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += left > 1 ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += left > 2 ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

std::filesystem::path defaultPagePath() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path("clamber-viewer.html") : exe.parent_path() / "clamber-viewer.html";
}

}  // namespace

std::optional<std::string> loadViewerPage(std::string& whyNot, const std::filesystem::path& folder) {
  const char* override = std::getenv("CLAMBER_VIEWER_PAGE");
  const std::filesystem::path path = override && *override ? std::filesystem::path(override)
                                     : !folder.empty()      ? folder / "clamber-viewer.html"
                                                            : defaultPagePath();
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    whyNot = path.string() + " is missing (build it: tools/setup installs node and the npm packages, then rebuild)";
    return std::nullopt;
  }
  if (size > kMaxPageBytes) {
    whyNot = path.string() + ": larger than a viewer page can be";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string page = text.str();
  if (!in || page.find(kPlaceholder) == std::string::npos) {
    whyNot = path.string() + ": not a clamber viewer page (no motion placeholder)";
    return std::nullopt;
  }
  return page;
}

std::string viewerHtml(const std::string& page, const std::string& glb) {
  const std::size_t at = page.find(kPlaceholder);
  if (at == std::string::npos) throw std::invalid_argument("viewer.html: the page template has no motion placeholder");
  std::string html;
  const std::string encoded = base64(glb);
  html.reserve(page.size() + encoded.size());
  html.append(page, 0, at).append(encoded).append(page, at + std::strlen(kPlaceholder), std::string::npos);
  return html;
}

}  // namespace clamber
