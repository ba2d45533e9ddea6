/// NumPy .npy arrays (BARN grids and paths). Format: numpy.lib.format,
/// "A Simple File Format for NumPy Arrays" (NEP 1): magic "\x93NUMPY", major and
/// minor version bytes, header length (uint16 LE for v1.0 at bytes 8-9, uint32 LE
/// for v2.0/v3.0 at bytes 8-11), an ASCII (v3: UTF-8) Python dict literal with
/// 'descr', 'fortran_order', 'shape', padded with spaces and '\n', then the raw data.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "chargenav/core/error.hpp"
#include "chargenav/grid/map_io.hpp"
#include "io_detail.hpp"

namespace chargenav {
namespace {

std::string shape_text(const std::vector<long long>& s) {
  std::string t = "(";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + (s.size() == 1 ? ",)" : ")");
}

/// A parsed array header plus a view of its data bytes.
struct NpyArray {
  char byte_order = '<';  ///< '<' little, '>' big, '|' not applicable
  char kind = 'i';        ///< 'i' signed, 'u' unsigned, 'b' bool
  int itemsize = 8;
  bool fortran = false;
  std::vector<long long> shape;
  std::string_view data;

  std::size_t count() const {
    std::size_t n = 1;
    for (long long s : shape) n *= static_cast<std::size_t>(s);
    return n;
  }
  /// True when element k (flat, storage order) is nonzero.
  bool nonzero(std::size_t k) const {
    const char* p = data.data() + k * static_cast<std::size_t>(itemsize);
    for (int b = 0; b < itemsize; ++b)
      if (p[b] != 0) return true;
    return false;
  }
  /// Element k (flat, storage order) as a signed 64-bit value; sets `ok` false for
  /// an unsigned value above INT64_MAX.
  long long value(std::size_t k, bool& ok) const {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data() + k * static_cast<std::size_t>(itemsize));
    std::uint64_t u = 0;
    for (int b = 0; b < itemsize; ++b) {
      const int idx = byte_order == '>' ? b : itemsize - 1 - b;  // most significant first
      u = (u << 8) | p[idx];
    }
    if (kind == 'i' && itemsize < 8) {  // sign-extend
      const std::uint64_t sign = std::uint64_t{1} << (8 * itemsize - 1);
      if (u & sign) u |= ~((sign << 1) - 1);
    }
    if (kind == 'u' && u > static_cast<std::uint64_t>(INT64_MAX)) ok = false;
    return static_cast<long long>(u);
  }
  /// Flat storage index of element (r, c) of a 2-D array.
  std::size_t index2(long long r, long long c) const {
    return static_cast<std::size_t>(fortran ? c * shape[0] + r : r * shape[1] + c);
  }
};

/// Minimal parser for the header's Python dict literal.
class HeaderParser {
 public:
  HeaderParser(std::string_view h, const std::string& path, std::size_t max_elements)
      : h_(h), path_(path), max_elements_(max_elements) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError(path_, 0,
                     "bad NPY header: " + what + " at character " + std::to_string(pos_ + 1) +
                         " of the header '" + std::string(detail::trim(h_)) + "'");
  }
  void skip() {
    while (pos_ < h_.size() && (h_[pos_] == ' ' || h_[pos_] == '\t' || h_[pos_] == '\n' || h_[pos_] == '\r'))
      ++pos_;
  }
  bool peek(char c) {
    skip();
    return pos_ < h_.size() && h_[pos_] == c;
  }
  void expect(char c, const char* what) {
    if (!peek(c)) fail(std::string("expected ") + what);
    ++pos_;
  }
  std::string string_literal() {
    skip();
    if (pos_ >= h_.size() || (h_[pos_] != '\'' && h_[pos_] != '"')) fail("expected a quoted string");
    const char q = h_[pos_++];
    const std::size_t b = pos_;
    while (pos_ < h_.size() && h_[pos_] != q) ++pos_;
    if (pos_ >= h_.size()) fail("unterminated string");
    return std::string(h_.substr(b, pos_++ - b));
  }
  bool boolean() {
    skip();
    if (h_.substr(pos_, 4) == "True") { pos_ += 4; return true; }
    if (h_.substr(pos_, 5) == "False") { pos_ += 5; return false; }
    fail("expected True or False");
  }
  std::vector<long long> tuple() {
    expect('(', "'(' starting the shape tuple");
    std::vector<long long> out;
    while (!peek(')')) {
      skip();
      const std::size_t b = pos_;
      while (pos_ < h_.size() && h_[pos_] >= '0' && h_[pos_] <= '9') ++pos_;
      if (pos_ == b) fail("expected a non-negative integer in the shape tuple");
      const auto v = detail::parse_int(h_.substr(b, pos_ - b));
      if (!v || static_cast<unsigned long long>(*v) > max_elements_) {
        throw ParseError(path_, 0,
                         "NPY header field 'shape': dimension " + std::string(h_.substr(b, pos_ - b)) +
                             " is larger than the limit of " + std::to_string(max_elements_) +
                             " elements (MapLoadOptions::max_cells)");
      }
      out.push_back(*v);
      if (peek(',')) ++pos_;
      else if (!peek(')')) fail("expected ',' or ')' in the shape tuple");
    }
    ++pos_;
    return out;
  }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view h_;
  const std::string& path_;
  std::size_t max_elements_;
  std::size_t pos_ = 0;
};

