#pragma once
/// Checks of a generated report (docs/results/report.md) so that it cannot drift
/// from the code: its Markdown tables are parsed, and the tables the report marks
/// as deterministic are compared cell by cell with a fresh run.
///
/// The marker is an HTML comment on the line before a table (invisible when the
/// Markdown is rendered):
///
///     <!-- drift-check: length m | searched nodes | CR % -->
///
/// naming the columns whose values depend only on the code and the data (lengths,
/// node counts, CR, clearances), not on the machine (timings) or the run's size
/// (`--quick`). A table is identified by the heading above it and its position
/// among the marked tables under that heading; a row by its first cell.
#include <cstddef>
#include <string>
#include <vector>

namespace chargenav {

/// One Markdown table.
struct MarkdownTable {
  std::string heading;  ///< text of the nearest heading above it ("" if none), without the #s
  int line = 0;         ///< 1-based line of its header row
  int ordinal = 0;      ///< position among the tables under the same heading (0-based)
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Columns named by a drift-check marker right above it (empty: not marked).
  std::vector<std::string> checked_columns;
  bool marked = false;
};

/// Every table of `md` (cells trimmed; the |---| separator row dropped).
std::vector<MarkdownTable> parse_markdown_tables(const std::string& md);
/// Every heading of `md` ("## Title" -> "Title"), in order.
std::vector<std::string> markdown_headings(const std::string& md);
/// The drift-check marker line for these columns.
std::string drift_marker(const std::vector<std::string>& columns);

/// The result of comparing a committed report with a fresh one.
struct ReportDrift {
  std::size_t tables = 0;  ///< marked tables compared
  std::size_t values = 0;  ///< cells compared
  /// One line per difference: which table (heading), row, column, both values.
  std::vector<std::string> differences;
  bool ok() const noexcept { return differences.empty(); }
};

/// Compares every marked table of `committed` with the table of `fresh` under the
/// same heading and ordinal: a marked table missing from `fresh`, a checked column
/// or row missing, or a differing cell is a difference. Rows are matched by their
/// first cell (the k-th repeat of a first cell gets " #k").
ReportDrift compare_reports(const std::string& committed, const std::string& fresh);

}  // namespace chargenav
