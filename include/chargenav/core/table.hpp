#pragma once
/// The one table writer of chargenav: a header and rows of text cells, written as an
/// aligned plain-text table (terminals) or as a GitHub-flavoured Markdown table
/// (reports: docs/results/report.md, sweep_summary.md). Numbers are formatted by the
/// caller (core/format.hpp).
#include <string>
#include <vector>

namespace chargenav {

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  /// Appends a row; a row shorter than the header is padded with empty cells in the
  /// plain text (Markdown writes the cells given).
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  /// Plain text: the first column left-aligned, the others right-aligned, two spaces
  /// apart, a line of dashes under the header.
  std::string str() const;
  /// Markdown: `| a | b |`, then `|---|---:|` (the first column left-aligned, the
  /// others right-aligned), then one line per row.
  std::string markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace chargenav
