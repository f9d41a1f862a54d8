#pragma once
// The fuzz targets of beltlab's HDF5 readers: the fuzzer's bytes as a file image given to a
// reader, which must give its content or throw InputError; anything else (a crash, another
// exception, a sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"

namespace beltlab::fuzz {

/// read(image) on the bytes; an InputError is the reader's refusal. libFuzzer's return value: 0.
template <class Read>
int read_image(const uint8_t* data, size_t size, const Read& read) {
  const std::string image(reinterpret_cast<const char*>(data), size);
  try {
    read(image);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace beltlab::fuzz
