#include "stereoguide/core/output_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/usage_error.hpp"

namespace stereoguide {

namespace fs = std::filesystem;

namespace {

std::string os_reason(int error) { return std::strerror(error); }

// "-", /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: the descriptor they stand for. These
// are written through the process's own descriptor: following /proc/self/fd/1 to the file the
// shell opened and replacing that file by rename would detach it from the shell's redirection.
std::optional<int> descriptor_of(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.rfind(prefix, 0) != 0 || path.size() == prefix.size()) continue;
    const std::string digits = path.substr(prefix.size());
    if (digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c)) != 0;
        }))
      return std::nullopt;
    return std::stoi(digits);
  }
  return std::nullopt;
}

void require_directory_for(const fs::path& file, const std::string& given,
                           const std::string& where) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) throw Error("output directory does not exist: " + dir.string(), where);
    throw Error("cannot use output directory " + dir.string() + ": " + os_reason(errno), where);
  }
  if (!S_ISDIR(st.st_mode)) throw Error("not a directory: " + dir.string(), where);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw Error(
        "cannot write in directory " + dir.string() + ": " + os_reason(errno) + " (" + given + ")",
        where);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::atomic<unsigned> temporary_counter{0};

void fsync_directory(const fs::path& file) {
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // durability of the rename only; the content is already safe
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

OutputPath classify_output_path(const std::string& given, const std::string& option) {
  const std::string where = option.empty() ? given : option;
  if (given.empty()) throw Error("the output file name is empty", where);
  OutputPath out;
  out.given = given;
  if (const auto fd = descriptor_of(given)) {
    const int flags = ::fcntl(*fd, F_GETFL);
    if (flags < 0)
      throw Error("descriptor " + std::to_string(*fd) + " is not open (" + given + ")", where);
    if ((flags & O_ACCMODE) == O_RDONLY)
      throw Error("descriptor " + std::to_string(*fd) + " is not open for writing (" + given + ")",
                  where);
    out.kind = OutputPathKind::descriptor;
    out.descriptor = *fd;
    return out;
  }
  if (fs::path(given).filename().empty() || given.back() == '/')
    throw Error("names a directory, not a file: " + given, where);
  fs::path p = given;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) {
      const int error = errno;
      if (error != ENOENT && error != ENOTDIR)
        throw Error("cannot use " + given + " as an output: " + os_reason(error), where);
      require_directory_for(p, given, where);
      out.kind = OutputPathKind::missing;
      out.target = p;
      return out;
    }
    if (S_ISLNK(st.st_mode)) {
      // Symlinks are followed to the file they name, which is written; the link stays a link.
      if (hops >= 40) throw Error("too many levels of symbolic links: " + given, where);
      std::error_code ec;
      const fs::path link = fs::read_symlink(p, ec);
      if (ec) throw Error("cannot read symbolic link " + given + ": " + ec.message(), where);
      p = link.is_absolute() ? link : p.parent_path() / link;
      out.via_symlink = true;
      continue;
    }
    out.target = p;
    if (S_ISDIR(st.st_mode)) throw Error("is a directory, not a file: " + given, where);
    if (S_ISSOCK(st.st_mode)) throw Error("is a socket, not a file: " + given, where);
    if (S_ISBLK(st.st_mode))
      throw Error("is a block device (a disk): refusing to write onto it: " + given, where);
    if (::access(p.c_str(), W_OK) != 0)
      throw Error("cannot write " + given + ": " + os_reason(errno), where);
    if (S_ISCHR(st.st_mode)) {
      out.kind = OutputPathKind::character_device;
    } else if (S_ISFIFO(st.st_mode)) {
      out.kind = OutputPathKind::fifo;
    } else if (S_ISREG(st.st_mode)) {
      out.kind = OutputPathKind::regular;
      require_directory_for(p, given, where);  // the rename needs the directory writable
    } else {
      throw Error("is not a regular file, device or pipe: " + given, where);
    }
    return out;
  }
}

// ---- Output ----

Output::Output(OutputPath path, std::string option, OutputOptions options)
    : path_(std::move(path)), option_(std::move(option)), options_(std::move(options)) {}

