#include "textures.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace saviour::simulator {

Result<RgbaTexture> LoadTexture(const std::string& path) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    return Status::Error(path + ": cannot read image");
  }
  cv::Mat rgba;
  switch (image.channels()) {
    case 4:
      cv::cvtColor(image, rgba, cv::COLOR_BGRA2RGBA);
      break;
    case 3:
      cv::cvtColor(image, rgba, cv::COLOR_BGR2RGBA);
      break;
    case 1:
      cv::cvtColor(image, rgba, cv::COLOR_GRAY2RGBA);
      break;
    default:
      return Status::Error(path + ": unsupported channel count");
  }
  if (rgba.depth() != CV_8U) {
    return Status::Error(path + ": expected 8 bits per channel");
  }
  RgbaTexture texture;
  texture.width = rgba.cols;
  texture.height = rgba.rows;
  texture.rgba.resize(static_cast<size_t>(rgba.cols) * rgba.rows * 4);
  for (int y = 0; y < rgba.rows; ++y) {
    std::copy_n(rgba.ptr<uint8_t>(y), rgba.cols * 4,
                &texture.rgba[static_cast<size_t>(y) * rgba.cols * 4]);
  }
  return texture;
}

Result<std::vector<RgbaTexture>> LoadVictimTextures(const std::string& directory) {
  std::vector<std::string> paths;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("victim_", 0) == 0 && entry.path().extension() == ".png") {
      paths.push_back(entry.path().string());
    }
  }
  if (error) {
    return Status::Error(directory + ": " + error.message());
  }
  if (paths.empty()) {
    return Status::Error(directory + ": no victim_*.png textures");
  }
  std::sort(paths.begin(), paths.end());
  std::vector<RgbaTexture> textures;
  for (const auto& path : paths) {
    auto texture = LoadTexture(path);
    if (!texture.ok()) {
      return texture.status();
    }
    textures.push_back(std::move(texture).value());
  }
  return textures;
}

Status SaveImage(const RgbImage& image, const std::string& path) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  try {
    if (!cv::imwrite(path, bgr)) {
      return Status::Error(path + ": cannot write image");
    }
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": " + e.what());
  }
  return Status();
}

}  // namespace saviour::simulator
