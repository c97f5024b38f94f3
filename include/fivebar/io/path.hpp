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

}  // namespace fivebar::io
