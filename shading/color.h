// Display encoding of the film for PNG output, through an OpenColorIO display transform.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/film.h"

namespace ct {

struct DisplayEncoding {
  std::vector<uint8_t> rgb8;  // width * height * 3
  std::string config;         // which config was used ("$OCIO=..." or the path)
  std::string display, view;
};

// Encodes the film's linear RGB with the config named by $OCIO if set, else with
// `default_config` (the config shipped with conetrace). Throws std::runtime_error with
// OCIO's message on a broken config.
DisplayEncoding encode_for_display(const Film& film, const std::string& default_config);

// Where the shipped config is: next to the executable's install tree, else the source tree.
std::string shipped_ocio_config(const std::string& executable_path);

}  // namespace ct