void parse_descr(NpyArray& a, const std::string& d, const std::string& path) {
  const auto bad = [&] {
    throw ParseError(path, 0,
                     "unsupported NPY dtype '" + d +
                         "'; expected an integer or bool dtype such as '<i8', '<i4', '|u1', '|b1'");
  };
  if (d.size() < 3) bad();
  const char order = d[0], kind = d[1];
  if (order != '<' && order != '>' && order != '|' && order != '=') bad();
  if (kind != 'i' && kind != 'u' && kind != 'b') bad();
  const auto size = detail::parse_int(std::string_view(d).substr(2));
  if (!size || (*size != 1 && *size != 2 && *size != 4 && *size != 8)) bad();
  if (kind == 'b' && *size != 1) bad();
  if (order == '|' && *size != 1) bad();
  a.byte_order = order == '>' ? '>' : '<';  // '=' is native: little-endian on supported hosts
  a.kind = kind;
  a.itemsize = static_cast<int>(*size);
}

/// Reads and validates an NPY file; `bytes` must outlive the result.
NpyArray parse_npy(const std::string& bytes, const std::string& path, std::size_t max_elements) {
  // 1. Magic and version.
  if (bytes.empty()) throw ParseError(path, 0, "empty file; expected an NPY array (magic \\x93NUMPY)");
  if (bytes.size() < 6 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) {
    throw ParseError(path, 0, "bad NPY magic: the file does not start with \\x93NUMPY");
  }
  if (bytes.size() < 10) throw ParseError(path, 0, "bad NPY header: file too short for the version and header length");
  const auto u8 = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
  const std::uint32_t major = u8(6), minor = u8(7);
  std::size_t header_len = 0, header_start = 0;
  if (major == 1) {
    header_len = u8(8) | (u8(9) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw ParseError(path, 0, "bad NPY header: file too short for a v2 header length");
    header_len = u8(8) | (u8(9) << 8) | (u8(10) << 16) | (u8(11) << 24);
    header_start = 12;
  } else {
    throw ParseError(path, 0,
                     "unsupported NPY version " + std::to_string(major) + "." + std::to_string(minor) +
                         "; expected 1.0, 2.0 or 3.0");
  }
  if (header_len > bytes.size() - header_start) {
    throw ParseError(path, 0,
                     "bad NPY header: header length " + std::to_string(header_len) + " runs past the end of the " +
                         std::to_string(bytes.size()) + "-byte file");
  }
  // 2. The dict.
  NpyArray a;
  const std::string_view h(bytes.data() + header_start, header_len);
  HeaderParser hp(h, path, max_elements);
  bool have_descr = false, have_order = false, have_shape = false;
  hp.expect('{', "'{' opening the header dict");
  while (!hp.peek('}')) {
    const std::string key = hp.string_literal();
    hp.expect(':', "':' after a key");
    if (key == "descr") {
      if (!hp.peek('\'') && !hp.peek('"')) hp.fail("'descr' must be a dtype string (structured dtypes are not supported)");
      parse_descr(a, hp.string_literal(), path);
      have_descr = true;
    } else if (key == "fortran_order") {
      a.fortran = hp.boolean();
      have_order = true;
    } else if (key == "shape") {
      a.shape = hp.tuple();
      have_shape = true;
    } else {
      hp.fail("unexpected key '" + key + "'");
    }
    if (hp.peek(',')) hp.expect(',', "','");
    else if (!hp.peek('}')) hp.fail("expected ',' or '}'");
  }
  if (!have_descr || !have_order || !have_shape) {
    throw ParseError(path, 0,
                     std::string("bad NPY header: missing key '") +
                         (!have_descr ? "descr" : !have_order ? "fortran_order" : "shape") + "'");
  }
  // 3. Data size.
  std::size_t n = 1;
  for (long long s : a.shape) {
    const auto d = static_cast<std::size_t>(s);
    if (d != 0 && n > max_elements / d) {
      throw ParseError(path, 0,
                       "NPY header field 'shape' " + shape_text(a.shape) + " has more than the limit of " +
                           std::to_string(max_elements) + " elements (MapLoadOptions::max_cells)");
    }
    n *= d;
  }
  if (n > SIZE_MAX / static_cast<std::size_t>(a.itemsize)) {
    throw ParseError(path, 0, "NPY header field 'shape' " + shape_text(a.shape) + ": the data size overflows");
  }
  const std::size_t data_start = header_start + header_len;
  const std::size_t need = static_cast<std::size_t>(n) * static_cast<std::size_t>(a.itemsize);
  const std::size_t have = bytes.size() - data_start;
  if (have < need) {
    throw ParseError(path, 0,
                     "truncated NPY data: expected " + std::to_string(need) + " bytes after the header, found " +
                         std::to_string(have));
  }
  if (have > need) {
    throw ParseError(path, 0,
                     "NPY file has " + std::to_string(have - need) + " bytes after the " + std::to_string(need) +
                         " bytes of array data");
  }
  a.data = std::string_view(bytes.data() + data_start, need);
  return a;
}

}  // namespace

