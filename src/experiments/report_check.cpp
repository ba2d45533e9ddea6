/// Report drift checks (include/chargenav/experiments/report_check.hpp).
#include "chargenav/experiments/report_check.hpp"

#include <map>
#include <sstream>

namespace chargenav {

namespace {

constexpr const char* kMarker = "<!-- drift-check:";

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_row(const std::string& line) {
  std::string t = trim(line);
  if (!t.empty() && t.front() == '|') t.erase(0, 1);
  if (!t.empty() && t.back() == '|') t.pop_back();
  std::vector<std::string> cells;
  std::string cur;
  for (char c : t) {
    if (c == '|') {
      cells.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(trim(cur));
  return cells;
}

bool is_table_line(const std::string& line) {
  const std::string t = trim(line);
  return !t.empty() && t.front() == '|';
}

bool is_separator(const std::string& line) {
  const std::string t = trim(line);
  if (t.size() < 3 || t.front() != '|') return false;
  return t.find_first_not_of("|-: ") == std::string::npos;
}

std::vector<std::string> marker_columns(const std::string& line) {
  std::string t = trim(line);
  t = t.substr(std::string(kMarker).size());
  const auto end = t.rfind("-->");
  if (end != std::string::npos) t = t.substr(0, end);
  std::vector<std::string> cols;
  std::string cur;
  for (char c : t + "|") {
    if (c == '|') {
      if (!trim(cur).empty()) cols.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  return cols;
}

std::vector<std::string> lines_of(const std::string& md) {
  std::vector<std::string> out;
  std::istringstream in(md);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string heading_text(const std::string& line) {
  std::size_t i = 0;
  while (i < line.size() && line[i] == '#') ++i;
  return trim(line.substr(i));
}

}  // namespace

std::vector<std::string> markdown_headings(const std::string& md) {
  std::vector<std::string> out;
  for (const std::string& l : lines_of(md))
    if (!l.empty() && l.front() == '#') out.push_back(heading_text(l));
  return out;
}

std::string drift_marker(const std::vector<std::string>& columns) {
  std::string s = kMarker;
  for (std::size_t i = 0; i < columns.size(); ++i) s += (i ? " | " : " ") + columns[i];
  return s + " -->";
}

std::vector<MarkdownTable> parse_markdown_tables(const std::string& md) {
  const std::vector<std::string> lines = lines_of(md);
  std::vector<MarkdownTable> out;
  std::string heading;
  std::map<std::string, int> per_heading;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.empty() && l.front() == '#') {
      heading = heading_text(l);
      continue;
    }
    if (!is_table_line(l) || i + 1 >= lines.size() || !is_separator(lines[i + 1])) continue;
    MarkdownTable t;
    t.heading = heading;
    t.line = static_cast<int>(i) + 1;
    t.ordinal = per_heading[heading]++;
    t.header = split_row(l);
    // The marker may stand on the line right above the table (blank lines allowed).
    for (std::size_t k = i; k-- > 0;) {
      const std::string p = trim(lines[k]);
      if (p.empty()) continue;
      if (p.rfind(kMarker, 0) == 0) {
        t.marked = true;
        t.checked_columns = marker_columns(p);
      }
      break;
    }
    std::size_t j = i + 2;
    for (; j < lines.size() && is_table_line(lines[j]); ++j) t.rows.push_back(split_row(lines[j]));
    i = j - 1;
    out.push_back(std::move(t));
  }
  return out;
}

ReportDrift compare_reports(const std::string& committed, const std::string& fresh) {
  ReportDrift d;
  const std::vector<MarkdownTable> a = parse_markdown_tables(committed);
  const std::vector<MarkdownTable> b = parse_markdown_tables(fresh);
  auto keyed = [](const MarkdownTable& t) {
    std::map<std::string, const std::vector<std::string>*> rows;
    std::map<std::string, int> seen;
    for (const auto& r : t.rows) {
      const std::string first = r.empty() ? "" : r[0];
      const int k = seen[first]++;
      rows[k == 0 ? first : first + " #" + std::to_string(k)] = &r;
    }
    return rows;
  };
  for (const MarkdownTable& ta : a) {
    if (!ta.marked) continue;
    const std::string where = "table '" + ta.heading + "' #" + std::to_string(ta.ordinal) + " (line " +
                              std::to_string(ta.line) + ")";
    const MarkdownTable* tb = nullptr;
    for (const MarkdownTable& t : b)
      if (t.heading == ta.heading && t.ordinal == ta.ordinal) tb = &t;
    if (!tb) {
      d.differences.push_back(where + ": missing from the fresh report");
      continue;
    }
    ++d.tables;
    const auto ra = keyed(ta), rb = keyed(*tb);
    for (const auto& [key, row] : rb)
      if (ra.find(key) == ra.end())
        d.differences.push_back(where + ": row '" + key + "' of the fresh report is missing from the committed one");
    for (const std::string& col : ta.checked_columns) {
      auto index = [&](const MarkdownTable& t) -> int {
        for (std::size_t c = 0; c < t.header.size(); ++c)
          if (t.header[c] == col) return static_cast<int>(c);
        return -1;
      };
      const int ca = index(ta), cb = index(*tb);
      if (ca < 0 || cb < 0) {
        d.differences.push_back(where + ": column '" + col + "' missing from the " +
                                (ca < 0 ? "committed" : "fresh") + " report");
        continue;
      }
      for (const auto& [key, row] : ra) {
        const auto it = rb.find(key);
        if (it == rb.end()) {
          if (&col == &ta.checked_columns.front())
            d.differences.push_back(where + ": row '" + key + "' missing from the fresh report");
          continue;
        }
        const std::string va = static_cast<std::size_t>(ca) < row->size() ? (*row)[static_cast<std::size_t>(ca)] : "";
        const std::string vb =
            static_cast<std::size_t>(cb) < it->second->size() ? (*it->second)[static_cast<std::size_t>(cb)] : "";
        ++d.values;
        if (va != vb)
          d.differences.push_back(where + ", row '" + key + "', column '" + col + "': committed '" + va +
                                  "', fresh '" + vb + "'");
      }
    }
  }
  return d;
}

}  // namespace chargenav
