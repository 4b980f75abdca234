// The OpenColorIO gateway: the only file that includes OCIO.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <OpenColorIO/OpenColorIO.h>

#include "shading/color.h"

namespace OCIO = OCIO_NAMESPACE;

namespace ct {

std::string shipped_ocio_config(const std::string& executable_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(fs::path(executable_path), ec);
  const fs::path beside = exe.parent_path().parent_path() / "share" / "conetrace" / "ocio" / "config.ocio";
  if (fs::exists(beside, ec)) return beside.string();
  return std::string(CT_SOURCE_DIR) + "/shading/ocio/config.ocio";
}

struct DisplayEncoder::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
  std::string config, display, view;
};

DisplayEncoder::DisplayEncoder(const std::string& default_config) : impl_(std::make_unique<Impl>()) {
  try {
    OCIO::ConstConfigRcPtr config;
    const char* env = std::getenv("OCIO");
    if (env && *env) {
      config = OCIO::Config::CreateFromEnv();
      impl_->config = std::string("$OCIO=") + env;
    } else {
      config = OCIO::Config::CreateFromFile(default_config.c_str());
      impl_->config = default_config;
    }
    impl_->display = config->getDefaultDisplay();
    impl_->view = config->getDefaultView(impl_->display.c_str());
    OCIO::DisplayViewTransformRcPtr t = OCIO::DisplayViewTransform::Create();
    t->setSrc(OCIO::ROLE_SCENE_LINEAR);
    t->setDisplay(impl_->display.c_str());
    t->setView(impl_->view.c_str());
    impl_->cpu = config->getProcessor(t)->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error(std::string("OpenColorIO: ") + e.what());
  }
}

DisplayEncoder::~DisplayEncoder() = default;

std::string DisplayEncoder::description() const {
  return impl_->config + " (display " + impl_->display + ", view " + impl_->view + ")";
}

std::vector<uint8_t> DisplayEncoder::encode(const Film& film) const {
  const size_t n = static_cast<size_t>(film.width()) * film.height();
  std::vector<float> rgb(n * 3);
  const int nc = film.channels();
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = film.data()[i * nc + c];
  try {
    OCIO::PackedImageDesc desc(rgb.data(), film.width(), film.height(), 3);
    impl_->cpu->apply(desc);
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error(std::string("OpenColorIO: ") + e.what());
  }
  std::vector<uint8_t> out(n * 3);
  for (size_t i = 0; i < n * 3; ++i) {
    const float v = std::isfinite(rgb[i]) ? std::clamp(rgb[i], 0.0f, 1.0f) : 0.0f;
    out[i] = static_cast<uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

}  // namespace ct
