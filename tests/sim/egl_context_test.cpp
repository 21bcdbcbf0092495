#include "sim/egl_context.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "sim/error.h"

namespace tudp::sim {
namespace {

TEST(EglContextTest, MakesAHeadlessContextWithoutADisplay) {
  ASSERT_EQ(std::getenv("DISPLAY") == nullptr || *std::getenv("DISPLAY") == '\0', true)
      << "tests run without DISPLAY";
  const auto ctx = EglContext::create();
  EXPECT_FALSE(ctx->info().gl_renderer.empty());
  EXPECT_NE(ctx->info().gl_version.find("4.5"), std::string::npos) << ctx->info().gl_version;
}

TEST(EglContextTest, SurfacelessAloneWorks) {
  EglOptions o;
  o.platforms = {EglPlatform::kSurfaceless};
  const auto ctx = EglContext::create(o);
  EXPECT_EQ(ctx->info().platform, "surfaceless");
}

TEST(EglContextTest, MissingLibraryNamesTheFix) {
  EglOptions o;
  o.library = "libEGL_does_not_exist.so.1";
  try {
    EglContext::create(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("libEGL_does_not_exist.so.1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libegl-mesa0"), std::string::npos) << msg;
  }
}

TEST(EglContextTest, NoUsablePlatformSaysWhatWasTried) {
  EglOptions o;
  o.platforms = {};
  try {
    EglContext::create(o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("Tried"), std::string::npos) << msg;
    EXPECT_NE(msg.find("libgl1-mesa-dri"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace tudp::sim
