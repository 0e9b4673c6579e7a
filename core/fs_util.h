// File helpers: atomic writes (temporary file + rename) and whole-file reads.
#pragma once

#include <functional>
#include <string>

namespace sa {

// Writes `contents` to `path` through `path.tmp.<pid>.<n>` and a rename, so readers never see a
// half-written file; creates parent directories. Throws InputError naming the path.
void write_file_atomic(const std::string& path, const std::string& contents);

// Calls `write(tmp_path)` to produce the file, then renames it over `path`; removes the
// temporary file if `write` throws. For writers that need a file name (HDF5, torch::save).
void write_atomic_with(const std::string& path,
                       const std::function<void(const std::string&)>& write);

// The whole file; throws InputError naming the path when it cannot be read.
std::string read_file(const std::string& path);

// Asks the kernel to back [data, data + bytes) with transparent huge pages (Linux madvise; a
// no-op elsewhere or when refused), for large buffers about to be written for the first time:
// each 4 KiB page otherwise costs a fault (on this VM a 60 MB BVH's text and values spent 30% of
// `bvh info` faulting: 1.2 s -> 0.5 s).
void advise_huge_pages(void* data, size_t bytes);

// Hex SHA-256 of a byte string (provenance, caches).
std::string sha256_hex(const std::string& bytes);

}  // namespace sa
