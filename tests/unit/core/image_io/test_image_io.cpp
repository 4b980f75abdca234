#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/image_io/image_io.h"
#include "core/util/resource_limits.h"

namespace ct {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("conetrace-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

TEST(ImageIo, ExrKeepsEveryChannel) {
  Film film(5, 3);
  film.add_channel("extra");
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < film.channels(); ++c) film.pixel(x, y)[c] = static_cast<float>(x + 10 * y + 100 * c);
  const fs::path p = scratch("channels.exr");
  write_exr(p.string(), film);
  const ImageData img = read_image(p.string(), default_memory_limit());
  ASSERT_EQ(img.width, 5);
  ASSERT_EQ(img.height, 3);
  ASSERT_EQ(img.channel_names.size(), film.channel_names().size());
  // OIIO may reorder channels into R, G, B, A, then the rest: compare by name.
  for (size_t c = 0; c < img.channel_names.size(); ++c) {
    const auto& names = film.channel_names();
    const size_t fc = std::find(names.begin(), names.end(), img.channel_names[c]) - names.begin();
    ASSERT_LT(fc, names.size()) << img.channel_names[c];
    EXPECT_EQ(img.pixels[(2 * 5 + 4) * img.channel_names.size() + c], film.pixel(4, 2)[fc]);
  }
}

TEST(ImageIo, PngAndExrLeaveNoTemporary) {
  const fs::path png = scratch("clean.png"), exr = scratch("clean.exr");
  write_png_rgb8(png.string(), 4, 4, std::vector<uint8_t>(4 * 4 * 3, 200));
  write_exr(exr.string(), Film(4, 4), {{"conetrace:partial", 1}});
  EXPECT_EQ(read_image(png.string(), default_memory_limit()).width, 4);
  EXPECT_EQ(read_image(exr.string(), default_memory_limit()).height, 4);
  for (const auto& e : fs::directory_iterator(png.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace ct
