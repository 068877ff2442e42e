// Shared by the libFuzzer targets: the readers take file names, so each input is written to a
// file in a per-process scratch folder (in /dev/shm where it exists) under a fixed name, and a
// scan the header describes is read through when it is small.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/slice_source.h"

namespace ctvdb::fuzz {

// The scratch folder, made once per process, with detached data files data.raw and volume.raw
// (64 bytes), input_1.nsidat (48 bytes),
// data.vol and input.vol (48 bytes) for headers that name one.
const std::string& scratchDir();
// Writes `size` bytes to scratchDir()/name and returns its path.
std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size);
// Reads every slice of a scan of at most `maxBytes` (larger ones only have their header checked).
void readAll(io::SliceSource& source, std::int64_t maxBytes = 1 << 22);

}  // namespace ctvdb::fuzz
