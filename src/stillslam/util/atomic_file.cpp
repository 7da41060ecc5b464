#include "stillslam/util/atomic_file.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <random>
#include <system_error>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  std::random_device device;
  const auto suffix = std::to_string(device()) + std::to_string(device());
  return path.parent_path() / ("." + path.filename().string() + ".tmp" + suffix);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& writer) {
  const auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw Error(path, "cannot write: directory " + parent.string() + " does not exist");
  }
  const auto temporary = temporary_beside(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw Error(path, "cannot open a temporary file for writing in " + parent.string());
    }
    try {
      writer(out);
    } catch (...) {
      // A writer that throws must not leave its half-written temporary behind.
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw Error(path, "write failed (disk full or I/O error)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path, "cannot rename temporary file into place: " + error.message());
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, [content](std::ostream& out) {
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  });
}

void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (image.empty() || !cv::imencode(".png", image, png)) {
    throw Error(path, "cannot encode the image as PNG");
  }
  write_file_atomically(path,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace stillslam
