#pragma once
/// The viewer (chargenav/render/viewer.hpp) for a parsed trace. NOT installed: for the
/// CLI, the tests and the fuzz targets of this project (through chargenav::internal,
/// as "render/viewer_json.hpp"); the public API takes the trace's JSON text.
#include <string>

#include <nlohmann/json.hpp>

#include "chargenav/render/viewer.hpp"

namespace chargenav {

/// See validate_viewer_trace(std::string_view).
void validate_viewer_trace(const nlohmann::json& trace);
/// See viewer_html(std::string_view, const ViewerOptions&).
std::string viewer_html(const nlohmann::json& trace, const ViewerOptions& opt = {});
/// See write_viewer(std::string_view, const std::string&, const ViewerOptions&).
void write_viewer(const nlohmann::json& trace, const std::string& html_path, const ViewerOptions& opt = {});

}  // namespace chargenav