Output::~Output() { discard(); }

std::string Output::where() const {
  return path_.given == "-" ? std::string("standard output") : path_.given;
}

std::string Output::extension() const {
  std::string ext = lower(fs::path(path_.given).extension().string());
  if (ext.empty() && path_.via_symlink) ext = lower(path_.target.extension().string());
  return ext;
}

void Output::open_for_writing() {
  switch (path_.kind) {
    case OutputPathKind::descriptor:
      fd_ = path_.descriptor;
      owns_fd_ = false;
      return;
    case OutputPathKind::character_device:
    case OutputPathKind::fifo:
      fd_ = ::open(path_.target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd_ < 0) throw Error("cannot open for writing: " + os_reason(errno), where());
      owns_fd_ = true;
      return;
    case OutputPathKind::missing:
    case OutputPathKind::regular:
      break;
  }
  if (options_.streamed) {
    fd_ = ::open(path_.target.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw Error("cannot open for writing: " + os_reason(errno), where());
    owns_fd_ = true;
    return;
  }
  // A hidden temporary beside the target (same file system, so the rename is atomic).
  struct stat old {};
  const bool replacing = ::stat(path_.target.c_str(), &old) == 0 && S_ISREG(old.st_mode);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name(1, '.');
    name.append(path_.target.filename().string().substr(0, 200));  // within NAME_MAX (255)
    name.append(".tmp-");
    name.append(std::to_string(::getpid()));
    name.push_back('-');
    name.append(std::to_string(temporary_counter++));
    const fs::path candidate = path_.target.parent_path() / name;
    // 0666 filtered by the umask, as any new file the user's shell would create.
    fd_ = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      temporary_ = candidate;
      owns_fd_ = true;
      break;
    }
    if (errno != EEXIST) throw Error("cannot create file: " + os_reason(errno), where());
  }
  if (fd_ < 0) throw Error("cannot create a temporary file beside it", where());
  if (replacing) {
    // The replacement keeps the replaced file's permissions (and, as root, its owner).
    ::fchmod(fd_, old.st_mode & 07777);
    if (::geteuid() == 0 && ::fchown(fd_, old.st_uid, old.st_gid) != 0) {
      // Keeping the owner is a courtesy; the content is what matters.
    }
  }
}

void Output::write(std::string_view bytes) {
  if (committed_ || finished_)
    throw Error("written after it was completed (a programming error)", where());
  if (!written_) {
    open_for_writing();
    written_ = true;
  }
  // stdout and stderr are shared with std::cout/std::cerr: keep the order of what was printed.
  if (fd_ == STDOUT_FILENO) {
    std::cout.flush();
    std::fflush(stdout);
  } else if (fd_ == STDERR_FILENO) {
    std::cerr.flush();
  }
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error("cannot write: " + os_reason(errno), where());
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

void Output::write_image(const cv::Mat& image) {
  write(encode_image(image, extension(), where()));
  stage_commit();
}

void Output::stage_commit() {
  if (!written_ || committed_ || finished_) return;
  finished_ = true;
  if (!temporary_.empty()) {
    // The data reach the disk before the rename makes them the file: a crash or power loss
    // leaves the old file or the new one, never an empty one.
    if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS)
      throw Error("cannot write: " + os_reason(errno), where());
  }
  if (owns_fd_) {
    const int fd = fd_;
    fd_ = -1;
    owns_fd_ = false;
    if (::close(fd) != 0) throw Error("cannot write: " + os_reason(errno), where());
  }
}

void Output::rename_into_place() {
  if (!written_ || committed_) return;
  if (!temporary_.empty()) {
    if (::rename(temporary_.c_str(), path_.target.c_str()) != 0)
      throw Error("cannot replace the file: " + os_reason(errno), where());
    temporary_.clear();
    fsync_directory(path_.target);
  }
  committed_ = true;
}

