#include "core/deep_image.h"

#include <numeric>

namespace ct {

DeepSample* DeepSampleArena::allocate(size_t n) {
  if (used_ + n > kChunkSamples) {
    chunks_.push_back(std::make_unique<DeepSample[]>(kChunkSamples));
    used_ = 0;
  }
  DeepSample* p = chunks_.back().get() + used_;
  used_ += n;
  return p;
}

std::vector<std::unique_ptr<DeepSample[]>> DeepSampleArena::release_chunks() {
  used_ = kChunkSamples;
  return std::move(chunks_);
}

DeepImage::DeepImage(int width, int height)
    : width_(width), height_(height), first_(static_cast<size_t>(width) * height, nullptr),
      count_(static_cast<size_t>(width) * height, 0) {}

void DeepImage::adopt(std::vector<std::unique_ptr<DeepSample[]>> chunks, size_t bytes) {
  for (auto& c : chunks) chunks_.push_back(std::move(c));
  chunk_bytes_ += bytes;
}

uint64_t DeepImage::sample_count() const { return std::accumulate(count_.begin(), count_.end(), uint64_t{0}); }

uint64_t DeepImage::memory_bytes() const {
  return chunk_bytes_ + first_.size() * (sizeof(const DeepSample*) + sizeof(uint32_t));
}

uint64_t deep_image_bytes_bound(uint64_t pixels, int samples_per_pixel) {
  return pixels * (sizeof(const DeepSample*) + sizeof(uint32_t) +
                   static_cast<uint64_t>(samples_per_pixel) * sizeof(DeepSample));
}

}  // namespace ct
