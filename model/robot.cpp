#include <fivebar/model/robot.hpp>

#include <charconv>

namespace fivebar {
namespace {
std::string shortest(double x) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}
}  // namespace

std::string outside(const Range& r, double x) {
  if (r.contains(x)) return "";
  if (r.lo_open && !(x > r.lo)) return "must be > " + shortest(r.lo);
  if (!(x >= r.lo)) return "must be >= " + shortest(r.lo);
  return "must be at most " + shortest(r.hi);
}

}  // namespace fivebar
