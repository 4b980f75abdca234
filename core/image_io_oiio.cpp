// The OpenImageIO gateway: the only file that includes OIIO (EXR through OIIO's OpenEXR
// plugin, PNG through its libpng plugin).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

#include "core/image_io.h"

namespace ct {

std::string temporary_path_for(const std::string& path) {
  // Same directory (rename must not cross file systems), hidden, unique per process.
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  return (dir / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) + p.extension().string())).string();
}

void commit_temporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot move " + tmp + " to " + path + ": " + ec.message());
}

void discard_temporary(const std::string& tmp) {
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
}

namespace {

void write_with_oiio(const std::string& path, const OIIO::ImageSpec& spec, const void* pixels,
                     OIIO::TypeDesc type) {
  // The temporary name ends with the real extension, so OIIO picks the right plugin.
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + OIIO::geterror());
  if (!out->open(path, spec)) throw std::runtime_error("cannot open " + path + ": " + out->geterror());
  if (!out->write_image(type, pixels)) throw std::runtime_error("cannot write " + path + ": " + out->geterror());
  if (!out->close()) throw std::runtime_error("cannot close " + path + ": " + out->geterror());
}

}  // namespace

void write_exr(const std::string& path, const Film& film) {
  OIIO::ImageSpec spec(film.width(), film.height(), film.channels(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = film.channel_names();
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("compression", "zip");
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", "conetrace");
  write_atomically(path, [&](const std::string& tmp) {
    write_with_oiio(tmp, spec, film.data().data(), OIIO::TypeDesc::FLOAT);
  });
}

void write_png_rgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("Software", "conetrace");
  write_atomically(path, [&](const std::string& tmp) {
    write_with_oiio(tmp, spec, rgb.data(), OIIO::TypeDesc::UINT8);
  });
}

ImageData read_image(const std::string& path) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) throw std::runtime_error("cannot read " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ImageData img;
  img.width = spec.width;
  img.height = spec.height;
  img.channel_names = spec.channelnames;
  img.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw std::runtime_error("cannot read " + path + ": " + in->geterror());
  in->close();
  return img;
}

}  // namespace ct
