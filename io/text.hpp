// io-private: small text helpers shared by the readers and writers (and the batch runner).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace fivebar::io {

// Without leading and trailing spaces and tabs.
std::string_view trim(std::string_view s);
bool blank(std::string_view s);
// The text as written, quoted and shortened, for messages.
std::string show(std::string_view s);

enum class Parse { ok, bad, out_of_range };
// A decimal number, optionally signed; "nan", "inf", "infinity" and YAML's ".inf", ".nan"
// (any case, signed) parse to the non-finite values, which the caller rejects or accepts.
Parse parse_number(std::string_view s, double& out);
// Fields of a CSV line split at every comma (no quoting).
std::vector<std::string_view> split(std::string_view line);
// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view s);
// %.17g, independent of the C and C++ locales: doubles round-trip bit-exactly.
std::string g17(double x);
// g17, with the YAML 1.2 spellings .nan, .inf, -.inf for non-finite values.
std::string yaml_number(double x);

}  // namespace fivebar::io
