#include "chargenav/core/table.hpp"

#include <algorithm>
#include <sstream>

namespace chargenav {

std::string Table::str() const {
  std::vector<std::size_t> w(header_.size(), 0);
  for (std::size_t i = 0; i < header_.size(); ++i) w[i] = header_[i].size();
  for (const auto& r : rows_)
    for (std::size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], r[i].size());
  std::ostringstream s;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string c = i < r.size() ? r[i] : "";
      if (i == 0) {
        s << c << std::string(w[i] - c.size(), ' ');
      } else {
        s << "  " << std::string(w[i] - c.size(), ' ') << c;
      }
    }
    s << "\n";
  };
  line(header_);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  s << std::string(total >= 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : rows_) line(r);
  return s.str();
}

std::string Table::markdown() const {
  std::ostringstream s;
  s << "|";
  for (const auto& h : header_) s << " " << h << " |";
  s << "\n|";
  for (std::size_t i = 0; i < header_.size(); ++i) s << (i == 0 ? "---|" : "---:|");
  s << "\n";
  for (const auto& r : rows_) {
    s << "|";
    for (const auto& c : r) s << " " << c << " |";
    s << "\n";
  }
  return s.str();
}

}  // namespace chargenav
