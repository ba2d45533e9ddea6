// libFuzzer target: the episode trace JSON the replay viewer reads
// (validate_viewer_trace, viewer_html; docs/viewer.md). Input that is not JSON
// is skipped: the JSON parser is nlohmann's, not ours.
#include <nlohmann/json.hpp>

#include "chargenav/render/viewer.hpp"
#include "render/viewer_json.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace chargenav;
  const nlohmann::json trace = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (trace.is_discarded()) return 0;
  fuzz::expect_documented_errors([&] {
    ViewerOptions opt;
    opt.initial_step = 3;
    const std::string html = viewer_html(trace, opt);
    if (html.find("</html>") == std::string::npos) __builtin_trap();
  });
  return 0;
}
