// Number reading and formatting of the library's text files (CSV and YAML), for code that reads
// or writes values alongside them (the command-line tools read their numbers the same way).
#pragma once

#include <string>
#include <string_view>

namespace fivebar::io {

enum class Parse { ok, bad, out_of_range };
// A decimal number, optionally signed, spaces and tabs around it ignored; "nan", "inf", "infinity"
// and YAML's ".inf", ".nan" (any case, signed) parse to the non-finite values, which the caller
// rejects or accepts. Hexadecimal, digit separators and trailing characters are bad.
Parse parse_number(std::string_view s, double& out);

// %.17g, independent of the C and C++ locales: doubles round-trip bit-exactly.
std::string g17(double x);
// The same characters written at `first` (at least 32 bytes), returning the end; what the
// trajectory writers call per value (std::to_chars with a precision takes ~190 ns a number).
char* g17_to(char* first, double x);
// g17, with the YAML 1.2 spellings .nan, .inf, -.inf for non-finite values.
std::string yaml_number(double x);
// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view s);
// `s` with control characters escaped (\n, \r, \t, \x1b): a message stays one printable line
// (README "Bad input").
std::string printable(std::string_view s);

}  // namespace fivebar::io
