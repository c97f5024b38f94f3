// Number and field formatting of the library's text outputs (CSV and YAML), for code that writes
// files alongside them.
#pragma once

#include <string>
#include <string_view>

namespace fivebar::io {

// %.17g, independent of the C and C++ locales: doubles round-trip bit-exactly.
std::string g17(double x);
// g17, with the YAML 1.2 spellings .nan, .inf, -.inf for non-finite values.
std::string yaml_number(double x);
// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view s);

}  // namespace fivebar::io
