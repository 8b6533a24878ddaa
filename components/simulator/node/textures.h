// Image files for the camera: loading the victim appearances (every victim_*.png in a folder,
// in name order; appearance k uses file k % count) and saving rendered views. Uses OpenCV's
// image codecs. Thread-safe.
#ifndef SAVIOUR_SIMULATOR_NODE_TEXTURES_H_
#define SAVIOUR_SIMULATOR_NODE_TEXTURES_H_

#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/simulator/camera.h"

namespace saviour::simulator {

// An error names the file that cannot be read, or the folder if it holds no victim_*.png.
Result<std::vector<RgbaTexture>> LoadVictimTextures(const std::string& directory);

// One PNG (or any format OpenCV reads) as RGBA; images without alpha are opaque.
Result<RgbaTexture> LoadTexture(const std::string& path);

// Writes `image` to `path` in the format its extension names (.png, .jpg, ...).
Status SaveImage(const RgbImage& image, const std::string& path);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_NODE_TEXTURES_H_
