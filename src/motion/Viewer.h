#pragma once
// viewer.html: one self-contained page that plays motion.glb over its environment, offline
// from file:// (docs/viewer.md). The page template, with three.js and the player already
// inlined, is built from viewer/ by the build (node + esbuild) as clamber-viewer.html beside
// the clamber binary; the motion is inlined into it here.

#include <filesystem>
#include <optional>
#include <string>

namespace clamber {

// The page template's text: $CLAMBER_VIEWER_PAGE when set, else clamber-viewer.html in
// `folder` (the Python package passes its own), else in the folder of the running
// executable. nullopt, with the reason in `whyNot`, when it is missing or is not a clamber
// viewer page.
std::optional<std::string> loadViewerPage(std::string& whyNot, const std::filesystem::path& folder = {});

// The page with the .glb's bytes inlined (base64) in place of the template's placeholder.
std::string viewerHtml(const std::string& page, const std::string& glb);

}  // namespace clamber
