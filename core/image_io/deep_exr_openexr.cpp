// The OpenEXR gateway for deep images: the only file that includes OpenEXR's deep headers
// (flat images go through OpenImageIO: image_io_oiio.cpp).
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDeepFrameBuffer.h>
#include <OpenEXR/ImfDeepScanLineInputFile.h>
#include <OpenEXR/ImfDeepScanLineOutputFile.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfVecAttribute.h>

#include "core/image_io/deep_exr.h"
#include "core/util/atomic_file.h"

namespace ct {

namespace {

constexpr const char* kBackgroundAttribute = "conetrace:background";

// The channels in DeepSample's order.
struct DeepChannel {
  const char* name;
  size_t offset;
};
constexpr DeepChannel kDeepChannels[] = {{"R", offsetof(DeepSample, r)}, {"G", offsetof(DeepSample, g)},
                                         {"B", offsetof(DeepSample, b)}, {"A", offsetof(DeepSample, a)},
                                         {"Z", offsetof(DeepSample, z)}, {"ZBack", offsetof(DeepSample, z_back)}};
constexpr size_t kChannelCount = std::size(kDeepChannels);

// An OpenEXR output stream into memory, so that core/atomic_file does the write to disk.
class MemoryOStream final : public Imf::OStream {
 public:
  explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    if (pos_ + n > bytes_.size()) bytes_.resize(pos_ + n);
    std::memcpy(bytes_.data() + pos_, c, static_cast<size_t>(n));
    pos_ += static_cast<size_t>(n);
  }
  uint64_t tellp() override { return pos_; }
  // The writer seeks back to fill in the table of line offsets.
  void seekp(uint64_t pos) override { pos_ = static_cast<size_t>(pos); }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
  size_t pos_ = 0;
};

Imf::Header deep_header(const DeepImage& image, const std::map<std::string, int>& int_attributes) {
  Imf::Header header(image.width(), image.height());
  header.setType(Imf::DEEPSCANLINE);
  header.compression() = Imf::ZIPS_COMPRESSION;
  for (const DeepChannel& c : kDeepChannels) header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
  header.insert("Software", Imf::StringAttribute("conetrace"));
  header.insert(kBackgroundAttribute,
                Imf::V3fAttribute(Imath::V3f(image.background[0], image.background[1], image.background[2])));
  for (const auto& [name, value] : int_attributes) header.insert(name, Imf::IntAttribute(value));
  return header;
}

}  // namespace

void write_deep_exr(const std::string& path, const DeepImage& image,
                    const std::map<std::string, int>& int_attributes) {
  MemoryOStream memory(path);
  try {
    Imf::DeepScanLineOutputFile file(memory, deep_header(image, int_attributes));
    // One line at a time, so that the table of sample pointers per channel is one row's.
    std::vector<char*> row(static_cast<size_t>(image.width()) * kChannelCount);
    const size_t pointer = sizeof(char*);
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const char* first = reinterpret_cast<const char*>(image.samples(x, y));
        for (size_t c = 0; c < kChannelCount; ++c)
          row[c * image.width() + x] = first ? const_cast<char*>(first + kDeepChannels[c].offset) : nullptr;
      }
      Imf::DeepFrameBuffer fb;
      // Addresses are base + x * xStride + y * yStride: the counts are the whole image's,
      // the pointer rows (yStride 0) only line y's.
      fb.insertSampleCountSlice(Imf::Slice(Imf::UINT,
                                           reinterpret_cast<char*>(const_cast<uint32_t*>(image.counts().data())),
                                           sizeof(uint32_t), sizeof(uint32_t) * image.width()));
      for (size_t c = 0; c < kChannelCount; ++c)
        fb.insert(kDeepChannels[c].name, Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(&row[c * image.width()]),
                                                        pointer, 0, sizeof(DeepSample)));
      file.setFrameBuffer(fb);
      file.writePixels(1);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot encode " + path + ": " + e.what());
  }
  write_file_atomically(path, memory.bytes().data(), memory.bytes().size());
}

DeepImage read_deep_exr(const std::string& path) {
  try {
    Imf::DeepScanLineInputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    if (dw.min.x != 0 || dw.min.y != 0) throw std::runtime_error("its data window does not start at 0,0");
    const int width = dw.max.x + 1, height = dw.max.y + 1;
    DeepImage image(width, height);
    std::vector<uint32_t> counts(static_cast<size_t>(width) * height);
    // Each channel's table of sample pointers, filled in once the counts are read (a new
    // frame buffer would forget them).
    std::vector<char*> pointers(counts.size() * kChannelCount);
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(
        Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()), sizeof(uint32_t), sizeof(uint32_t) * width));
    for (size_t c = 0; c < kChannelCount; ++c)
      fb.insert(kDeepChannels[c].name,
                Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(&pointers[c * counts.size()]), sizeof(char*),
                               sizeof(char*) * width, sizeof(DeepSample)));
    file.setFrameBuffer(fb);
    file.readPixelSampleCounts(0, height - 1);
    size_t total = 0;
    for (uint32_t n : counts) total += n;
    auto samples = std::make_unique<DeepSample[]>(std::max<size_t>(total, 1));
    size_t next = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        DeepSample* first = samples.get() + next;
        image.set_pixel(x, y, counts[i] ? first : nullptr, counts[i]);
        for (size_t c = 0; c < kChannelCount; ++c)
          pointers[c * counts.size() + i] = reinterpret_cast<char*>(first) + kDeepChannels[c].offset;
        next += counts[i];
      }
    file.readPixels(0, height - 1);
    std::vector<std::unique_ptr<DeepSample[]>> chunks;
    chunks.push_back(std::move(samples));
    image.adopt(std::move(chunks), total * sizeof(DeepSample));
    if (const auto* bg = file.header().findTypedAttribute<Imf::V3fAttribute>(kBackgroundAttribute)) {
      image.background[0] = bg->value().x;
      image.background[1] = bg->value().y;
      image.background[2] = bg->value().z;
    }
    return image;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read the deep image " + path + ": " + e.what());
  }
}

}  // namespace ct
