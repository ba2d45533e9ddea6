#pragma once
/// The one way chargenav writes a file (maps, JSON, traces, figures, viewer, CSV,
/// reports): all or nothing, so a failed command never leaves a file that looks valid.
#include <string>
#include <string_view>

namespace chargenav {

/// Writes `content` to `path` atomically.
///
/// 1. A temporary file is created beside the target (same folder, so the final
///    rename cannot cross file systems), 2. every byte is written and fsync'd, its
///    mode set to 0644, 3. it is renamed onto the target. On any failure the
///    temporary file is removed, an existing target is left as it was, and
///    ParseError(path, 0, reason) is thrown, naming what failed and the system's
///    reason (e.g. "No space left on device", "Permission denied").
///
/// NB: a target that exists and is not a regular file (a character device such as
/// /dev/stdout or /dev/full, a FIFO) cannot be replaced by a rename; it is opened
/// and written directly, and every write error is still reported.
/// Throws ParseError when the folder does not exist, the path is a folder, or the
/// folder is not writable.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace chargenav
