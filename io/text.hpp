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

// Fields of a CSV line split at every comma (no quoting).
std::vector<std::string_view> split(std::string_view line);


}  // namespace fivebar::io
