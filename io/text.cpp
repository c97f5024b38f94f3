#include "io/text.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/file_error.hpp"

namespace fivebar::io {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else out += c;
  }
  return out;
}

std::string show(std::string_view s) {
  std::string t = printable(s.substr(0, 40));
  if (s.size() > 40) t += "...";
  return "'" + t + "'";
}


Parse parse_number(std::string_view s, double& out) {
  s = trim(s);
  std::string_view body = s;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  if (body.empty() || body[0] == '+' || body[0] == '-') return Parse::bad;
  // The names of infinity and NaN, in any case (checked without a copy: this runs per number).
  const auto is = [&](std::string_view name) {
    if (body.size() != name.size()) return false;
    for (size_t i = 0; i < name.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(body[i])) != name[i]) return false;
    return true;
  };
  if (is(".inf") || is("inf") || is("infinity")) {
    out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return Parse::ok;
  }
  if (is(".nan") || is("nan")) {
    out = std::numeric_limits<double>::quiet_NaN();
    return Parse::ok;
  }
  double x = 0.0;
  const char* end = body.data() + body.size();
  const auto [ptr, ec] = std::from_chars(body.data(), end, x, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return Parse::out_of_range;
  if (ec != std::errc() || ptr != end) return Parse::bad;
  out = negative ? -x : x;
  return Parse::ok;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

bool blank(std::string_view s) { return trim(s).empty(); }

namespace {
struct NonText {
  bool bad[256] = {};
  constexpr NonText() {
    for (int c = 0; c < 0x20; ++c) bad[c] = c != '\t' && c != '\n' && c != '\r';
    bad[0x7f] = true;
  }
};
constexpr NonText kNonText;

[[noreturn]] void refuse_non_text(const std::string& path, std::string_view text, size_t at) {
  const size_t line_start = at == 0 ? 0 : text.rfind('\n', at - 1) + 1;  // npos + 1 == 0
  const size_t line = 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(line_start), '\n'));
  const unsigned char c = static_cast<unsigned char>(text[at]);
  char what[40];
  if (c == 0) std::snprintf(what, sizeof what, "NUL byte");
  else std::snprintf(what, sizeof what, "control character \\x%02x", c);
  throw FileError(IoFailure::syntax_error, "",
                  path + ":" + std::to_string(line) + ": " + what + " (column " + std::to_string(at - line_start + 1) +
                      "); not a text file");
}
}  // namespace

size_t find_non_text(std::string_view s) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(s.data());
  for (size_t i = 0; i < s.size(); ++i)
    if (kNonText.bad[p[i]]) return i;
  return std::string_view::npos;
}

void check_text(const std::string& path, std::string_view text) {
  if (const size_t at = find_non_text(text); at != std::string_view::npos) refuse_non_text(path, text, at);
}

std::string size_text(double bytes) {
  const double unit = bytes >= 1 << 30 ? 1 << 30 : bytes >= 1 << 20 ? 1 << 20 : 1 << 10;
  char buf[48];
  std::snprintf(buf, sizeof buf, unit == 1 << 10 ? "%.0f %s" : "%.1f %s", bytes / unit,
                unit == 1 << 30 ? "GiB" : unit == 1 << 20 ? "MiB" : "KiB");
  return buf;
}

std::string read_text_file(const std::string& path, const char* what, size_t max_bytes, const std::string& hint) {
  auto fail = [&](IoFailure kind, const std::string& reason) { throw FileError(kind, "", path + ": " + reason); };
  const std::string limit = "the " + size_text(static_cast<double>(max_bytes)) + " " + what + " may be" + hint;
  // Sizes that print alike ("1.0 GiB, more than the 1.0 GiB") are given in bytes too.
  auto size_of = [&](double bytes) {
    const std::string s = size_text(bytes);
    return s != size_text(static_cast<double>(max_bytes)) ? s
                                                          : s + " (" + std::to_string(static_cast<unsigned long long>(bytes)) +
                                                                " bytes, the cap " + std::to_string(max_bytes) + ")";
  };
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);  // follows links
  if (std::filesystem::is_directory(st)) fail(IoFailure::cannot_open, std::string("is a directory, not ") + what);
  const bool regular = std::filesystem::is_regular_file(st);
  size_t expected = 0;
  if (regular) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes) fail(IoFailure::invalid, "is " + size_of(static_cast<double>(size)) + ", more than " + limit);
    if (!ec) expected = static_cast<size_t>(size);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(IoFailure::cannot_open, std::string("cannot open file: ") + std::strerror(errno));
  // In pieces, at most max_bytes + 1 in all: a FIFO or a device (/dev/zero) may never end.
  // Reserved once (a stream for its cap: address space, resident only as it fills), so that the
  // string never grows by copying, which would double the peak memory.
  std::string text;
  text.reserve(regular ? expected + 1 : max_bytes + 1);
  constexpr size_t kPiece = size_t{1} << 20;
  while (text.size() <= max_bytes) {
    const size_t at = text.size();
    // A regular file: its size + 1 (which finds a file that grew), not a whole piece, so that a small
    // file touches no more memory than it needs (page faults are most of a tool's start-up).
    const size_t room = regular && at <= expected ? expected + 1 - at : kPiece;
    const size_t want = std::min({kPiece, room, max_bytes + 1 - at});
    text.resize(at + want);
    in.read(text.data() + at, static_cast<std::streamsize>(want));
    text.resize(at + static_cast<size_t>(in.gcount()));
    if (const size_t bad = find_non_text(std::string_view(text).substr(at)); bad != std::string_view::npos)
      refuse_non_text(path, text, at + bad);
    if (!in) break;
  }
  if (in.bad()) fail(IoFailure::cannot_open, std::string("cannot read file: ") + std::strerror(errno));
  if (text.size() > max_bytes)
    fail(IoFailure::invalid, regular ? "grew past " + limit + " while it was read"
                                     : "holds more than " + limit + " (not a regular file: read up to the limit)");
  if (!regular) text.shrink_to_fit();
  return text;
}
std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

