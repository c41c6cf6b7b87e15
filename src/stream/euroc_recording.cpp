#include "stereoguide/stream/euroc_recording.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <sstream>

#include "stereoguide/core/document_reader.hpp"
#include "stereoguide/core/error.hpp"

namespace stereoguide::stream {
namespace {

std::string trimmed(std::string s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
  s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
  return s;
}

}  // namespace

std::vector<TimedImage> read_euroc_camera(const std::filesystem::path& camera_dir) {
  const std::filesystem::path csv = camera_dir / "data.csv";
  // An hour at 30 Hz is ~110 000 lines of ~40 bytes: far below this bound.
  const std::string text = read_document_text(csv, {.max_bytes = std::size_t{64} << 20});
  std::vector<TimedImage> images;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    line = trimmed(line);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = csv.string() + ":" + std::to_string(number);
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      throw Error("expected '<timestamp_ns>,<file name>', got '" + line + "'", where);
    const std::string stamp = trimmed(line.substr(0, comma));
    const std::string name = trimmed(line.substr(comma + 1));
    std::int64_t t_ns = 0;
    const auto [end, ec] = std::from_chars(stamp.data(), stamp.data() + stamp.size(), t_ns);
    if (stamp.empty() || ec != std::errc() || end != stamp.data() + stamp.size() || t_ns < 0)
      throw Error(
          "the timestamp must be a non-negative integer of nanoseconds, got '" + stamp + "'",
          where);
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw Error("expected a file name in data/ (no directory part), got '" + name + "'", where);
    images.push_back({t_ns, camera_dir / "data" / name});
  }
  if (images.empty()) throw Error("no image listed", csv.string());
  std::stable_sort(images.begin(), images.end(),
                   [](const TimedImage& a, const TimedImage& b) { return a.t_ns < b.t_ns; });
  for (std::size_t i = 1; i < images.size(); ++i)
    if (images[i].t_ns == images[i - 1].t_ns)
      throw Error("timestamp " + std::to_string(images[i].t_ns) + " is listed twice", csv.string());
  return images;
}

TimestampPairing pair_by_timestamp(const std::vector<std::int64_t>& left_ns,
                                   const std::vector<std::int64_t>& right_ns,
                                   std::int64_t tolerance_ns) {
  SG_EXPECTS(std::is_sorted(left_ns.begin(), left_ns.end()));
  SG_EXPECTS(std::is_sorted(right_ns.begin(), right_ns.end()));
  SG_EXPECTS(tolerance_ns >= 0);
  TimestampPairing out;
  std::size_t i = 0, j = 0;
  while (i < left_ns.size() && j < right_ns.size()) {
    const std::int64_t d = left_ns[i] - right_ns[j];
    if (std::abs(d) <= tolerance_ns) {
      out.pairs.emplace_back(i++, j++);
    } else if (d < 0) {
      ++i;  // this left frame has no right partner: the earlier one never arrives later
      ++out.unmatched_left;
    } else {
      ++j;
      ++out.unmatched_right;
    }
  }
  out.unmatched_left += static_cast<int>(left_ns.size() - i);
  out.unmatched_right += static_cast<int>(right_ns.size() - j);
  return out;
}

std::string euroc_csv_text(const std::vector<std::pair<std::int64_t, std::string>>& images) {
  std::string text = "#timestamp [ns],filename\n";
  for (const auto& [t_ns, name] : images) text += std::to_string(t_ns) + "," + name + "\n";
  return text;
}

EurocRecordingWriter::EurocRecordingWriter(OutputFiles& outputs,
                                           const std::filesystem::path& directory,
                                           const std::string& option)
    : outputs_(outputs), directory_(directory), option_(option) {
  // Each level declared, so that a failed run removes every folder it created.
  outputs_.add_directory(directory_, option_);
  for (const char* camera : {"cam0", "cam1"}) {
    outputs_.add_directory(directory_ / camera, option_);
    outputs_.add_directory(directory_ / camera / "data", option_);
  }
  csv_left_ = &outputs_.add((directory_ / "cam0" / "data.csv").string(), option_);
  csv_right_ = &outputs_.add((directory_ / "cam1" / "data.csv").string(), option_);
}

void EurocRecordingWriter::add_pair(std::int64_t t_ns, const cv::Mat& left, const cv::Mat& right) {
  SG_EXPECTS(listed_.empty() || t_ns > listed_.back().first);
  const std::string name = std::to_string(t_ns) + ".png";
  for (const auto& [camera, image] : {std::pair{"cam0", &left}, std::pair{"cam1", &right}})
    outputs_
        .add((directory_ / camera / "data" / name).string(), option_,
             {.format = OutputFormat::image})
        .write_image(*image);
  listed_.emplace_back(t_ns, name);
}

void EurocRecordingWriter::finish() {
  const std::string text = euroc_csv_text(listed_);
  csv_left_->write(text);
  csv_right_->write(text);
}

}  // namespace stereoguide::stream
