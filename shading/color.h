// Display encoding of the film for PNG output, through an OpenColorIO display transform.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/film.h"

namespace ct {

// Opened before rendering, so that a broken config fails in a second, not after the render.
class DisplayEncoder {
 public:
  // Uses the config named by $OCIO if set, else `default_config` (the config shipped with
  // conetrace). Throws std::runtime_error with OCIO's message on a broken config.
  explicit DisplayEncoder(const std::string& default_config);
  ~DisplayEncoder();
  // The film's linear RGB as display-encoded 8-bit RGB (width * height * 3).
  std::vector<uint8_t> encode(const Film& film) const;
  // "config (display D, view V)", for the stats.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where the shipped config is: next to the executable's install tree, else the source tree.
std::string shipped_ocio_config(const std::string& executable_path);

}  // namespace ct