LoadedMap load_npy_grid(const std::string& path, const MapLoadOptions& opt) {
  const std::string bytes = detail::read_file_bytes(path, opt.max_file_bytes);
  const NpyArray a = parse_npy(bytes, path, opt.max_cells);
  if (a.shape.size() != 2) {
    throw ParseError(path, 0, "NPY grid must be 2-D (rows, cols), got shape " + shape_text(a.shape));
  }
  const long long H = a.shape[0], W = a.shape[1];
  if (H == 0 || W == 0) throw ParseError(path, 0, "NPY grid has zero size: shape " + shape_text(a.shape));
  if (!(opt.npy_resolution_m > 0.0)) {
    throw InvalidInput("MapLoadOptions::npy_resolution_m must be positive");
  }
  detail::check_map_cells(path, 0, "NPY header field 'shape' (rows, cols)", W, H, opt.max_cells);
  GridMap grid(static_cast<int>(W), static_cast<int>(H), opt.npy_resolution_m, {0.0, 0.0});
  for (long long r = 0; r < H; ++r)
    for (long long c = 0; c < W; ++c)
      if (a.nonzero(a.index2(r, c)))
        grid.set_blocked({static_cast<int>(c), static_cast<int>(H - 1 - r)});  // NB: row 0 = top
  return LoadedMap{std::move(grid), std::nullopt, std::nullopt, path, {}, {}};
}

std::vector<Cell> load_barn_path(const std::string& path, int grid_height, const MapLoadOptions& opt) {
  if (grid_height <= 0) throw InvalidInput("load_barn_path: grid_height must be positive");
  const std::string bytes = detail::read_file_bytes(path, opt.max_file_bytes);
  const NpyArray a = parse_npy(bytes, path, opt.max_cells);
  if (a.shape.size() != 2 || a.shape[1] != 2) {
    throw ParseError(path, 0, "BARN path must have shape (N, 2) of (row, col), got " + shape_text(a.shape));
  }
  if (a.kind == 'b') throw ParseError(path, 0, "BARN path must have an integer dtype, got bool");
  std::vector<Cell> out;
  out.reserve(static_cast<std::size_t>(a.shape[0]));
  for (long long i = 0; i < a.shape[0]; ++i) {
    bool ok = true;
    const long long row = a.value(a.index2(i, 0), ok);
    const long long col = a.value(a.index2(i, 1), ok);
    if (!ok || row < 0 || row >= grid_height || col < 0 || col > (1LL << 30)) {
      throw ParseError(path, 0,
                       "path point " + std::to_string(i) + " (row " + std::to_string(row) + ", col " +
                           std::to_string(col) + ") is outside a grid of height " + std::to_string(grid_height));
    }
    const Cell c{static_cast<int>(col), grid_height - 1 - static_cast<int>(row)};
    if (out.empty() || !(out.back() == c)) out.push_back(c);
  }
  return out;
}

}  // namespace chargenav
