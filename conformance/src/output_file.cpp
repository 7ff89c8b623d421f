// Writing an output the user named: whole or not at all, and only where it was asked for.
//
// A regular file (or a path that does not exist yet) is written to a fresh temporary file in the
// same folder, made with mkstemp (O_EXCL, an unpredictable name: no pre-created link is followed),
// and renamed over it, so a reader sees the old file or the new one, never half of one. A
// symbolic link the user gave is written through: the file it names is replaced the same way and
// the link stays. A device, a pipe or `-` (standard output) is written in place: renaming over
// /dev/full or /dev/stdout would replace the device with a regular file. A folder is refused.
// A temporary file still open when SIGTERM, SIGINT or SIGHUP arrives is removed before the
// process ends by that signal (after kill -9 one may be left, named .NAME.XXXXXX).
#include "fixedlight/conformance/image_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

namespace fl::conformance {
namespace {

// The temporary files being written, for the signal handler: fixed storage, so that the handler
// only reads memory and calls unlink (async-signal-safe).
constexpr std::size_t kMaxTemporaries = 32;
constexpr std::size_t kMaxPath = 4096;
struct Temporaries {
  std::array<std::array<char, kMaxPath>, kMaxTemporaries> path{};
  std::array<std::atomic<bool>, kMaxTemporaries> used{};
  std::array<bool, kMaxTemporaries> tree{};  // a folder removed with all it holds, after every file
};
Temporaries g_temporaries;
std::mutex g_temporaries_mutex;  // taking and releasing slots (not in the handler)
std::once_flag g_handlers_installed;  // the umask, read once
mode_t g_umask = 022;  // read once with the handlers: umask() is process-wide, threads write outputs
struct sigaction g_previous[3];
constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGHUP};

// Removes the folder `dir_fd` holds open, and everything in it, `depth` levels deep at most: only
// system calls (getdents64, unlinkat, openat, close), no allocation, as a signal handler may.
void remove_contents(int dir_fd, int depth) {
  alignas(8) char buf[4096];
  // A few passes from the start: removing entries while reading the folder may skip some.
  for (int pass = 0; pass < 4; ++pass) {
    ::lseek(dir_fd, 0, SEEK_SET);
    int removed = 0, seen = 0;
    for (long n; (n = ::syscall(SYS_getdents64, dir_fd, buf, sizeof buf)) > 0;) {
      for (long off = 0; off < n;) {
        struct Entry {
          uint64_t ino;
          int64_t off;
          unsigned short reclen;
          unsigned char type;
          char name[1];
        };
        const auto* e = reinterpret_cast<const Entry*>(buf + off);
        off += e->reclen;
        const char* name = e->name;
        if (name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0))) continue;
        ++seen;
        if (e->type == DT_DIR) {
          if (depth > 0) {
            const int sub = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (sub >= 0) {
              remove_contents(sub, depth - 1);
              ::close(sub);
            }
          }
          removed += ::unlinkat(dir_fd, name, AT_REMOVEDIR) == 0;
        } else {
          removed += ::unlinkat(dir_fd, name, 0) == 0;
        }
      }
    }
    if (seen == 0 || removed == 0) return;
  }
}

void remove_tree(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  remove_contents(fd, 8);
  ::close(fd);
  ::rmdir(path);
}

void remove_temporaries_and_reraise(int sig) {
  for (const bool trees : {false, true})
    for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
      if (!g_temporaries.used[i].load() || g_temporaries.tree[i] != trees) continue;
      if (trees) remove_tree(g_temporaries.path[i].data());
      else ::unlink(g_temporaries.path[i].data());
    }
  for (int k = 0; k < 3; ++k)
    if (kSignals[k] == sig) ::sigaction(sig, &g_previous[k], nullptr);
  ::raise(sig);
}

void read_umask() {
  g_umask = ::umask(0);
  ::umask(g_umask);
}

// Installs the handler for each of the signals whose action is the default now: checked at every
// registration (under g_temporaries_mutex), not once, so that a process that reset its signals
// (a forked child, a handler that ran with SA_RESETHAND) is covered again. A signal the process
// ignores (nohup) or handles itself stays as it is.
void install_handlers() {
  std::call_once(g_handlers_installed, read_umask);
  for (int k = 0; k < 3; ++k) {
    struct sigaction current {};
    ::sigaction(kSignals[k], nullptr, &current);
    if (current.sa_handler != SIG_DFL) continue;
    g_previous[k] = current;
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(kSignals[k], &sa, nullptr);
  }
}

