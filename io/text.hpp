// io-private: small text helpers shared by the readers and writers (and the batch runner).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <fivebar/io/numbers.hpp>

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


}  // namespace fivebar::io
