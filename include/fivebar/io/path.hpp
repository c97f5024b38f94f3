// File-name rules shared by every reader and writer.
#pragma once

#include <string>

namespace fivebar::io {

// The extension of the file name, lower-cased, with its dot (".csv"); "" when the name has none
// (a dot in a directory name does not count). Every format is chosen by this, in any case.
std::string extension_of(const std::string& path);

// True when both name the same existing file (the same device and inode: links and other spellings
// of one file count), so that no output is ever written over an input.
bool same_file(const std::string& a, const std::string& b);

// How a file that another file refers to is recorded there (README "Trajectory metadata"): a path
// given as absolute stays absolute; a relative one is made relative to the directory of `recorded_in`
// (so that the pair can move together), or absolute when `recorded_in` is "-" (standard output).
std::string recorded_path(const std::string& file, const std::string& recorded_in);
// The file a recorded path names: relative paths are read from the directory of `recorded_in`.
std::string resolve_recorded_path(const std::string& recorded, const std::string& recorded_in);

}  // namespace fivebar::io
