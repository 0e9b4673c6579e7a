#include "core/fs_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "tests/test_utils.h"

namespace sa {
namespace {

TEST(FsUtil, AtomicWriteCreatesDirectoriesAndReplaces) {
  test::TempDir dir;
  std::string path = dir / "a/b/file.txt";
  write_file_atomic(path, "one");
  EXPECT_EQ(read_file(path), "one");
  write_file_atomic(path, "two");
  EXPECT_EQ(read_file(path), "two");
}

TEST(FsUtil, FailedWriterKeepsTheOldFileAndLeavesNoTemporary) {
  test::TempDir dir;
  std::string path = dir / "keep.txt";
  write_file_atomic(path, "old");
  EXPECT_THROW(write_atomic_with(path,
                                 [](const std::string& tmp) {
                                   test::write_text(tmp, "half");
                                   throw std::runtime_error("writer died");
                                 }),
               std::runtime_error);
  EXPECT_EQ(read_file(path), "old");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(FsUtil, Sha256KnownAnswers) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')),
            "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

}  // namespace
}  // namespace sa