// A temporary file beside `target`, registered for removal on a signal until released.
class Temporary {
 public:
  explicit Temporary(const std::filesystem::path& target) {
    std::filesystem::path name = target.parent_path() / ("." + target.filename().string() + ".XXXXXX");
    std::string s = name.string();
    if (s.size() + 1 > kMaxPath) throw std::runtime_error(target.string() + ": cannot write: the path is too long");
    {
      std::lock_guard<std::mutex> lock(g_temporaries_mutex);
      install_handlers();
      for (std::size_t i = 0; i < kMaxTemporaries && slot_ < 0; ++i)
        if (!g_temporaries.used[i].load()) slot_ = static_cast<int>(i);
      if (slot_ < 0) throw std::runtime_error(target.string() + ": cannot write: too many outputs at once");
      std::memcpy(g_temporaries.path[slot_].data(), s.c_str(), s.size() + 1);
      g_temporaries.tree[slot_] = false;
      fd_ = ::mkstemp(g_temporaries.path[slot_].data());
      if (fd_ < 0) {
        const int err = errno;
        throw std::runtime_error(target.string() + ": cannot write: " + std::strerror(err));
      }
      path_ = g_temporaries.path[slot_].data();
      g_temporaries.used[slot_].store(true);
    }
  }
  ~Temporary() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(path_.c_str());
    std::lock_guard<std::mutex> lock(g_temporaries_mutex);
    g_temporaries.used[slot_].store(false);
  }
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;

  int fd() const { return fd_; }
  // Gives the file the permissions a new file would have (mkstemp makes it 0600).
  void set_default_mode() { ::fchmod(fd_, 0666 & ~g_umask); }
  void commit(const std::filesystem::path& target) {
    // Closed whether or not fsync succeeds (the descriptor is not left open on an error).
    const bool synced = ::fsync(fd_) == 0;
    const int sync_err = errno;
    const bool closed = ::close(fd_) == 0;
    const int close_err = errno;
    fd_ = -1;
    if (!synced || !closed)
      throw std::runtime_error(target.string() + ": cannot write: " + std::strerror(synced ? close_err : sync_err));
    if (::rename(path_.c_str(), target.c_str()) != 0) {
      const int err = errno;
      throw std::runtime_error(target.string() + ": cannot write: " + std::strerror(err));
    }
    committed_ = true;
  }

 private:
  int slot_ = -1;
  int fd_ = -1;
  std::string path_;
  bool committed_ = false;
};

void write_all(int fd, const std::string& bytes, const std::string& shown) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      throw std::runtime_error(shown + ": cannot write: " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
}

void replace_regular(const std::filesystem::path& target, const std::string& bytes, const std::string& shown) {
  Temporary t(target);
  t.set_default_mode();
  write_all(t.fd(), bytes, shown);
  t.commit(target);
}

void write_in_place(const std::filesystem::path& target, const std::string& bytes, const std::string& shown) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw std::runtime_error(shown + ": cannot write: " + std::strerror(err));
  }
  try {
    write_all(fd, bytes, shown);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) {
    const int err = errno;
    throw std::runtime_error(shown + ": cannot write: " + std::strerror(err));
  }
}

// A registry slot for `path` (a file, or a folder with all it holds), or -1 when full.
int take_slot(const std::string& path, bool tree) {
  if (path.size() + 1 > kMaxPath) return -1;
  std::lock_guard<std::mutex> lock(g_temporaries_mutex);
  install_handlers();
  for (std::size_t i = 0; i < kMaxTemporaries; ++i)
    if (!g_temporaries.used[i].load()) {
      std::memcpy(g_temporaries.path[i].data(), path.c_str(), path.size() + 1);
      g_temporaries.tree[i] = tree;
      g_temporaries.used[i].store(true);
      return static_cast<int>(i);
    }
  return -1;
}

}  // namespace

std::filesystem::path make_scratch_folder(const std::string& prefix) {
  std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) {
    const int err = errno;
    throw std::runtime_error(pattern + ": cannot make a scratch folder: " + std::strerror(err));
  }
  return pattern;
}

RemovedOnSignal::RemovedOnSignal(const std::filesystem::path& path, Kind kind)
    : slot_(take_slot(path.string(), kind == Kind::Tree)) {
  if (slot_ < 0) throw std::runtime_error(path.string() + ": too many scratch paths at once, or the path is too long");
}

RemovedOnSignal::~RemovedOnSignal() {
  std::lock_guard<std::mutex> lock(g_temporaries_mutex);
  g_temporaries.used[slot_].store(false);
}

void write_output(const std::filesystem::path& file, const std::string& bytes) {
  const std::string shown = file.string();
  if (shown == "-") return write_all(STDOUT_FILENO, bytes, "standard output");
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0) {
    if (errno != ENOENT) {
      const int err = errno;
      throw std::runtime_error(shown + ": cannot write: " + std::strerror(err));
    }
    return replace_regular(file, bytes, shown);  // a new file
  }
  std::filesystem::path target = file;
  // The link the user gave is followed (link by link, as the kernel would, at most 40) to the
  // file it names, which is replaced; the link stays.
  for (int hops = 0; S_ISLNK(st.st_mode); ++hops) {
    std::error_code ec;
    const std::filesystem::path to = std::filesystem::read_symlink(target, ec);
    if (ec || hops == 40) throw std::runtime_error(shown + ": cannot write: " + (ec ? ec.message() : "too many links"));
    target = to.is_absolute() ? to : target.parent_path() / to;
    if (::lstat(target.c_str(), &st) != 0) {
      if (errno != ENOENT) {
        const int err = errno;
        throw std::runtime_error(shown + ": cannot write: " + std::strerror(err));
      }
      return replace_regular(target, bytes, shown);  // a link to a file not made yet
    }
  }
  if (S_ISDIR(st.st_mode)) throw std::runtime_error(shown + ": cannot write: it is a folder, not a file");
  if (S_ISREG(st.st_mode)) return replace_regular(target, bytes, shown);
  write_in_place(target, bytes, shown);  // a device, a pipe or a socket
}

}  // namespace fl::conformance