void Output::discard() noexcept {
  if (owns_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  owns_fd_ = false;
  if (!temporary_.empty()) {
    ::unlink(temporary_.c_str());
    temporary_.clear();
  }
}

// ---- OutputFiles ----

namespace detail {

struct OutputIdentity {
  bool by_inode = false;
  dev_t device = 0;
  ino_t inode = 0;
  std::string name;        // a file that does not exist yet: its absolute, normalised path
  bool shareable = false;  // a character device (/dev/null, a terminal)
  int descriptor = -1;     // written through this descriptor
};

struct OutputEntry {
  OutputIdentity identity;
  std::string option;
  std::string path;
  bool input = false;
  std::string may_replace_input;
};

}  // namespace detail

namespace {

detail::OutputIdentity identity_of_stat(const struct stat& st) {
  detail::OutputIdentity id;
  id.by_inode = true;
  id.device = st.st_dev;
  id.inode = st.st_ino;
  id.shareable = S_ISCHR(st.st_mode);
  return id;
}

detail::OutputIdentity identity_of_name(const fs::path& path) {
  detail::OutputIdentity id;
  std::error_code ec;
  fs::path absolute = fs::weakly_canonical(fs::absolute(path, ec), ec);
  id.name = (ec ? fs::absolute(path) : absolute).lexically_normal().string();
  return id;
}

}  // namespace

OutputFiles::OutputFiles() = default;

OutputFiles::~OutputFiles() {
  if (committed_) return;
  for (auto& o : outputs_) o->discard();
  std::error_code ignored;
  for (auto it = created_directories_.rbegin(); it != created_directories_.rend(); ++it)
    fs::remove_all(*it, ignored);
}

namespace {

// The keys under which an entry is indexed: its file, and the descriptor it is written through.
std::vector<std::string> identity_keys(const detail::OutputIdentity& id) {
  // Appended, not `"i" + std::string`: GCC 12 with -fPIC (the shared libraries) reports a false
  // -Wrestrict overlap inside libstdc++'s operator+(const char*, string&&) (GCC bug 105329).
  auto key = [](char kind, const std::string& text) {
    std::string k(1, kind);
    k += text;
    return k;
  };
  std::vector<std::string> keys;
  if (id.by_inode) {
    keys.push_back(key('i', std::to_string(id.device) + ":" + std::to_string(id.inode)));
  } else if (!id.name.empty()) {
    keys.push_back(key('n', id.name));
  }
  if (id.descriptor >= 0) keys.push_back(key('d', std::to_string(id.descriptor)));
  return keys;
}

}  // namespace

void OutputFiles::check_collision(const detail::OutputEntry& e) const {
  for (const std::string& key : identity_keys(e.identity)) {
    const auto [begin, end] = index_.equal_range(key);
    for (auto it = begin; it != end; ++it) {
      const detail::OutputEntry& o = entries_[it->second];
      if (e.input && o.input) continue;
      // Two outputs to /dev/null (or a terminal) lose nothing; one descriptor twice mixes them.
      const bool same_descriptor =
          e.identity.descriptor >= 0 && e.identity.descriptor == o.identity.descriptor;
      if (e.identity.shareable && o.identity.shareable && !same_descriptor) continue;
      const detail::OutputEntry& out = e.input ? o : e;
      const detail::OutputEntry& other = e.input ? e : o;
      if (other.input) {
        if (!out.may_replace_input.empty() && out.may_replace_input == other.option) continue;
        throw UsageError(out.option + " would overwrite the input given to " + other.option + " (" +
                             out.path + ")",
                         other.option + "/" + out.option);
      }
      const std::string what =
          same_descriptor ? "both write to the same stream" : "name the same file";
      throw UsageError(o.option + " and " + e.option + " " + what + " (" + e.path +
                           "): one of them would be lost",
                       o.option + "/" + e.option);
    }
  }
}

void OutputFiles::remember(detail::OutputEntry entry) {
  for (const std::string& key : identity_keys(entry.identity)) index_.emplace(key, entries_.size());
  entries_.push_back(std::move(entry));
}

void OutputFiles::add_input(const fs::path& path, const std::string& option) {
  detail::OutputEntry e;
  e.option = option;
  e.path = path.string();
  e.input = true;
  struct stat st {};
  if (const auto fd = descriptor_of(e.path)) {
    e.identity.descriptor = *fd;
    if (::fstat(*fd, &st) == 0) {
      e.identity = identity_of_stat(st);
      e.identity.descriptor = *fd;
    }
  } else if (!e.path.empty() && ::stat(path.c_str(), &st) == 0) {
    e.identity = identity_of_stat(st);
  } else {
    if (e.path.empty()) return;
    e.identity = identity_of_name(path);
  }
  check_collision(e);
  remember(std::move(e));
}

Output& OutputFiles::add(const std::string& path, const std::string& option,
                         OutputOptions options) {
  OutputPath classified = classify_output_path(path, option);
  detail::OutputEntry e;
  e.option = option;
  e.path = path;
  e.may_replace_input = options.may_replace_input;
  struct stat st {};
  if (classified.kind == OutputPathKind::descriptor) {
    if (::fstat(classified.descriptor, &st) == 0) e.identity = identity_of_stat(st);
    e.identity.descriptor = classified.descriptor;
  } else if (classified.kind != OutputPathKind::missing &&
             ::stat(classified.target.c_str(), &st) == 0) {
    e.identity = identity_of_stat(st);
  } else {
    e.identity = identity_of_name(classified.target);
  }
  check_collision(e);
  auto output = std::unique_ptr<Output>(new Output(std::move(classified), option, options));
  if (options.format == OutputFormat::image) {
    const std::string ext = output->extension();
    if (ext.empty() ? !output->path().is_stream() : !cv::haveImageWriter("image" + ext))
      throw Error("cannot write an image with this extension (use .png or .jpg): " + path, option);
  }
  remember(std::move(e));
  outputs_.push_back(std::move(output));
  return *outputs_.back();
}

void OutputFiles::add_directory(const fs::path& directory, const std::string& option) {
  const std::string where = option.empty() ? directory.string() : option;
  if (directory.empty()) throw Error("the output directory path is empty", where);
  std::error_code ec;
  const auto status = fs::status(directory, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw Error("exists and is not a directory: " + directory.string(), where);
    if (::access(directory.c_str(), W_OK | X_OK) != 0)
      throw Error("cannot write in directory " + directory.string() + ": " + os_reason(errno),
                  where);
    return;
  }
  // The first ancestor that does not exist: removed again (with everything under it) on failure.
  fs::path created;
  for (fs::path p = fs::absolute(directory, ec).lexically_normal(); !p.empty();
       p = p.parent_path()) {
    if (fs::exists(fs::symlink_status(p, ec))) break;
    created = p;
    if (p == p.parent_path()) break;
  }
  fs::create_directories(directory, ec);
  if (ec || !fs::is_directory(directory))
    throw Error("cannot create directory " + directory.string() +
                    (ec ? ": " + ec.message() : std::string()),
                where);
  if (!created.empty()) created_directories_.push_back(created);
}

void OutputFiles::commit() {
  for (auto& o : outputs_) o->stage_commit();
  for (auto& o : outputs_) o->rename_into_place();
  committed_ = true;
}

// ---- one-file helpers ----

void write_file(const fs::path& path, std::string_view bytes, const std::string& option) {
  OutputFiles outputs;
  outputs.add(path.string(), option).write(bytes);
  outputs.commit();
}

void write_image_file(const fs::path& path, const cv::Mat& image, const std::string& option) {
  OutputFiles outputs;
  outputs.add(path.string(), option, {.format = OutputFormat::image}).write_image(image);
  outputs.commit();
}

std::string encode_image(const cv::Mat& image, const std::string& extension,
                         const std::string& where) {
  std::vector<uchar> buffer;
  const std::string ext = extension.empty() ? ".png" : extension;
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, buffer);
  } catch (const cv::Exception& e) {
    throw Error("cannot encode image: " + e.err, where);
  }
  if (!ok) throw Error("cannot encode image as " + ext, where);
  return {buffer.begin(), buffer.end()};
}

void flush_standard_output() {
  errno = 0;
  std::cout.flush();
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout;
  if (failed) {
    const int error = errno;
    throw Error(std::string("cannot write to standard output") +
                (error ? ": " + os_reason(error) : std::string()));
  }
}

}  // namespace stereoguide
