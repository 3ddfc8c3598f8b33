#include "geometry/stl.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace geometry {

namespace {

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kFacetBytes = 50;  // normal, 3 vertices (12 float32), attribute (uint16)

// Area-free facets: |(b − a) × (c − a)| tiny against the squared longest edge.
bool degenerate(const std::array<Vec3, 3>& t) {
  const double cross = (t[1] - t[0]).cross(t[2] - t[0]).norm();
  const double longest = std::max(
      {(t[1] - t[0]).squaredNorm(), (t[2] - t[1]).squaredNorm(), (t[0] - t[2]).squaredNorm()});
  return !(cross > 1e-12 * longest);
}

void add_facet(StlMesh& mesh, const std::array<Vec3, 3>& t) {
  if (degenerate(t)) {
    ++mesh.skipped_degenerate;
  } else {
    mesh.triangles.push_back(t);
  }
}

drumix::Error at_byte(const std::string& path, std::size_t offset, const std::string& message) {
  return drumix::Error(path, "byte " + std::to_string(offset) + ": " + message);
}

std::uint32_t read_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i) {
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  }
  return value;
}

// STL is little-endian IEEE float32 whatever the host.
float read_f32(const std::string& bytes, std::size_t at) {
  return std::bit_cast<float>(read_u32(bytes, at));
}

StlMesh read_binary(const std::string& path, const std::string& bytes, double scale) {
  StlMesh mesh;
  mesh.binary = true;
  const std::size_t n = read_u32(bytes, kHeaderBytes);
  mesh.triangles.reserve(n);
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t facet = kHeaderBytes + 4 + f * kFacetBytes;
    std::array<Vec3, 3> t;
    for (std::size_t k = 0; k < 3; ++k) {
      for (std::size_t i = 0; i < 3; ++i) {
        const std::size_t at = facet + 12 + 12 * k + 4 * i;
        const float x = read_f32(bytes, at);
        if (!std::isfinite(x)) {
          throw at_byte(path, at, "facet " + std::to_string(f) + " has a non-finite coordinate");
        }
        t[k][static_cast<int>(i)] = scale * static_cast<double>(x);
      }
    }
    add_facet(mesh, t);
  }
  return mesh;
}

struct Token {
  std::string_view text;
  std::size_t line;
};

// Whitespace-separated tokens of an ASCII STL with their line numbers.
class Tokens {
 public:
  Tokens(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }

  Token next(const char* expected) {
    if (at_end()) {
      throw drumix::Error::at_line(path_, line_,
                                   std::string("file ends early: expected ") + expected);
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return {text_.substr(start, pos_ - start), line_};
  }

  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  void expect(const char* keyword) {
    const Token t = next(keyword);
    if (!same_keyword(t.text, keyword)) {
      throw drumix::Error::at_line(
          path_, t.line,
          std::string("expected '") + keyword + "', got '" + std::string(t.text) + "'");
    }
  }

  double number(const char* what) {
    const Token t = next(what);
    double value = 0.0;
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    if (*first == '+') ++first;  // from_chars refuses a leading '+', which exporters write
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec != std::errc() || end != last || !std::isfinite(value)) {
      throw drumix::Error::at_line(
          path_, t.line,
          std::string("expected a number (") + what + "), got '" + std::string(t.text) + "'");
    }
    return value;
  }

  static bool same_keyword(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (std::tolower(static_cast<unsigned char>(a[i])) !=
          std::tolower(static_cast<unsigned char>(b[i]))) {
        return false;
      }
    }
    return true;
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

StlMesh read_ascii(const std::string& path, const std::string& text, double scale) {
  StlMesh mesh;
  Tokens tokens(path, text);
  tokens.expect("solid");
  tokens.skip_line();  // the solid's name
  for (;;) {
    const Token t = tokens.next("'facet' or 'endsolid'");
    if (Tokens::same_keyword(t.text, "endsolid")) {
      tokens.skip_line();
      if (tokens.at_end()) break;
      tokens.expect("solid");  // several solids in one file
      tokens.skip_line();
      continue;
    }
    if (!Tokens::same_keyword(t.text, "facet")) {
      throw drumix::Error::at_line(
          path, t.line, "expected 'facet' or 'endsolid', got '" + std::string(t.text) + "'");
    }
    tokens.expect("normal");
    for (int i = 0; i < 3; ++i) tokens.number("facet normal");
    tokens.expect("outer");
    tokens.expect("loop");
    std::array<Vec3, 3> facet;
    for (auto& vertex : facet) {
      tokens.expect("vertex");
      for (int i = 0; i < 3; ++i) vertex[i] = scale * tokens.number("vertex coordinate");
    }
    tokens.expect("endloop");
    tokens.expect("endfacet");
    add_facet(mesh, facet);
  }
  return mesh;
}

}  // namespace

StlMesh read_stl(const std::string& path, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw drumix::Error(path,
                        "STL scale must be finite and positive, got " + std::to_string(scale));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw drumix::Error(path, "cannot open STL file");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw drumix::Error(path, "cannot read STL file");

  if (bytes.size() >= kHeaderBytes + 4) {
    const std::size_t n = read_u32(bytes, kHeaderBytes);
    if (bytes.size() == kHeaderBytes + 4 + kFacetBytes * n) return read_binary(path, bytes, scale);
  }
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  // A binary file whose header starts with "solid" still holds NUL bytes (the facet count).
  const bool ascii = first != std::string::npos && bytes.size() >= first + 5 &&
                     Tokens::same_keyword(std::string_view(bytes).substr(first, 5), "solid") &&
                     bytes.find('\0') == std::string::npos;
  if (ascii) return read_ascii(path, bytes, scale);
  if (bytes.size() < kHeaderBytes + 4) {
    throw at_byte(path, bytes.size(),
                  "truncated binary STL: " + std::to_string(bytes.size()) +
                      " bytes, shorter than the 84-byte header");
  }
  const std::size_t n = read_u32(bytes, kHeaderBytes);
  const std::size_t complete = (bytes.size() - kHeaderBytes - 4) / kFacetBytes;
  throw at_byte(path, kHeaderBytes + 4 + complete * kFacetBytes,
                "truncated binary STL: header announces " + std::to_string(n) + " facets (" +
                    std::to_string(kHeaderBytes + 4 + kFacetBytes * n) + " bytes), file has " +
                    std::to_string(bytes.size()) + " bytes");
}

}  // namespace geometry
