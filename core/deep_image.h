// Deep samples of a render (the deep EXR output): per pixel, zero or more samples front
// to back, each a surface the pixel's cone saw. Kept only when a render asks for them
// (RenderOptions::deep).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace ct {

// One sample, the channels of the deep EXR: colour premultiplied by `a`, the sample's
// alpha, in OpenEXR's sense (the fraction of what lies behind that it hides), so that the
// standard front-to-back "over" of the samples gives the pixel's colour and coverage.
// `z_back` equals `z`: surfaces are point samples, of no thickness.
struct DeepSample {
  float r, g, b, a, z, z_back;
};

// Where one thread puts the samples it makes: chunks that never move once allocated, so
// that a pixel keeps a pointer to its samples while the thread goes on.
class DeepSampleArena {
 public:
  // Room for n contiguous samples, n <= kChunkSamples.
  DeepSample* allocate(size_t n);
  std::vector<std::unique_ptr<DeepSample[]>> release_chunks();
  size_t bytes() const { return chunks_.size() * kChunkSamples * sizeof(DeepSample); }

  static constexpr size_t kChunkSamples = size_t{1} << 14;

 private:
  std::vector<std::unique_ptr<DeepSample[]>> chunks_;
  size_t used_ = kChunkSamples;  // in the last chunk
};

class DeepImage {
 public:
  DeepImage() = default;
  DeepImage(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0; }

  // Pixels are set by distinct threads each once (distinct elements: no race). The
  // samples must outlive the image: in a chunk it adopts.
  void set_pixel(int x, int y, const DeepSample* first, uint32_t count) {
    const size_t i = index(x, y);
    first_[i] = first;
    count_[i] = count;
  }
  uint32_t count(int x, int y) const { return count_[index(x, y)]; }
  const DeepSample* samples(int x, int y) const { return first_[index(x, y)]; }
  const std::vector<uint32_t>& counts() const { return count_; }

  void adopt(std::vector<std::unique_ptr<DeepSample[]>> chunks, size_t bytes);
  uint64_t sample_count() const;
  // What the samples and the per-pixel tables hold.
  uint64_t memory_bytes() const;

  // The background colour (linear RGB), not a sample: a flat image is the flattened
  // samples plus background * (1 - alpha).
  float background[3] = {0, 0, 0};

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  int width_ = 0, height_ = 0;
  std::vector<const DeepSample*> first_;
  std::vector<uint32_t> count_;
  std::vector<std::unique_ptr<DeepSample[]>> chunks_;
  uint64_t chunk_bytes_ = 0;
};

// Bytes a deep image of `pixels` pixels takes at most with up to `samples_per_pixel`
// samples each (for the memory estimate before a render).
uint64_t deep_image_bytes_bound(uint64_t pixels, int samples_per_pixel);

}  // namespace ct
