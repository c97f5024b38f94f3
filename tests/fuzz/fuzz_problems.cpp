// libFuzzer harness: the problem-file reader, CSV and YAML (the first byte chooses). Any input
// gets problem records or a refusal; accepted records have valid, distinct ids and finite poses.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include <fivebar/io/problem_file.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool csv = (data[0] & 1) == 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto r = fivebar::io::parse_problem_file(text, csv, "fuzz");
  if (!r.ok()) {
    if (r.error.message.empty()) std::abort();
    return 0;
  }
  std::set<std::string> ids;
  for (const fivebar::io::ProblemRecord& p : r.value) {
    std::string lower = p.id;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (p.id.empty() || p.id.size() > 200 || p.id[0] == '.' || !ids.insert(lower).second) std::abort();
    if (!p.start.allFinite() || !p.end.allFinite() || (!p.singular_auto && !p.singular.allFinite())) std::abort();
  }
  return 0;
}
