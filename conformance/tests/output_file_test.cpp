// Outputs the user names are written whole or not at all, and only where they were asked for:
// through a fresh temporary file and a rename for regular files, in place for devices and pipes,
// never by renaming over a link, a device or a folder.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "fixedlight/conformance/image_io.h"

namespace fc = fl::conformance;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct TempDir {
  fs::path dir = fs::temp_directory_path() / ("fl_output_test_" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {})); }
};

}  // namespace

TEST_CASE("an output file is replaced whole, through a temporary that is gone afterwards", "[conformance][output]") {
  TempDir t;
  const fs::path out = t.dir / "out.json";
  fc::write_output(out, "first\n");
  CHECK(read(out) == "first\n");
  fc::write_output(out, "second\n");
  CHECK(read(out) == "second\n");
  CHECK(t.entries() == 1);  // no temporary left beside it
  // The old temporary name (OUT.tmp<PID>) was predictable and followed: a link planted there
  // for this process made a write land in another file.
  const fs::path victim = t.dir / "victim";
  { std::ofstream(victim) << "keep"; }
  fs::create_symlink(victim, t.dir / ("out.json.tmp" + std::to_string(::getpid())));
  fc::write_output(out, "third\n");
  CHECK(read(victim) == "keep");
  CHECK(read(out) == "third\n");
}

TEST_CASE("a symbolic link the user gave is written through, and stays a link", "[conformance][output]") {
  TempDir t;
  const fs::path link = t.dir / "link.png", real = t.dir / "real.png";
  fs::create_symlink("real.png", link);  // relative, dangling until written
  fc::write_output(link, "made");
  CHECK(fs::is_symlink(link));
  CHECK(read(real) == "made");
  fc::write_output(link, "again");
  CHECK(fs::is_symlink(link));
  CHECK(read(real) == "again");
}

TEST_CASE("devices and pipes are written in place, a folder is refused with a reason", "[conformance][output]") {
  // /dev/full: the device stays a device, the error says why.
  CHECK_THROWS_WITH(fc::write_output("/dev/full", "x"), Catch::Contains("No space left on device"));
  struct stat st {};
  REQUIRE(::stat("/dev/full", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  fc::write_output("/dev/null", "anything");
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  TempDir t;
  // A pipe gets the bytes, and stays a pipe.
  const fs::path fifo = t.dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string got;
  std::thread reader([&] { got = read(fifo); });
  fc::write_output(fifo, "through the pipe");
  reader.join();
  CHECK(got == "through the pipe");
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  // A folder: a real message, not "cannot write: Success".
  CHECK_THROWS_WITH(fc::write_output(t.dir, "x"), Catch::Contains("it is a folder, not a file"));
  CHECK_THROWS_WITH(fc::write_output(t.dir / "missing" / "out.json", "x"), Catch::Contains("No such file or directory"));
}