namespace {
// 17 significant digits of |x| = m 2^e exactly: N = round-half-even(m 2^e 10^p) with p = 16 - k,
// k = floor(log10 |x|) (estimated from e, then corrected), in 128-bit integers. Covers 1e-6 ≤ |x| < 2^52 (10^p ≤ 10^22, m 10^p <
// 2^127); false elsewhere (zero, tiny, huge, non-finite), where std::to_chars does it.
bool digits17(double x, unsigned long long& n, int& k) {
  __extension__ typedef unsigned __int128 u128;  // GCC and Clang
  static constexpr unsigned long long kPow10[] = {1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL,
      10000000ULL, 100000000ULL, 1000000000ULL, 10000000000ULL, 100000000000ULL, 1000000000000ULL,
      10000000000000ULL, 100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL, 100000000000000000ULL,
      1000000000000000000ULL, 10000000000000000000ULL};
  const double a = std::abs(x);
  if (!(a >= 1e-6 && a < 4503599627370496.0)) return false;
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>(bits >> 52) - 1075;              // a = m 2^e2, normal here
  const u128 m = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int shift = -e2;                                            // 1 ≤ shift ≤ 72
  k = ((e2 + 52) * 78913) >> 18;  // floor(log10 2^(e2 + 52)) (78913 / 2^18 ≈ log10 2): k or k - 1
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int p = 16 - k;
    if (p < 0 || p > 22) return false;
    const u128 pow = p <= 19 ? u128(kPow10[p]) : u128(kPow10[19]) * kPow10[p - 19];
    const u128 num = m * pow;
    u128 q = num >> shift;
    if (q >= u128(kPow10[17])) { ++k; continue; }
    if (q < u128(kPow10[16])) { --k; continue; }
    const u128 r = num - (q << shift), half = u128(1) << (shift - 1);
    if (r > half || (r == half && (q & 1) != 0)) ++q;
    if (q == u128(kPow10[17])) q = kPow10[16], ++k;  // 99..9.5 rounds up to 10^17
    n = static_cast<unsigned long long>(q);
    return true;
  }
  return false;
}
}  // namespace

char* g17_to(char* first, double x) {
  unsigned long long n = 0;
  int k = 0;
  if (!digits17(x, n, k)) return std::to_chars(first, first + 32, x, std::chars_format::general, 17).ptr;
  // %g with precision 17 (C11 7.21.6.1): exponent k; fixed notation for -4 ≤ k < 17, else
  // scientific; trailing zeros and a bare point removed.
  // The digits two at a time from a table, in 32-bit arithmetic (d[0] alone, then 8 pairs).
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char d[17];
  std::uint32_t hi = static_cast<std::uint32_t>(n / 100000000ULL), lo = static_cast<std::uint32_t>(n % 100000000ULL);
  for (int i = 15; i >= 9; i -= 2, lo /= 100) std::memcpy(d + i, kPairs + 2 * (lo % 100), 2);
  for (int i = 7; i >= 1; i -= 2, hi /= 100) std::memcpy(d + i, kPairs + 2 * (hi % 100), 2);
  d[0] = static_cast<char>('0' + hi);  // n < 10^17: one digit left
  int last = 16;
  while (last > 0 && d[last] == '0') --last;
  char* o = first;
  if (x < 0) *o++ = '-';
  auto copy = [&o, &d](int from, int to) {  // d[from..to]
    std::memcpy(o, d + from, static_cast<size_t>(to - from + 1));
    o += to - from + 1;
  };
  if (k < -4) {
    *o++ = d[0];
    if (last > 0) *o++ = '.', copy(1, last);
    *o++ = 'e';
    *o++ = '-';
    *o++ = static_cast<char>('0' + (-k) / 10);
    *o++ = static_cast<char>('0' + (-k) % 10);
  } else if (k < 0) {
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -k - 1; ++i) *o++ = '0';
    copy(0, last);
  } else {
    copy(0, k);
    if (last > k) *o++ = '.', copy(k + 1, last);
  }
  return o;
}

std::string g17(double x) {
  char buf[32];
  return std::string(buf, g17_to(buf, x));
}

std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return g17(x);
}

}  // namespace fivebar::io
