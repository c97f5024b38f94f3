// io-private: the readers throw FileError internally; the public functions return it as a
// Result<T, IoFailure> (the library API does not throw).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

#include <fivebar/io/error.hpp>
#include <fivebar/model/result.hpp>

#include "io/text.hpp"

namespace fivebar::io {

struct FileError : std::runtime_error {
  FileError(IoFailure k, std::string key_, const std::string& message)
      : std::runtime_error(message), kind(k), key(std::move(key_)) {}
  IoFailure kind;
  std::string key;  // the key or column at fault, or empty
};

// Runs a reader, turning a FileError into the failure of the Result; the message is made one
// printable line (a path or a value may hold control characters; README "Bad input").
template <class T, class F>
Result<T, IoFailure> catching(F&& read) {
  try {
    return Result<T, IoFailure>::success(read());
  } catch (const FileError& e) {
    return Result<T, IoFailure>::failure(e.kind, printable(e.key), printable(e.what()));
  }
}

}  // namespace fivebar::io
