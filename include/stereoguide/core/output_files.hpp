#pragma once
// The one way stereoguide writes a file a user named (DESIGN.md "Errors", docs/reliability.md).
// Every command, and every library function that writes a file, goes through here: JSON, JSON
// Lines, images, rig and scene files (cv::FileStorage written to memory first, see
// rig_file_text()), reports. What it guarantees:
//
//  - Each output path is classified before any work (classify_output_path):
//      regular file or missing  → written to a hidden temporary beside it, every write checked,
//                                 fsync'd, then renamed over the target: the old content stays
//                                 whole on any failure (no space left, a size limit, a crash), a
//                                 new file keeps the umask's mode, a replaced one keeps its mode;
//      symlink                  → its final target is written that way, the link itself is kept;
//      character device, FIFO   → written in place as a stream (`--json /dev/null`, a named pipe);
//      `-`, /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N → that open descriptor, in place;
//      directory, socket, block device (a disk), missing directory, no permission → Error, before
//      any work.
//  - Collisions are usage errors, before any work: two outputs on one file, or an output on one
//    of the command's inputs (unless the output is declared to replace that input on purpose, as
//    `ground --rig rig.yaml -o rig.yaml` does); the error names both options. Character devices
//    (/dev/null, a terminal) may be shared.
//  - Nothing a command writes to a file appears before commit(): all temporaries are written
//    first, then renamed together. A command that fails (throws) before commit() leaves every
//    file as it was and removes its temporaries and the directories it created. Streams are
//    written as the command writes (so JSON Lines reach a pipe frame by frame).
//  - Every write error (also on stdout) is an Error naming the file and the OS's reason, e.g.
//    `error: cannot write: No space left on device (out.json)`, exit 1 at the CLI.
//
// A command:
//
//   OutputFiles outputs;                                  // first, before any slow work
//   outputs.add_input(args.rig, "--rig");                 // every file it reads
//   outputs.add_input(args.left, "--left");
//   Output& json = outputs.add(args.json.empty() ? "-" : args.json, "--json");
//   Output* overlay = args.overlay.empty() ? nullptr
//                   : &outputs.add(args.overlay, "--overlay", {.format = OutputFormat::image});
//   ... the work ...
//   if (overlay) overlay->write_image(picture);
//   json.write(result.dump(2) + "\n");
//   outputs.commit();                                     // the files appear now, together
//
// A library function writing one file on its own: write_file(path, bytes) / write_image_file().
// Not thread-safe: one OutputFiles per command, used from one thread.
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace stereoguide {

// What an output path names, as classify_output_path sees it.
enum class OutputPathKind {
  missing,           // nothing there yet; its directory exists
  regular,           // an existing regular file
  character_device,  // /dev/null, /dev/full, a terminal: written in place
  fifo,              // a named pipe: written in place (opening it waits for a reader)
  descriptor,        // `-` (stdout), /dev/stdout, /dev/stderr, /dev/fd/N: that descriptor
};

struct OutputPath {
  std::string given;             // the path as the user wrote it
  OutputPathKind kind{};         // what is written (after following symlinks)
  bool via_symlink = false;      // `given` is a symlink (kept; `target` is written)
  std::filesystem::path target;  // the file written: symlinks resolved; empty for descriptors
  int descriptor = -1;           // for OutputPathKind::descriptor
  // Written in place (device, FIFO, descriptor) rather than replaced atomically.
  bool is_stream() const {
    return kind != OutputPathKind::missing && kind != OutputPathKind::regular;
  }
};

// Classifies `path` for writing; throws Error (where: `option`, or the path when `option` is
// empty) for what can never be written: an empty path, a directory, a socket, a block device, a
// missing or non-directory parent, a symlink loop, no write permission, a closed descriptor.
OutputPath classify_output_path(const std::string& path, const std::string& option = {});

enum class OutputFormat {
  bytes,  // written as given (JSON, YAML, Markdown, …)
  image,  // write_image(): encoded by the extension (.png, .jpg, …; PNG for a stream); an
          // extension OpenCV cannot encode is refused when the output is added
};

struct OutputOptions {
  OutputFormat format = OutputFormat::bytes;
  // The option of an input this output may replace on purpose (`ground -o` over its `--rig`):
  // safe, because the input is read before commit() replaces it.
  std::string may_replace_input = {};
  // Written in place as it is written, also when it is a regular file (`--json-lines FILE`: a
  // reader follows the records as they come): the file is truncated on the first write and not
  // replaced at commit(); a run that fails part-way leaves the complete records written so far.
  bool streamed = false;
};

class OutputFiles;
namespace detail {
struct OutputEntry;  // an input or output with its file identity, for the collision checks
}

// One declared output. write() appends: to the stream at once, or to the staged temporary.
class Output {
 public:
  const OutputPath& path() const { return path_; }
  const std::string& option() const { return option_; }
  // The extension that chooses a format (".png", ".yaml"; lower case): the given name's, else its
  // symlink target's; "" when neither has one (a device or `-`).
  std::string extension() const;
  bool written() const { return written_; }

  void write(std::string_view bytes);
  // Encodes with cv::imencode by extension() (PNG when there is none) and writes the bytes as the
  // whole file: its temporary is completed (and closed) at once, so a command may stage thousands
  // of images (ball overlays) without holding a descriptor for each. Nothing may follow it.
  void write_image(const cv::Mat& image);

  ~Output();
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

 private:
  friend class OutputFiles;
  Output(OutputPath path, std::string option, OutputOptions options);
  void open_for_writing();
  void stage_commit();  // fsync + close the temporary (or finish the stream)
  void rename_into_place();
  void discard() noexcept;  // removes an uncommitted temporary; closes what this opened
  std::string where() const;

  OutputPath path_;
  std::string option_;
  OutputOptions options_;
  int fd_ = -1;
  bool owns_fd_ = false;
  bool written_ = false;
  bool finished_ = false;  // the temporary is complete (fsync'd, closed): no more writes
  bool committed_ = false;
  std::filesystem::path temporary_;
};

class OutputFiles {
 public:
  OutputFiles();
  ~OutputFiles();  // without commit(): removes temporaries and the directories add_directory made
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // A file the command reads. Outputs added before or after are checked against it. A path that
  // does not exist (a glob pattern, a camera index) is compared by name only.
  void add_input(const std::filesystem::path& path, const std::string& option);
  // Declares an output: classified and checked against every input and output now (Error or
  // UsageError naming both options). The reference stays valid until this object goes away.
  Output& add(const std::string& path, const std::string& option, OutputOptions options = {});
  // A directory that outputs go into (`--out DIR`, `--overlay-dir DIR`): created now with its
  // missing parents if needed, removed again (with everything in it) if commit() never happens
  // and this object created it. Throws Error when it exists and is not a directory or cannot be
  // created.
  void add_directory(const std::filesystem::path& directory, const std::string& option);

  // Finishes every output that was written: temporaries flushed and fsync'd, then all renamed
  // into place, then their directories fsync'd. Outputs never written are left untouched.
  // Throws Error (and leaves every regular target as it was) when a temporary cannot be
  // completed.
  void commit();

 private:
  void check_collision(const detail::OutputEntry& entry) const;
  void remember(detail::OutputEntry entry);

  std::vector<std::unique_ptr<Output>> outputs_;
  std::vector<detail::OutputEntry> entries_;
  std::unordered_multimap<std::string, std::size_t> index_;  // identity key → entries_
  std::vector<std::filesystem::path> created_directories_;
  bool committed_ = false;
};

// One file on its own, through the same rules (a library function's output): staged, checked,
// committed. `option` names the file in errors when given.
void write_file(const std::filesystem::path& path, std::string_view bytes,
                const std::string& option = {});
void write_image_file(const std::filesystem::path& path, const cv::Mat& image,
                      const std::string& option = {});

// The bytes of `image` encoded for `extension` (".png", ".jpg"; "" means PNG); Error when OpenCV
// cannot encode it.
std::string encode_image(const cv::Mat& image, const std::string& extension,
                         const std::string& where);

// Flushes std::cout and reports a write error on stdout (a full disk, /dev/full) as Error: the
// CLI calls it after every command, so `stereoguide rig … > /dev/full` exits 1.
void flush_standard_output();

}  // namespace stereoguide
