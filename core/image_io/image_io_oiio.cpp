// The OpenImageIO gateway: the only file that includes OIIO (EXR through OIIO's OpenEXR
// plugin, PNG through its libpng plugin), and of OpenEXR only its global thread pool,
// which that plugin compresses with.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <OpenEXR/ImfThreading.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "core/image_io/image_io.h"
#include "core/source_loc.h"
#include "core/util/atomic_file.h"
#include "core/util/resource_limits.h"

namespace ct {

namespace {

// Encodes one image into memory through OIIO's IOProxy (both the PNG and the OpenEXR
// plugins of OIIO 2.4 support it), so that core/atomic_file does every write to disk.
std::vector<unsigned char> encode(const char* format, const std::string& path, OIIO::ImageSpec spec,
                                  const void* pixels, OIIO::TypeDesc type) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + OIIO::geterror());
  if (!out->supports("ioproxy"))
    throw std::runtime_error("cannot write " + path + ": this OpenImageIO cannot encode " + format + " into memory");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  void* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  // The name only labels OIIO's messages: nothing is opened by it.
  if (!out->open(path, spec)) throw std::runtime_error("cannot encode " + path + ": " + out->geterror());
  if (!out->write_image(type, pixels)) throw std::runtime_error("cannot encode " + path + ": " + out->geterror());
  if (!out->close()) throw std::runtime_error("cannot encode " + path + ": " + out->geterror());
  return bytes;
}

std::mutex exr_threads_mutex;
int exr_thread_count = -1;  // not set yet

// OIIO's OpenEXR plugin sets OpenEXR's pool from its `exr_threads` attribute as it opens a
// file (OIIO: 0 = one per core, -1 = none); Imf::setGlobalThreadCount (0 = none) is set
// too, so that the pool is the one asked for whichever sets it last.
void apply_exr_threads(int n) {
  OIIO::attribute("exr_threads", n == 0 ? -1 : n);
  Imf::setGlobalThreadCount(n);
  exr_thread_count = n;
}

void ensure_exr_threads() {
  std::lock_guard<std::mutex> lock(exr_threads_mutex);
  if (exr_thread_count < 0) apply_exr_threads(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace

void set_exr_threads(int n) {
  if (n < 0) throw std::invalid_argument("set_exr_threads: expected 0 (none) or more threads");
  std::lock_guard<std::mutex> lock(exr_threads_mutex);
  apply_exr_threads(n);
}

int exr_threads() {
  ensure_exr_threads();
  return Imf::globalThreadCount();
}

void write_exr(const std::string& path, const Film& film, const std::map<std::string, int>& int_attributes) {
  OIIO::ImageSpec spec(film.width(), film.height(), film.channels(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = film.channel_names();
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("compression", "zip");
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("Software", "conetrace");
  for (const auto& [name, value] : int_attributes) spec.attribute(name, value);
  ensure_exr_threads();
  const std::vector<unsigned char> bytes = encode("openexr", path, spec, film.data().data(), OIIO::TypeDesc::FLOAT);
  write_file_atomically(path, bytes.data(), bytes.size());
}

void write_png_rgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("Software", "conetrace");
  const std::vector<unsigned char> bytes = encode("png", path, spec, rgb.data(), OIIO::TypeDesc::UINT8);
  write_file_atomically(path, bytes.data(), bytes.size());
}

namespace {

[[noreturn]] void bad_image(const std::string& path, const std::string& message) {
  throw SceneError({Diagnostic{{std::make_shared<const std::string>(path), 0, 0}, message, {}}});
}

// OIIO's messages can span lines and repeat the path; one line is enough.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  if (s.size() > 300) s = s.substr(0, 300) + "...";
  return s.empty() ? "no reason given" : s;
}

}  // namespace

ImageData read_image(const std::string& path, uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) bad_image(path, std::string("cannot open the image: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) bad_image(path, "cannot read the image: it is not a regular file");
  if (static_cast<uint64_t>(st.st_size) > max_bytes)
    bad_image(path, "the image file is " + format_bytes(static_cast<uint64_t>(st.st_size)) + ", " +
                        "over the memory limit of " + format_bytes(max_bytes) + " (--max-memory raises it)");
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in)
    bad_image(path, "not an image conetrace can read (EXR, PNG...), or its header is cut short: " +
                        one_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  // A corrupt header can claim any size: check it before allocating by it.
  const uint64_t values = static_cast<uint64_t>(std::max(spec.width, 0)) *
                          static_cast<uint64_t>(std::max(spec.height, 0)) *
                          static_cast<uint64_t>(std::max(spec.nchannels, 0));
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1)
    bad_image(path, "the image has no pixels, or is a volume (" + std::to_string(spec.width) + "x" +
                        std::to_string(spec.height) + ", " + std::to_string(spec.nchannels) + " channels)");
  if (spec.deep)
    bad_image(path,
              "a deep image: conetrace reads flat images only (flatten it first, e.g. oiiotool IN --flatten -o OUT)");
  if (values > max_bytes / sizeof(float))
    bad_image(path, "the image (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", " +
                        std::to_string(spec.nchannels) + " channels) " +
                        over_memory_limit(values * sizeof(float), "its pixels as float", max_bytes));
  ImageData img;
  img.width = spec.width;
  img.height = spec.height;
  img.channel_names = spec.channelnames;
  img.pixels.resize(static_cast<size_t>(values));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    bad_image(path, "the image is truncated or corrupt: " + one_line(in->geterror()));
  in->close();
  return img;
}

}  // namespace ct
